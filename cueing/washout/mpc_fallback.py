"""What the MPC washout executes when a solve fails, is late, or would leave the stroke.

In order of preference:

1. the *shifted previous plan*: the last successfully solved plan continued exactly (its
   input at the current time since that solve; it ends at rest), if there is one and its
   true lengths (eq. 3) at every remaining frame up to its end, simulated exactly from the
   current state, lie inside the stroke less half the margin.  Executed open loop, it then
   stays inside to the end and stops there;
2. a *braking path towards neutral*: per axis the acceleration that drives the velocity at
   once towards a slow return velocity ``v_ref = clip(-p / brake_time, +-5 %`` of the
   Table I rate), i.e. maximal braking first, clipped to the Table I accelerations (less
   the rate margin); the plan is then forgotten (the next solve starts from zero input).

Every use is counted in the washout's ``fallbacks`` with its cause and the action taken.
"""

from __future__ import annotations

import numpy as np

__all__ = ["Fallback"]


class Fallback:
    """The fallback policy of one :class:`~cueing.washout.mpc.MPCWashout`."""

    def __init__(self, washout):
        self.w = washout
        pb = washout.problem
        self.a_max = pb.a_tab
        self.v_max = pb.v_tab
        half = 0.5 * washout.params.stroke_margin
        self.lo = washout._lo + half
        self.hi = washout._hi - half

    def _inside(self, lengths, lo, hi) -> bool:
        return bool(np.all(np.isfinite(lengths)) and lengths.min() >= lo and lengths.max() <= hi)

    def _remaining(self):
        """The last solved plan's inputs (M, 6) frame by frame from now to its end."""
        w = self.w
        U, k0 = w._solved
        s = (w._k - k0) * w.dt
        times = s + (np.arange(max(1, round((w.grid.tau[-1] - s) / w.dt))) + 0.5) * w.dt
        idx = np.searchsorted(w.grid.tau, times)
        out = np.zeros((times.size, 6))
        ok = idx < w.grid.n
        out[ok] = U[idx[ok]]
        return out

    def _shifted(self, p0, v0, U_bar):
        """The exact continuation of the last plan, if there is one and it stays inside;
        else None (no plan solved yet: nothing to continue, the braking path)."""
        w = self.w
        if w._solved is None:
            return None
        dt = w.dt
        u = self._remaining()
        v = v0 + dt * np.cumsum(u, axis=0)
        v_prev = np.vstack([v0, v[:-1]])
        P = p0 + np.cumsum(dt * v_prev + 0.5 * dt * dt * u, axis=0)
        if not self._inside(w.lengths(P), self.lo, self.hi):
            return None
        U = U_bar.copy()
        U[0] = u[0]
        L1 = w.length1(P[0])
        return U, P[0], v[0], L1

    def brake(self, p0, v0):
        """The braking input (6,): stop, then return slowly to neutral, within Table I."""
        v_ret = 0.05 * self.v_max / (1.0 - self.w.params.rate_margin)
        v_ref = np.clip(-p0 / self.w.params.brake_time, -v_ret, v_ret)
        return np.clip((v_ref - v0) / self.w.dt, -self.a_max, self.a_max)

    def plan(self, cause, p0, v0, U_bar):
        """Count the fallback and return ``(U (N, 6), p1, v1, L1)`` to execute."""
        w = self.w
        w.fallbacks += 1
        w.fallback_causes[cause] = w.fallback_causes.get(cause, 0) + 1
        out = self._shifted(p0, v0, U_bar)
        action = "shifted plan"
        if out is None:
            action = "brake"
            U = np.zeros_like(U_bar)
            U[0] = self.brake(p0, v0)
            p1, v1 = w._execute(p0, v0, U[0])
            L1 = w.length1(p1)
            out = (U, p1, v1, L1)
        if hasattr(w.problem, "reset_duals"):
            w.problem.reset_duals()
        w.fallback_actions[action] = w.fallback_actions.get(action, 0) + 1
        return out
