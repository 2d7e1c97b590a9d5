"""The servo-rate stage, the limiter, the servo and the real-time inverse over a leading
case axis (B, 6).

Each batch block reads the state of B per-case blocks that have been reset at their own
start (:class:`~cueing.motion.servo_rate.ServoRate`, :class:`~cueing.motion.limiter.Limiter`, :class:`~cueing.motion.servo.MotionBase`,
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
from ..constants import POSE_AXES
from .limiter import Intervention, braking_distance, stop_rate
from .servo_rate import RateIntervention, _rate_step

__all__ = ["BatchServoRate", "BatchLimiter", "BatchServo", "BatchInverse"]


def _per_case(values):
    """One value per case -> a float if all B are equal (the usual sweep), else (B, 6).

    Both give the same numbers against (B, 6) arrays, but numpy is ~5x faster with a float
    than with a (B, 1) column.  The array is in Fortran (leg-major) order, the order of
    the (B, 6) lengths of :mod:`cueing.platform.batch` (transposed (6, B) results)."""
    a = np.array(values, dtype=float)
    return float(a[0]) if (a == a[0]).all() else np.asfortranarray(np.repeat(a[:, None], 6, 1))


def _take(p, r, axis):
    """A :func:`_per_case` parameter (or its transpose) for the cases ``r`` only: a float,
    or an array that is 1 long on the case ``axis``, stays as is."""
    return p if isinstance(p, float) or p.shape[axis] == 1 else p.take(r, axis)


def _cases(bad):
    """(B,) bool: the cases with any True in the (B, 6) mask ``bad``, fast in either order."""
    if bad.flags.f_contiguous:                # six contiguous (B,) rows
        return bad.any(axis=1)
    out = np.zeros(bad.shape[0], dtype=bool)
    out[np.flatnonzero(bad) // 6] = True
    return out


class BatchServoRate:
    """B :class:`~cueing.motion.servo_rate.ServoRate` s (a case without the stage, None,
    has the bound +inf: its request passes as is); interventions are appended to each
    case's own list.  ``ServoRate.step`` on (B, 6) arrays (:func:`_rate_step`): the same
    floats."""

    def __init__(self, stages, poses):
        cases = self.cases = list(stages)
        on = [x for x in cases if x is not None]
        self.dt = on[0].dt if on else 1.0
        self.bound = np.array([np.full(6, np.inf) if x is None else x.bound for x in cases])
        self.g = np.array([[0.0 if x is None else x.g] for x in cases])
        self.keep = np.array([[1.0 if x is None else x.keep] for x in cases])
        self.pose = np.array([p if x is None else x.pose for x, p in zip(cases, poses)],
                             dtype=float)
        self.request = self.pose.copy()
        self.rate = np.array([np.zeros(6) if x is None else x.rate for x in cases])

    def step(self, pose, t):
        """Requested poses (B, 6), absolute -> the commands (B, 6)."""
        x, v, g, dt = self.pose, self.rate, self.g, self.dt
        lag = self.request - x
        self.request = pose
        w = (pose - x) / dt
        if not lag.any() and not ((w < (g * v - self.bound) / (1.0 + g))
                                  | (w > (g * v + self.bound) / (1.0 + g))).any():
            self.pose, self.rate = pose, w
            return pose
        out, over = _rate_step(pose, x, v, lag, self.bound, g, self.keep, dt)
        if over.any():
            t = round(float(t), 9)
            for j, i in zip(*(a.tolist() for a in np.nonzero(over))):
                self.cases[j].interventions.append(RateIntervention(
                    t, POSE_AXES[i], float(pose[j, i]), float(out[j, i])))
        self.pose, self.rate = out, (out - x) / dt
        return out

    def park(self, mask, pose):
        self.pose[mask] = pose
        self.request[mask] = pose
        self.rate[mask] = 0.0


class BatchLimiter:
    """B :class:`Limiter` s; interventions are appended to each case's own list.

    Each frame checks :meth:`Limiter._admissible` on all (B, 6) lengths and computes the
    limited lengths only for the cases that fail it (a few in a typical frame).  The
    state keeps the memory order of the requests (see :func:`_per_case`)."""

    def __init__(self, limiters):
        self.cases = list(limiters)
        ls = self.cases
        self.dt = ls[0].dt
        self.lo, self.hi = _per_case([x.lo for x in ls]), _per_case([x.hi for x in ls])
        self.vmax, self.amax = _per_case([x.vmax for x in ls]), _per_case([x.amax for x in ls])
        self._dv = self.amax * self.dt
        ends = np.broadcast_arrays(*np.atleast_2d(self.hi, -self.lo))
        self._ends = np.stack(ends)                    # [hi, -lo]: (2, 1, 1) or (2, B, 6)
        self.length = np.asfortranarray([x.length for x in ls], dtype=float)
        self.velocity = np.asfortranarray([x.velocity for x in ls], dtype=float)

    def step(self, req, t):
        """Requested lengths (B, 6) m -> (commanded lengths (B, 6) m, limited (B,) bool)."""
        L, dt, lo, hi = self.length, self.dt, self.lo, self.hi
        v_req = (req - L) / dt
        speed = np.abs(v_req)
        bad = speed > self.vmax
        bad |= np.abs(v_req - self.velocity) > self._dv
        # The end of the braking from req, req + sign(v_req) stop, with _admissible's stop
        # (braking_distance, the same floats in the same order; the sign is exact).  end
        # lies on the side v_req moves to, so "req in the stroke and no overrun" <=> req
        # and end in [lo, hi].
        m = np.floor(speed / self._dv)
        end = 0.5 * self._dv * (m + 1.0)
        np.subtract(speed, end, out=end)
        end *= m * dt
        end *= np.sign(v_req)
        end += req
        bad |= req < lo
        bad |= req > hi
        bad |= end < lo
        bad |= end > hi
        if not bad.any():
            self.length, self.velocity = req, v_req
            return req, np.zeros(req.shape[0], dtype=bool)
        limited = _cases(bad)
        r = np.flatnonzero(limited)
        L_r, v_r = L[r], self.velocity[r]
        L_new, v_new = self._limit(r, L_r, v_r, v_req[r])
        self._record(r, t, req[r], L_new, v_r, v_new)
        out = req.copy(order="K")
        out[r] = L_new
        v_req[r] = (L_new - L_r) / dt
        self.length, self.velocity = out, v_req
        return out, limited

    def _limit(self, r, L, v, v_req):
        """:meth:`Limiter.step`'s limited branch for the cases ``r``: lengths, rates (n, 6).

        Its two acceleration bounds as one (2, n, 6) array, the lower one mirrored (x -> -x
        is exact): up = min(v + a dt, vmax), -dn = min(a dt - v, vmax); then the stop rates
        to hi and to lo, last, so that stopping wins at either end.  Each np.clip is its two
        ufuncs (on a few rows the wrapper costs more)."""
        a, vmax, dt = _take(self.amax, r, 0), _take(self.vmax, r, 0), self.dt
        rate = stop_rate(a, dt, _take(self._ends, r, 1) - _MIRROR * L)   # [hi - L, L - lo]
        bound = _MIRROR * v
        bound += a * dt
        np.minimum(bound, vmax, out=bound)
        v_new = np.maximum(v_req, -bound[1])
        np.minimum(v_new, bound[0], out=v_new)
        np.maximum(v_new, -rate[1], out=v_new)     # the stop rates last: stopping before
        np.minimum(v_new, rate[0], out=v_new)      # the end wins, at either end
        L_new = v_new * dt
        L_new += L
        np.maximum(L_new, _take(self.lo, r, 0), out=L_new)
        return np.minimum(L_new, _take(self.hi, r, 0), out=L_new), v_new

    def _record(self, r, t, req, L_new, v, v_new):
        """The per-case :meth:`Limiter._record` for the cases ``r`` (rows (n, 6))."""
        rate = np.abs(v_new) >= _take(self.vmax, r, 0) * (1 - 1e-12)
        accel = np.abs(v_new - v) >= _take(self._dv, r, 0) * (1 - 1e-9)
        moved = np.nonzero(np.abs(L_new - req) > 1e-12)
        t, req, L_new, r = round(float(t), 9), req.tolist(), L_new.tolist(), r.tolist()
        for j, i in zip(*(x.tolist() for x in moved)):
            kind = "velocity" if rate[j, i] else "acceleration" if accel[j, i] else "stroke"
            self.cases[r[j]].interventions.append(
                Intervention(t, i + 1, kind, req[j][i], L_new[j][i]))

    def park(self, mask, lengths):
        self.length[mask] = lengths
        self.velocity[mask] = 0.0


_MIRROR = np.array([1.0, -1.0])[:, None, None]        # the upper end, the lower end mirrored


def _legs(p):
    """A :func:`_per_case` parameter leg-major: (6, B) C-ordered, or the float."""
    return p if isinstance(p, float) else p.T


class BatchServo:
    """B :class:`MotionBase` s (parameters and delays may differ: histories are padded).

    The state is leg-major, X (K, 6, B) = [L; L_dot; the last K - 2 commands] (m, m/s), so
    that when all cases have one linear map W (2, K) (one servo: the usual sweep) a single
    BLAS product W @ X (K, 6B) steps them all (else each case has its own W[b]), and the
    (B, 6) lengths in and out are transposed views of contiguous (6, B) rows."""

    def __init__(self, servos):
        ss = list(servos)
        K = max(s._W.shape[1] for s in ss)
        W = np.zeros((len(ss), 2, K))
        X = np.empty((K, 6, len(ss)))
        for b, s in enumerate(ss):
            k = s._W.shape[1]
            W[b, :, :2] = s._W[:, :2]
            W[b, :, K - (k - 2):] = s._W[:, 2:]       # commands aligned at the newest
            X[:2, :, b] = s._X[:2]
            X[2:, :, b] = s._X[2]                      # at rest: every command alike
            X[K - (k - 2):, :, b] = s._X[2:]
        self._W = W[0] if (W == W[0]).all() else W
        self._X = X
        p = [s.params for s in ss]
        self.dt = ss[0].dt
        self._lo = _legs(_per_case([s._lo for s in ss]))
        self._hi = _legs(_per_case([s._hi for s in ss]))
        self._dv = _legs(_per_case([s._dv_max for s in ss]))
        self._vmax, self._amax, self._cushion = (
            _legs(_per_case([getattr(q, k) for q in p]))
            for k in ("velocity_limit", "acceleration_limit", "cushion"))
        self._cushioned = np.flatnonzero([q.cushion > 0.0 for q in p])

    @property
    def length(self):
        """Actual lengths (B, 6), m."""
        return self._X[0].T.copy(order="K")

    def step(self, command):
        """Advance every case one frame towards the commanded lengths (B, 6) m."""
        X, W = self._X, self._W
        X[2:-1] = X[3:]                                # shift the command history
        X[-1] = command.T
        if W.ndim == 2:                                # one W: (2, K) @ (K, 6B)
            S = (W @ X.reshape(X.shape[0], -1)).reshape(2, *X.shape[1:])
        else:                                          # W[b] @ X[:, :, b] for each case
            S = np.matmul(W, X.transpose(2, 0, 1)).transpose(1, 2, 0)
        L_lin, v_lin = S                               # (6, B) each
        bad = np.abs(v_lin - X[1]) > self._dv          # MotionBase.step's linear-step test
        bad |= np.abs(v_lin) > self._vmax
        bad |= L_lin < self._lo
        bad |= L_lin > self._hi
        if self._cushioned.size or bad.any():
            hit = _cases(bad.T)
            if self._cushioned.size:
                hit[self._cushioned] = True
            r = np.flatnonzero(hit)
            L_lin[:, r], v_lin[:, r] = self._limited(r, X[0][:, r], X[1][:, r], L_lin[:, r],
                                                     v_lin[:, r])
        X[:2] = S

    def _limited(self, r, L, v, L_lin, v_lin):
        """:meth:`MotionBase._limited_step` for the cases ``r``, on columns (6, n): from the
        lengths L and rates v and the linear step's L_lin, v_lin to the new L, v."""
        dv, vmax, dt = _take(self._dv, r, 1), _take(self._vmax, r, 1), self.dt
        lo, hi = _take(self._lo, r, 1), _take(self._hi, r, 1)
        v_new = np.maximum(v_lin, v - dv)              # np.clip to v +- dv, then to +-vmax,
        np.minimum(v_new, v + dv, out=v_new)           # as ufuncs (cheaper on a few cases)
        np.maximum(v_new, -vmax, out=v_new)
        np.minimum(v_new, vmax, out=v_new)
        limited = v_new != v_lin
        if self._cushioned.size:                       # MotionBase._cushion (c = 0: none)
            a, c = _take(self._amax, r, 1), _take(self._cushion, r, 1)
            room_hi, room_lo = hi - L, L - lo
            in_hi, in_lo = room_hi < c, room_lo < c
            v_up = np.where(in_hi, stop_rate(a, dt, room_hi - 0.5 * v * dt), np.inf)
            v_dn = np.where(in_lo, stop_rate(a, dt, room_lo + 0.5 * v * dt), np.inf)
            speed = np.abs(v_new)
            stop = braking_distance(speed, a, dt) + 0.5 * speed * dt
            late = ((in_hi & (v_new > 0) & (hi - L_lin < stop))
                    | (in_lo & (v_new < 0) & (L_lin - lo < stop)))
            v_out = np.clip(v_new, -v_dn, v_up)
            limited |= late | (v_out != v_new)
            v_new = v_out
        # L + 0.5 (v + v_new) dt, the same float as (v + v_new) (0.5 dt): halving is exact
        L_new = np.where(limited, L + (v + v_new) * (0.5 * dt), L_lin)
        L_end = np.minimum(np.maximum(L_new, lo), hi)  # the hard end stop
        return L_end, np.where(L_end != L_new, 0.0, v_new)

    def park(self, mask, lengths):
        """At rest at ``lengths`` ((n, 6) or (1, 6), m) the cases ``mask`` (B,) bool."""
        self._X[:, :, mask] = lengths.T
        self._X[1][:, mask] = 0.0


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
        upper_h, lower = first.platform.frame_arrays
        order = pivot_order(upper_h, lower, first.platform.neutral_pose)
        self.order = order                      # legs in LAPACK's pivot order at neutral
        self._geom = (upper_h[order], lower[order])

    def step(self, L, extra=None):
        """Measured lengths (B, 6) -> (estimates (B, 6), failed (B,) bool, errors {b: exc},
        the step of ``extra``).

        ``extra`` = (poses (P, 6), squared lengths (P, 6) in the leg order ``self.order``):
        P more systems of eq. (10) that ride along in the first iteration's batched step
        (the limited-pose solves, :mod:`cueing.motion.batch_poses`); their
        ``(new, step, singular, f)`` is the fourth item (None without ``extra``).
        """
        h, c = self._history, self._coef
        pose = h[0] if len(c) == 1 else sum(ck * hk for ck, hk in zip(c, h))
        B = L.shape[0]
        failed = np.zeros(B, dtype=bool)
        errors, ride = {}, None
        upper_h, lower = self._geom
        L2 = L[:, self.order]
        L2 *= L2
        for it in range(self.iterations):
            if it == 0 and extra is not None:
                new, step, singular, f = newton_step_batch(
                    upper_h, lower, np.concatenate((pose, extra[0])),
                    np.concatenate((L2, extra[1])), residual=True)
                ride = (new[B:], step[B:], singular[B:], f[:, B:])
                new, step, singular = new[:B], step[:B], singular[:B]
            else:
                new, step, singular = newton_step_batch(upper_h, lower, pose, L2)
            for b in np.flatnonzero(singular & ~failed):
                errors[b] = SingularJacobianError(
                    f"Newton-Raphson diverged: the Jacobian of eq. (9) is singular at the "
                    f"estimate {pose[b].tolist()}, so its step is unbounded")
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
        return pose, failed, errors, ride

    def park(self, mask, pose):
        for h in self._history:
            h[mask] = pose
