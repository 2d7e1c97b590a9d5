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
from ..platform.batch import newton_step_batch
from ..platform.inverse import PREDICTORS, _max_steps
from .limiter import Intervention

__all__ = ["BatchLimiter", "BatchServo", "BatchInverse"]


def _per_case(values):
    """One value per case -> a float if all B are equal (the usual sweep), else (B, 6).

    Both broadcast against (B, 6) to the same numbers; a float is ~5x cheaper than a
    (B, 1) column, and a (B, 6) array than a column, for numpy."""
    a = np.array(values, dtype=float)
    return float(a[0]) if (a == a[0]).all() else np.repeat(a[:, None], 6, axis=1)


def _rows(p, r):
    """A :func:`_per_case` parameter for the rows ``r`` only."""
    return p if isinstance(p, float) else p[r]


def _case_rows(bad):
    """Cases (sorted indices) with any True in the (B, 6) mask ``bad``."""
    return np.unique(np.flatnonzero(bad) // 6)


class BatchLimiter:
    """B :class:`Limiter` s; interventions are appended to each case's own list.

    Each frame checks :meth:`Limiter._admissible` on all (B, 6) lengths and computes the
    limited lengths only for the cases that fail it (a few in a typical frame)."""

    def __init__(self, limiters):
        self.cases = list(limiters)
        ls = self.cases
        self.dt = ls[0].dt
        self.lo, self.hi = _per_case([x.lo for x in ls]), _per_case([x.hi for x in ls])
        self.vmax, self.amax = _per_case([x.vmax for x in ls]), _per_case([x.amax for x in ls])
        self.length = np.array([x.length for x in ls], dtype=float)
        self.velocity = np.array([x.velocity for x in ls], dtype=float)

    def step(self, req, t):
        """Requested lengths (B, 6) m -> (commanded lengths (B, 6) m, limited (B,) bool)."""
        L, dt, lo, hi = self.length, self.dt, self.lo, self.hi
        v_req = (req - L) / dt
        speed = np.abs(v_req)
        bad = speed > self.vmax
        bad |= np.abs(v_req - self.velocity) > self.amax * dt
        # The braking distance from req, signed as v_req: e = req +- stop.  e lies beyond
        # req towards the end v_req moves to (rounding is monotone), so "req in the stroke
        # and the stop before the end" of _admissible is min(req, e) >= lo, max(req, e) <= hi.
        stop = v_req * v_req * (0.5 / self.amax) + 0.5 * speed * dt
        end = req + np.copysign(stop, v_req, out=stop)
        bad |= np.minimum(req, end) < lo
        bad |= np.maximum(req, end) > hi
        limited = np.zeros(req.shape[0], dtype=bool)
        if not bad.any():
            self.length, self.velocity = req, v_req
            return req, limited
        r = _case_rows(bad)
        limited[r] = True
        L_r, v_r = L[r], self.velocity[r]
        L_new, v_new = self._limit(r, L_r, v_r, v_req[r])
        self._record(r, t, req[r], L_new, v_r, v_new)
        out = req.copy()
        out[r] = L_new
        v_req[r] = (L_new - L_r) / dt
        self.length, self.velocity = out, v_req
        return out, limited

    def _limit(self, r, L, v, v_req):
        """:meth:`Limiter.step`'s limited branch for the cases ``r``: lengths, rates (n, 6)."""
        a, vmax, dt = _rows(self.amax, r), _rows(self.vmax, r), self.dt
        lo, hi = _rows(self.lo, r), _rows(self.hi, r)
        up = np.minimum(np.minimum(v + a * dt, vmax), _stop_rate(a, dt, hi - L))
        dn = np.maximum(np.maximum(v - a * dt, -vmax), -_stop_rate(a, dt, L - lo))
        dn = np.minimum(dn, up)                   # stopping before the end wins
        v_new = np.clip(v_req, dn, up)
        return np.clip(L + v_new * dt, lo, hi), v_new

    def _record(self, r, t, req, L_new, v, v_new):
        """The per-case :meth:`Limiter._record` for the cases ``r`` (rows (n, 6))."""
        vmax, a, dt = _rows(self.vmax, r), _rows(self.amax, r), self.dt
        rate = np.abs(v_new) >= vmax * (1 - 1e-12)
        accel = np.abs(v_new - v) >= a * dt * (1 - 1e-9)
        moved = np.nonzero(np.abs(L_new - req) > 1e-12)
        t, req, L_new = round(float(t), 9), req.tolist(), L_new.tolist()
        for j, i in zip(*(x.tolist() for x in moved)):
            kind = "velocity" if rate[j, i] else "acceleration" if accel[j, i] else "stroke"
            self.cases[r[j]].interventions.append(
                Intervention(t, i + 1, kind, req[j][i], L_new[j][i]))

    def park(self, mask, lengths):
        self.length[mask] = lengths
        self.velocity[mask] = 0.0


def _stop_rate(a, dt, room):
    """:meth:`Limiter._stop_rate` for the acceleration limit ``a`` (float or array)."""
    return a * (-1.5 * dt + np.sqrt(2.25 * dt * dt + 2.0 * np.maximum(room, 0.0) / a))


class BatchServo:
    """B :class:`MotionBase` s (parameters and delays may differ: histories are padded).

    The state is time-major, X (K, B, 6) = [L; L_dot; the last K - 2 commands] (m, m/s),
    so that when all cases have one linear map W (2, K) (one servo: the usual sweep) a
    single BLAS product W @ X (K, 6B) steps them all; else each case has its own W[b]."""

    def __init__(self, servos):
        ss = list(servos)
        K = max(s._W.shape[1] for s in ss)
        W = np.zeros((len(ss), 2, K))
        X = np.empty((K, len(ss), 6))
        for b, s in enumerate(ss):
            k = s._W.shape[1]
            W[b, :, :2] = s._W[:, :2]
            W[b, :, K - (k - 2):] = s._W[:, 2:]       # commands aligned at the newest
            X[:2, b] = s._X[:2]
            X[2:, b] = s._X[2]                         # at rest: every command alike
            X[K - (k - 2):, b] = s._X[2:]
        self._W = W[0] if (W == W[0]).all() else W
        self._X = X
        p = [s.params for s in ss]
        self.dt = ss[0].dt
        self._lo, self._hi = _per_case([s._lo for s in ss]), _per_case([s._hi for s in ss])
        self._dv = _per_case([s._dv_max for s in ss])
        self._vmax = _per_case([q.velocity_limit for q in p])
        self._amax = _per_case([q.acceleration_limit for q in p])
        self._cushion = _per_case([q.cushion for q in p])
        self._cushioned = np.flatnonzero([q.cushion > 0.0 for q in p])

    @property
    def length(self):
        """Actual lengths (B, 6), m."""
        return self._X[0].copy()

    def step(self, command):
        """Advance every case one frame towards the commanded lengths (B, 6) m."""
        X, W = self._X, self._W
        X[2:-1] = X[3:]                                # shift the command history
        X[-1] = command
        if W.ndim == 2:                                # one W: (2, K) @ (K, 6B)
            S = (W @ X.reshape(X.shape[0], -1)).reshape(2, *command.shape)
        else:                                          # W[b] @ X[:, b] for each case
            S = np.matmul(W, X.transpose(1, 0, 2)).transpose(1, 0, 2)
        L_lin, v_lin = S
        bad = np.abs(v_lin - X[1]) > self._dv          # MotionBase.step's linear-step test
        bad |= np.abs(v_lin) > self._vmax
        bad |= L_lin < self._lo
        bad |= L_lin > self._hi
        if self._cushioned.size or bad.any():
            r = np.union1d(_case_rows(bad), self._cushioned)
            L_lin[r], v_lin[r] = self._limited(r, X[0, r], X[1, r], L_lin[r], v_lin[r])
        X[:2] = S

    def _limited(self, r, L, v, L_lin, v_lin):
        """:meth:`MotionBase._limited_step` for the cases ``r``, on rows (n, 6): from the
        lengths L and rates v and the linear step's L_lin, v_lin to the new L, v."""
        dv, vmax, dt = _rows(self._dv, r), _rows(self._vmax, r), self.dt
        lo, hi = _rows(self._lo, r), _rows(self._hi, r)
        v_new = np.clip(v_lin, v - dv, v + dv)
        v_new = np.clip(v_new, -vmax, vmax)
        if self._cushioned.size:                       # MotionBase._cushion (c = 0: none)
            a, c = _rows(self._amax, r), _rows(self._cushion, r)
            room_hi, room_lo = np.maximum(hi - L, 0.0), np.maximum(L - lo, 0.0)
            v_up = np.where(room_hi < c, np.sqrt(2.0 * a * room_hi), np.inf)
            v_dn = np.where(room_lo < c, np.sqrt(2.0 * a * room_lo), np.inf)
            v_new = np.clip(v_new, -v_dn, v_up)
        limited = v_new != v_lin
        L_new = np.where(limited, L + 0.5 * (v + v_new) * dt, L_lin)
        hit = (L_new < lo) | (L_new > hi)
        return np.clip(L_new, lo, hi), np.where(hit, 0.0, v_new)

    def park(self, mask, lengths):
        """At rest at ``lengths`` ((n, 6) or (1, 6), m) the cases ``mask`` (B,) bool."""
        self._X[:, mask] = lengths
        self._X[1, mask] = 0.0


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

    def step(self, L):
        """Measured lengths (B, 6) -> (estimates (B, 6), failed (B,) bool, errors {b: exc})."""
        h, c = self._history, self._coef
        pose = h[0] if len(c) == 1 else sum(ck * hk for ck, hk in zip(c, h))
        failed = np.zeros(L.shape[0], dtype=bool)
        errors = {}
        upper_h, lower = self.platform._a
        L2 = L * L
        for _ in range(self.iterations):
            new, step, singular = newton_step_batch(upper_h, lower, pose, L2)
            for b in np.flatnonzero(singular & ~failed):
                errors[b] = SingularJacobianError(
                    f"the Jacobian of eq. (9) is singular at the estimate {pose[b].tolist()}")
            failed |= singular
            step = np.abs(step)
            bad = (~np.isfinite(new).all(1) | (step[:, :3].max(1) > self._bounds[0])
                   | (step[:, 3:].max(1) > self._bounds[1])) & ~failed
            for b in np.flatnonzero(bad):
                errors[b] = ConvergenceError(
                    f"Newton-Raphson diverged: from the estimate {np.round(pose[b], 6).tolist()}"
                    f" the step {np.round(new[b] - pose[b], 3).tolist()} exceeds "
                    f"{self._bounds[0]:g} m / {self._bounds[1]:.4g} rad")
            failed |= bad
            pose = np.where(failed[:, None], pose, new)
        self._history.insert(0, pose)
        self._history.pop()
        return pose, failed, errors

    def park(self, mask, pose):
        for h in self._history:
            h[mask] = pose
