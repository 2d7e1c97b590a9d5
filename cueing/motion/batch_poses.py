"""The poses of the limited lengths in the batched Figure 6 loop, solved a step per frame.

When the limiter changes a case's requested lengths, the per-case loop solves the pose of
the commanded lengths at once (:func:`~cueing.motion.loop.command_pose`: converged to
1e-12 m, then polished by one more Newton step).  That pose is only recorded and used as
the next solve's starting guess, so the batch need not have it in the same frame: it takes
one Newton-Raphson iteration of eq. (10) per frame for every solve in progress, riding
along in the inverse transformation's own batched step (a few more rows in one call,
instead of a few calls of their own), and writes the pose into the record when it is done.

The rule is :func:`~cueing.platform.batch.converge_batch`'s: a solve is done when
``|f_i| <= tol min_j L_j`` (eq. 6), and the step computed with that f is its polish; it
fails on a singular Jacobian, on a step beyond the bounds, or after ``max_iterations``.
The polished pose is the pose of the lengths to rounding whatever the path to it, so the
batch agrees with the per-case loop to rounding (``tests/test_batch.py``).

Shapes: P solves in progress; lengths and poses (P, 6); ``order`` the leg order of the
inverse's geometry (:func:`~cueing.platform.batch.pivot_order`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["PendingPoses"]


class PendingPoses:
    """Pose solves in progress: case, frame, lengths L (m), iterate x, iterations used.

    Parameters
    ----------
    order : ndarray (6,)
        The leg order the rows are handed to the Newton step in.
    bounds : (float, float)
        Largest translation (m) and rotation (rad) step; a larger one is divergence.
    tol : float
        Convergence tolerance on the lengths, m.
    """

    def __init__(self, order, bounds, tol=1e-12, max_iterations=50):
        self.order = np.asarray(order)
        self.tol, self.max_iterations = float(tol), int(max_iterations)
        self._step_bound = np.repeat(np.asarray(bounds, dtype=float), 3)
        self.case = np.empty(0, dtype=int)
        self.frame = np.empty(0, dtype=int)
        self.L = np.empty((0, 6))
        self.x = np.empty((0, 6))
        self.used = np.empty(0, dtype=int)

    def __len__(self):
        return self.case.size

    def add(self, cases, k, L, guess):
        """Start solves for ``cases`` (n,) of frame ``k``: lengths L (n, 6), from ``guess``."""
        self._keep(np.ones(self.case.size, dtype=bool), cases, np.full(cases.size, k),
                   L, guess, np.zeros(cases.size, dtype=int))

    def rows(self):
        """``(x (P, 6), squared lengths (P, 6) in ``order``)`` for the Newton step, or None."""
        if not self.case.size:
            return None
        L2 = self.L[:, self.order]
        return self.x, L2 * L2

    def advance(self, new, step, singular, f):
        """Take the Newton step computed for :meth:`rows` (``new``, ``step`` (P, 6),
        ``singular`` (P,), ``f`` (6, P)); returns ``(done, failed)``, the solves that ended
        (and are removed): ``(cases, frames, poses)`` with the polished poses, and
        ``(cases, frames, poses, L)`` with the last iterates and the lengths."""
        ok = ~singular & (np.abs(step) <= self._step_bound).all(axis=1)   # NaN: not ok
        done = np.abs(f).max(axis=0) <= self.tol * self.L.min(axis=1)     # converged at x
        go_on = ~done & ok & (self.used < self.max_iterations)
        failed = ~done & ~go_on
        pose = np.where((done & ok)[:, None], new, self.x)               # polished, or x
        out = (self.case[done], self.frame[done], pose[done])
        bad = (self.case[failed], self.frame[failed], pose[failed], self.L[failed])
        self.x[go_on] = new[go_on]
        self.used[go_on] += 1
        self._keep(go_on)
        return out, bad

    def latest(self, k):
        """``(cases, iterates)`` of the solves of frame ``k`` still in progress."""
        mine = self.frame == k
        return self.case[mine], self.x[mine]

    def drop(self, b, k):
        """Forget the solves of case ``b`` from frame ``k`` on (the case stopped at k)."""
        self._keep(~((self.case == b) & (self.frame >= k)))

    def take_all(self):
        """Remove and return every solve in progress: ``(cases, frames, L, x)``."""
        out = (self.case, self.frame, self.L, self.x)
        self._keep(np.zeros(self.case.size, dtype=bool))
        return out

    def _keep(self, mask, cases=None, frames=None, L=None, x=None, used=None):
        """Keep the rows ``mask`` and append the given new ones."""
        parts = [(self.case[mask], self.frame[mask], self.L[mask], self.x[mask],
                  self.used[mask])]
        if cases is not None:
            parts.append((cases, frames, L, x, used))
        self.case, self.frame, self.L, self.x, self.used = (
            np.concatenate(p) if len(p) > 1 else p[0] for p in zip(*parts))
