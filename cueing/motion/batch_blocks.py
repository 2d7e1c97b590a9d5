"""The limiter, the servo and the real-time inverse over a leading case axis (B, 6).

Each batch block reads the state of B per-case blocks that have been reset at their own
start (:class:`~cueing.motion.limiter.Limiter`, :class:`~cueing.motion.servo.MotionBase`,
:class:`~cueing.platform.inverse.InverseTransformation`) and then steps all B cases per
frame, the same arithmetic as the per-case ``step`` (their docstrings give it) written on
arrays.  A case whose frame fails is reported in a boolean mask with its exception, never
raised, so the other cases go on; :mod:`cueing.motion.batch` parks failed cases.
"""

from __future__ import annotations

import numpy as np

from ..errors import ConvergenceError, SingularJacobianError
from ..platform.batch import newton_step_batch, pivot_order
from ..platform.inverse import PREDICTORS, _max_steps
from .limiter import Intervention

__all__ = ["BatchLimiter", "BatchServo", "BatchInverse"]


def _col(values):
    return np.array(values, dtype=float)[:, None]


class BatchLimiter:
    """B :class:`Limiter` s; interventions are appended to each case's own list."""

    def __init__(self, limiters):
        self.cases = list(limiters)
        ls = self.cases
        self.dt = ls[0].dt
        self.lo, self.hi = _col([x.lo for x in ls]), _col([x.hi for x in ls])
        self.vmax, self.amax = _col([x.vmax for x in ls]), _col([x.amax for x in ls])
        self.length = np.array([x.length for x in ls], dtype=float)
        self.velocity = np.array([x.velocity for x in ls], dtype=float)

    def _stop_rate(self, room):
        a, dt = self.amax, self.dt
        return a * (-1.5 * dt + np.sqrt(2.25 * dt * dt + 2.0 * np.maximum(room, 0.0) / a))

    def step(self, req, t):
        """Requested lengths (B, 6) -> (commanded lengths (B, 6), limited (B,) bool)."""
        L, v, dt = self.length, self.velocity, self.dt
        v_req = (req - L) / dt
        stop = v_req * v_req * (0.5 / self.amax) + 0.5 * np.abs(v_req) * dt
        ok = ((np.abs(v_req) <= self.vmax) & (np.abs(v_req - v) <= self.amax * dt)
              & (req >= self.lo) & (req <= self.hi)
              & ~((v_req > 0) & (req + stop > self.hi)) & ~((v_req < 0) & (req - stop < self.lo)))
        limited = ~ok.all(axis=1)
        if not limited.any():
            self.length, self.velocity = req, v_req
            return req, limited
        up = np.minimum(np.minimum(v + self.amax * dt, self.vmax), self._stop_rate(self.hi - L))
        dn = np.maximum(np.maximum(v - self.amax * dt, -self.vmax), -self._stop_rate(L - self.lo))
        dn = np.minimum(dn, up)
        v_new = np.clip(v_req, dn, up)
        L_new = np.clip(L + v_new * dt, self.lo, self.hi)
        lim = limited[:, None]
        out = np.where(lim, L_new, req)
        for b in np.flatnonzero(limited):
            self._record(b, t, req[b], L_new[b], v[b], v_new[b])
        self.velocity = np.where(lim, (L_new - L) / dt, v_req)
        self.length = out
        return out, limited

    def _record(self, b, t, req, L_new, v, v_new):
        """The per-case :meth:`Limiter._record`, into case ``b``'s list."""
        vmax, amax, dt = float(self.vmax[b, 0]), float(self.amax[b, 0]), self.dt
        case = self.cases[b]
        for i in np.flatnonzero(np.abs(L_new - req) > 1e-12):
            if abs(v_new[i]) >= vmax * (1 - 1e-12):
                kind = "velocity"
            elif abs(v_new[i] - v[i]) >= amax * dt * (1 - 1e-9):
                kind = "acceleration"
            else:
                kind = "stroke"
            case.interventions.append(Intervention(round(float(t), 9), int(i) + 1, kind,
                                                   float(req[i]), float(L_new[i])))

    def park(self, mask, lengths):
        self.length[mask] = lengths
        self.velocity[mask] = 0.0


class BatchServo:
    """B :class:`MotionBase` s (parameters and delays may differ: histories are padded)."""

    def __init__(self, servos):
        ss = list(servos)
        K = max(s._W.shape[1] for s in ss)
        self._W = np.zeros((len(ss), 2, K))
        self._X = np.empty((len(ss), K, 6))
        for b, s in enumerate(ss):
            k = s._W.shape[1]
            self._W[b, :, :2] = s._W[:, :2]
            self._W[b, :, K - (k - 2):] = s._W[:, 2:]       # commands aligned at the newest
            self._X[b, :2] = s._X[:2]
            self._X[b, 2:] = s._X[2]                         # at rest: every command alike
            self._X[b, K - (k - 2):] = s._X[2:]
        p = [s.params for s in ss]
        self.dt = ss[0].dt
        self._lo = _col([s._lo for s in ss])
        self._hi = _col([s._hi for s in ss])
        self._dv = _col([s._dv_max for s in ss])
        self._vmax = _col([q.velocity_limit for q in p])
        self._amax = _col([q.acceleration_limit for q in p])
        self._cushion = _col([q.cushion for q in p])
        self._has_cushion = self._cushion[:, 0] > 0.0

    @property
    def length(self):
        """Actual lengths (B, 6), m."""
        return self._X[:, 0].copy()

    def step(self, command):
        """Advance every case one frame towards the commanded lengths (B, 6)."""
        X = self._X
        X[:, 2:-1] = X[:, 3:]
        X[:, -1] = command
        S = np.einsum("bik,bkj->bij", self._W, X)
        dv = S[:, 1] - X[:, 1]
        ok = ((np.abs(dv) <= self._dv).all(1) & (np.abs(S[:, 1]) <= self._vmax).all(1)
              & ~self._has_cushion & (S[:, 0] >= self._lo).all(1) & (S[:, 0] <= self._hi).all(1))
        if not ok.all():
            bad = np.flatnonzero(~ok)
            S[bad] = self._limited(bad, X[bad, :2], S[bad])
        X[:, :2] = S

    def _limited(self, b, S, S_lin):
        """:meth:`MotionBase._limited_step` for the cases ``b``."""
        dv, vmax, dt = self._dv[b], self._vmax[b], self.dt
        L, v = S[:, 0], S[:, 1]
        v_new = np.clip(S_lin[:, 1], v - dv, v + dv)
        v_new = np.clip(v_new, -vmax, vmax)
        if self._has_cushion[b].any():
            a, c = self._amax[b], self._cushion[b]
            lo, hi = self._lo[b], self._hi[b]
            room_hi, room_lo = np.maximum(hi - L, 0.0), np.maximum(L - lo, 0.0)
            v_up = np.where(room_hi < c, np.sqrt(2.0 * a * room_hi), np.inf)
            v_dn = np.where(room_lo < c, np.sqrt(2.0 * a * room_lo), np.inf)
            v_new = np.clip(v_new, -v_dn, v_up)
        limited = v_new != S_lin[:, 1]
        L_new = np.where(limited, L + 0.5 * (v + v_new) * dt, S_lin[:, 0])
        hit = (L_new < self._lo[b]) | (L_new > self._hi[b])
        L_new = np.clip(L_new, self._lo[b], self._hi[b])
        return np.stack([L_new, np.where(hit, 0.0, v_new)], axis=1)

    def park(self, mask, lengths):
        self._X[mask] = lengths[:, None, :] * np.array([1.0, 0.0] + [1.0] * (
            self._X.shape[1] - 2))[None, :, None]


class BatchInverse:
    """B :class:`InverseTransformation` s with one iteration count and predictor."""

    def __init__(self, inverses):
        inv = list(inverses)
        first = inv[0]
        self.platform = first.platform
        self.iterations = first.iterations
        self._coef = PREDICTORS[first.predictor]
        self._history = [np.array([x._history[k] for x in inv], dtype=float)
                         for k in range(len(self._coef))]
        self._bounds = _max_steps(first.platform)
        self._step_bound = np.repeat(self._bounds, 3)          # (6,): m, m, m, rad, rad, rad
        upper_h, lower = first.platform._a
        order = pivot_order(upper_h, lower, first.platform.neutral_pose)
        self._order = order                     # legs in LAPACK's pivot order at neutral
        self._geom = (upper_h[order], lower[order])

    def step(self, L):
        """Measured lengths (B, 6) -> (estimates (B, 6), failed (B,) bool, errors {b: exc})."""
        h, c = self._history, self._coef
        pose = h[0] if len(c) == 1 else sum(ck * hk for ck, hk in zip(c, h))
        failed = np.zeros(L.shape[0], dtype=bool)
        errors = {}
        upper_h, lower = self._geom
        L2 = L[:, self._order]
        L2 *= L2
        for _ in range(self.iterations):
            new, step, singular = newton_step_batch(upper_h, lower, pose, L2)
            for b in np.flatnonzero(singular & ~failed):
                errors[b] = SingularJacobianError(
                    f"the Jacobian of eq. (9) is singular at the estimate {pose[b].tolist()}")
            failed |= singular
            bad = ~(np.abs(step) <= self._step_bound).all(axis=1) & ~failed   # NaN: bad
            for b in np.flatnonzero(bad):
                errors[b] = ConvergenceError(
                    f"Newton-Raphson diverged: from the estimate {np.round(pose[b], 6).tolist()}"
                    f" the step {np.round(new[b] - pose[b], 3).tolist()} exceeds "
                    f"{self._bounds[0]:g} m / {self._bounds[1]:.4g} rad")
            failed |= bad
            pose = np.where(failed[:, None], pose, new) if failed.any() else new
        self._history.insert(0, pose)
        self._history.pop()
        return pose, failed, errors

    def park(self, mask, pose):
        for h in self._history:
            h[mask] = pose
