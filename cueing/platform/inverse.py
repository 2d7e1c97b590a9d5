"""The inverse transformation of TN D-7067: measured actuator lengths -> pose, eq. (4)-(10).

Two modes, as in the paper's RESULTS section:

* real time: a fixed number of Newton-Raphson iterations (one per frame in the paper),
  warm-started from the last frame's estimate; :class:`InverseTransformation` holds that
  state and can extrapolate the warm start (``predictor``);
* converged: iterate to a tolerance on the length residual and return a
  :class:`SolveReport` (:func:`solve_pose` with ``tol``).

Errors are never silent: non-finite lengths, lengths outside the stroke, a singular
Jacobian (eq. 9) and divergence raise (or, when converging, flag) with the offending
value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import kinematics as kin
from ..errors import ConfigError, ConvergenceError, SingularJacobianError, StrokeError
from ..validation import check_lengths, check_pose

__all__ = ["SolveReport", "solve_pose", "InverseTransformation", "PREDICTORS"]

#: Warm-start predictors: coefficients on (alpha_n, alpha_n-1, alpha_n-2).
PREDICTORS = {
    "none": (1.0,),                  # alpha_n
    "linear": (2.0, -1.0),           # 2 alpha_n - alpha_n-1
    "quadratic": (3.0, -3.0, 1.0),   # 3 alpha_n - 3 alpha_n-1 + alpha_n-2
}

_DIVERGED = 1e3  # a length residual (m) no estimate of a real platform ever shows
_MAX_ANGLE_STEP = 0.5 * math.pi  # rad; a larger Newton step means a (near-)singular J


def _max_steps(platform):
    """(translation, rotation) bounds on one Newton step; larger steps are divergence.

    No real solve moves the platform by more than an actuator's length, or turns it by
    more than 90 deg, in one iteration; a (near-)singular Jacobian (eq. 9) does.
    """
    return float(platform.length_limits[1]), _MAX_ANGLE_STEP


def _step_too_large(delta, bounds):
    """Boolean (...,): any translation or angle step of ``delta`` (..., 6) beyond bounds."""
    a = np.abs(delta)
    return (a[..., :3].max(axis=-1) > bounds[0]) | (a[..., 3:].max(axis=-1) > bounds[1])


@dataclass(frozen=True)
class SolveReport:
    """Outcome of a converge-to-tolerance solve.

    Attributes
    ----------
    residual : ndarray (...,)
        max_i | |l_i(pose)| - |l_i|_a |, m, at the returned pose.
    iterations : ndarray of int (...,)
        Newton-Raphson iterations used per pose.
    converged : ndarray of bool (...,)
        ``residual <= tol`` reached within ``max_iterations``.
    """

    residual: np.ndarray
    iterations: np.ndarray
    converged: np.ndarray

    @property
    def all_converged(self) -> bool:
        return bool(np.all(self.converged))


def _check_stroke(platform, lengths):
    lo, hi = platform.length_limits
    bad = (lengths < lo) | (lengths > hi)
    if np.any(bad):
        idx = tuple(int(i) for i in np.argwhere(bad)[0])
        where = f" at index {idx[:-1]}" if len(idx) > 1 else ""
        raise StrokeError(
            f"actuator {idx[-1] + 1} length {lengths[idx]:.6g} m{where} is outside the "
            f"stroke [{lo:g}, {hi:g}] m; pass check_stroke=False to solve anyway"
        )


def _checked_lengths(platform, lengths, check_stroke):
    """Lengths as a float array, finite, and inside the stroke if asked; one pose is cheap."""
    try:
        L = np.asarray(lengths, dtype=float)
    except (TypeError, ValueError, OverflowError):
        L = check_lengths(lengths)                  # raises, naming what was found
    if L.shape == (6,):
        values = L.tolist()
        lo, hi = platform.length_limits.tolist()
        if math.isfinite(sum(values)) and (not check_stroke or
                                           (lo <= min(values) and max(values) <= hi)):
            return L
    L = check_lengths(L)
    if check_stroke:
        _check_stroke(platform, L)
    return L


def _step(platform, pose, lengths):
    """Eq. (10) on any leading shape, translating numerical failures into our errors."""
    try:
        new, f = kin.newton_step(platform.upper_points, platform.lower_points, pose, lengths)
    except np.linalg.LinAlgError:
        raise _singular(pose if np.ndim(pose) == 1 else None, _max_steps(platform)) from None
    return new, f


def _singular(pose, bounds) -> SingularJacobianError:
    """The error of an exactly singular Jacobian at ``pose`` (None: one of a batch)."""
    where = ("at one of the estimates" if pose is None else
             f"at the estimate {np.asarray(pose).tolist()}")
    return SingularJacobianError(
        f"Newton-Raphson diverged: the Jacobian of eq. (9) is singular {where}, so its step "
        f"is unbounded (the bound on one step is {bounds[0]:g} m / {bounds[1]:.4g} rad)")


def _raise_if_diverged(pose, new, bounds):
    bad = ~np.isfinite(new).all(axis=-1) | _step_too_large(new - pose, bounds)
    if np.any(bad):
        idx = tuple(int(i) for i in np.argwhere(np.atleast_1d(bad))[0]) if np.ndim(bad) else ()
        old = np.asarray(pose)[idx] if idx else np.asarray(pose)
        step = (np.asarray(new) - np.asarray(pose))[idx] if idx else np.asarray(new) - pose
        where = f" at index {idx}" if idx else ""
        raise ConvergenceError(
            f"Newton-Raphson diverged{where}: from the estimate {np.round(old, 6).tolist()} "
            f"the step {np.round(step, 3).tolist()} exceeds {bounds[0]:g} m / "
            f"{bounds[1]:.4g} rad (Jacobian of eq. (9) near-singular, or the estimate is "
            "too far from the solution)"
        )


def _length_residual(platform, pose, lengths):
    return np.max(np.abs(platform.leg_lengths(pose) - lengths), axis=-1)


def solve_pose(platform, lengths, guess=None, iterations: int = 1, *, tol=None,
               max_iterations: int = 50, check_stroke: bool = True):
    """Pose alpha from actuator lengths |l_i|_a by Newton-Raphson, eq. (5)-(10).

    Parameters
    ----------
    platform : cueing.Platform
    lengths : array_like (..., 6)
        Measured actuator lengths, m.
    guess : array_like (..., 6), optional
        Starting estimate alpha_0 (absolute pose); the neutral pose by default.
    iterations : int
        Real-time mode: exactly this many iterations (ignored when ``tol`` is given).
    tol : float, optional
        Converged mode: iterate until max_i | |l_i| - |l_i|_a | <= tol (m).
    max_iterations : int
        Converged mode: give up (``converged=False``) after this many iterations.
    check_stroke : bool
        Raise :class:`StrokeError` for lengths outside ``platform.length_limits``.

    Returns
    -------
    pose : ndarray (..., 6)
        Real-time mode.
    (pose, report) : (ndarray (..., 6), SolveReport)
        Converged mode.
    """
    lengths = _checked_lengths(platform, lengths, check_stroke)
    if guess is None:
        pose = (platform.neutral_pose.copy() if lengths.shape == (6,) else
                np.array(np.broadcast_to(platform.neutral_pose, lengths.shape)))
    else:
        try:
            pose = np.array(guess, dtype=float)
        except (TypeError, ValueError, OverflowError):
            pose = check_pose(guess, "guess")       # raises, naming what was found
        if pose.shape != lengths.shape or not math.isfinite(pose.sum()):
            pose = np.array(np.broadcast_to(check_pose(guess, "guess"), lengths.shape),
                            dtype=float)
    if tol is None:
        if int(iterations) != iterations or iterations < 0:
            raise ConfigError(f"iterations: expected a whole number >= 0, found {iterations!r}")
        bounds = _max_steps(platform)
        for _ in range(int(iterations)):
            new, _ = _step(platform, pose, lengths)
            _raise_if_diverged(pose, new, bounds)
            pose = new
        return pose
    return _converge(platform, pose, lengths, float(tol), int(max_iterations))


def _converge(platform, pose, lengths, tol, max_iterations):
    if not tol > 0:
        raise ConfigError(f"tol: expected a positive length in m, found {tol!r}")
    if pose.shape == (6,):
        return _converge_single(platform, pose, lengths, tol, max_iterations)
    batch = pose.shape[:-1]
    flat_pose = pose.reshape(-1, 6)
    flat_len = lengths.reshape(-1, 6)
    used = np.zeros(flat_pose.shape[0], dtype=int)
    bounds = _max_steps(platform)
    resid = _length_residual(platform, flat_pose, flat_len)
    active = np.flatnonzero(resid > tol)
    for _ in range(max_iterations):
        if active.size == 0:
            break
        try:
            new, _ = kin.newton_step(platform.upper_points, platform.lower_points,
                                     flat_pose[active], flat_len[active])
        except np.linalg.LinAlgError:
            new = _step_one_by_one(platform, flat_pose[active], flat_len[active])
        r_new = _length_residual(platform, new, flat_len[active])
        ok = (np.isfinite(r_new) & (r_new < _DIVERGED)
              & ~_step_too_large(new - flat_pose[active], bounds))
        flat_pose[active[ok]] = new[ok]
        resid[active[ok]] = r_new[ok]
        used[active[ok]] += 1
        active = active[ok & (r_new > tol)]
    converged = resid <= tol
    report = SolveReport(resid.reshape(batch), used.reshape(batch), converged.reshape(batch))
    return flat_pose.reshape(batch + (6,)), report


def _converge_single(platform, pose, lengths, tol, max_iterations):
    """The converged mode for one pose on :func:`kinematics.newton_step_single`.

    Converged means ``| |l_i| - L_i | <= tol`` for every actuator.  Each iteration's
    residual comes free with the Newton step (``|f_i| <= tol * min_j L_j`` guarantees it,
    since ``|f_i| = | |l_i| - L_i | (|l_i| + L_i)``); once a step is shorter than
    ``sqrt(tol)`` -- Newton-Raphson squares the error, so the next residual is about the
    step squared -- the new pose is checked with the lengths alone instead of one more step.
    """
    upper_h, lower = platform._a
    L2 = lengths * lengths
    L_list = lengths.tolist()
    bound = tol * min(L_list)
    small = math.sqrt(tol)
    t_max, a_max = _max_steps(platform)
    used = 0
    while True:
        try:
            new, f, step_vec = kin.newton_step_single(upper_h, lower, pose, L2)  # f at `pose`
        except np.linalg.LinAlgError:
            break
        fl = f.tolist()
        if max(fl) <= bound and min(fl) >= -bound or used == max_iterations:
            break
        d = step_vec.tolist()
        step = max(map(abs, d))
        if not (max(map(abs, d[:3])) <= t_max and max(map(abs, d[3:])) <= a_max
                and math.isfinite(sum(d))):
            break                                   # divergence: keep the last estimate
        pose, used = new, used + 1
        if step < small:
            lengths_now = kin.leg_lengths_single(upper_h, lower, pose).tolist()
            resid = max(abs(a - b) for a, b in zip(lengths_now, L_list))
            if resid <= tol:
                return pose, SolveReport(np.asarray(resid), np.asarray(used), np.asarray(True))
    lengths_now = kin.leg_lengths_single(upper_h, lower, pose).tolist()
    resid = max(abs(a - b) for a, b in zip(lengths_now, L_list))
    return pose, SolveReport(np.asarray(resid), np.asarray(used), np.asarray(resid <= tol))


def _step_one_by_one(platform, pose, lengths):
    """Fallback when a batch holds a singular Jacobian: those rows become NaN (flagged)."""
    out = np.full_like(pose, np.nan)
    for k in range(pose.shape[0]):
        try:
            out[k], _ = kin.newton_step(platform.upper_points, platform.lower_points,
                                        pose[k], lengths[k])
        except np.linalg.LinAlgError:
            pass
    return out


class InverseTransformation:
    """The real-time inverse of Figure 6: one (or a few) Newton-Raphson steps per frame.

    Parameters
    ----------
    platform : cueing.Platform
    iterations : int
        Newton-Raphson iterations per frame (the paper: 1).
    predictor : {"none", "linear", "quadratic"}
        Warm start: the last estimate, or its linear / quadratic extrapolation over the
        last two / three frames (:data:`PREDICTORS`).
    check_stroke : bool
        Raise :class:`StrokeError` when a measured length is outside the stroke.
    frame_time : float
        Frame period, s; used only to seed the predictor from a start ``rate``.

    The state may hold any leading batch shape (many independent trajectories at once);
    a single pose of shape (6,) takes a scalar fast path.  The batched loop of sweeps steps
    B of these as :class:`cueing.motion.batch_blocks.BatchInverse` (the Newton step of
    :func:`cueing.platform.batch.newton_step_batch`, pivoted LU on (B, 6, 6));
    ``tests/test_batch.py`` holds the batched loop equal to the per-case loops.  A change here is a change there.
    """

    def __init__(self, platform, iterations: int = 1, predictor: str = "none",
                 check_stroke: bool = True, frame_time: float = 1.0 / 32.0):
        if predictor not in PREDICTORS:
            raise ConfigError(f"predictor: expected one of {sorted(PREDICTORS)}, found "
                             f"{predictor!r}")
        if int(iterations) != iterations or iterations < 1:
            raise ConfigError(f"iterations: expected a whole number >= 1, found {iterations!r}")
        self.platform = platform
        self.iterations = int(iterations)
        self.predictor = predictor
        self.check_stroke = check_stroke
        self.frame_time = float(frame_time)
        self._coef = PREDICTORS[predictor]
        self._geom = platform._a
        self._bounds = _max_steps(platform)
        self.reset()

    def reset(self, pose=None, rate=None):
        """Start from a known pose (absolute, (..., 6)); the neutral pose by default.

        ``rate`` (..., 6), the pose rate at the start (m/s, rad/s), seeds the predictor's
        history as if the motion had been under way; the default is at rest.
        """
        pose = np.array(self.platform.neutral_pose if pose is None else check_pose(pose),
                        dtype=float)
        n = len(self._coef)
        if rate is None:
            self._history = [pose] * n
        else:
            step = check_pose(rate, "rate") * self.frame_time
            self._history = [pose - k * step for k in range(n)]
        return self

    @property
    def pose(self) -> np.ndarray:
        """The latest estimate alpha_n (absolute pose), (..., 6)."""
        return self._history[0]

    def predict(self) -> np.ndarray:
        """The warm start for the next frame from the last estimates."""
        h, c = self._history, self._coef
        if len(c) == 1:
            return h[0]
        guess = c[0] * h[0]
        for k in range(1, len(c)):
            guess = guess + c[k] * h[k]
        return guess

    def _check(self, L):
        if L.shape != self._history[0].shape:
            raise ConfigError(f"lengths: expected shape {self._history[0].shape}, found {L.shape}")
        _checked_lengths(self.platform, L, self.check_stroke)

    def step(self, lengths) -> np.ndarray:
        """One frame: predict, then ``iterations`` Newton-Raphson steps; returns alpha_n+1.

        ``lengths`` (..., 6) are the measured |l_i|_a of this frame, m; the shape must
        match the state set by :meth:`reset`.
        """
        L = np.asarray(lengths, dtype=float)
        self._check(L)
        pose = self.predict()
        if L.ndim == 1:
            pose = self._step_single(pose, L * L)
        else:
            for _ in range(self.iterations):
                new, _ = _step(self.platform, pose, L)
                _raise_if_diverged(pose, new, self._bounds)
                pose = new
        self._history.insert(0, pose)
        self._history.pop()
        return pose

    def _step_single(self, pose, L2):
        t_max, a_max = self._bounds
        for _ in range(self.iterations):
            try:
                new, _, step = kin.newton_step_single(*self._geom, pose, L2)
            except np.linalg.LinAlgError:
                raise _singular(pose, self._bounds) from None
            d = step.tolist()
            if not (max(map(abs, d[:3])) <= t_max and max(map(abs, d[3:])) <= a_max
                    and math.isfinite(sum(d))):
                _raise_if_diverged(pose, new, self._bounds)   # raises (also for NaN)
            pose = new
        return pose

    def run(self, lengths) -> np.ndarray:
        """Step through a history of lengths (N, ..., 6) -> estimates (N, ..., 6)."""
        L = check_lengths(lengths)
        return np.stack([self.step(L[k]) for k in range(L.shape[0])])
