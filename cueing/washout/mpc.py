"""The limit-aware optimal washout: model predictive control posed in CasADi.

Every frame the washout plans the platform's pose acceleration over a horizon (default
2.4 s, 12 move-blocked input knots, the first one frame long) so that the cues the pilot
*perceives* on the platform follow those perceived in the aircraft, while the platform
washes out towards neutral and never leaves its limits.  The limits are the true ones:
the six actuator lengths of the extension transformation (TN D-7067 eq. 3) inside the
stroke less a margin, the actuator rates and accelerations through the leg Jacobian, the
Table I rates and accelerations, and a terminal rest (the plan can always stop inside the
stroke).  The formulation (condensed real-time-iteration QP, linearised about the shifted
previous plan) is in :mod:`cueing.washout.mpc_solver`, the model in
:mod:`cueing.washout.mpc_model`, the parameters in :class:`MPCParams`; ``docs/mpc.md``
gives the design, the measured timings and the comparison with the classical washout.

The first block of each plan is executed exactly (``dt``); before it is, its true lengths
(eq. 3, not the linearisation) are checked against the stroke.  A failed, late (past
``deadline_ms``, in real time only: see :attr:`MPCWashout.realtime`) or unsafe solve falls back to the shifted previous plan if its predicted
true lengths stay inside the stroke, else to a braking path towards neutral within the
Table I limits; each fallback is counted with its cause (:meth:`MPCWashout.summary`).

Initial state of each plan: the velocity is the plan's own (the previous plan evaluated one
frame on; no differentiation of measured poses); the pose is the predicted one corrected
by ``feedback_gain`` times the difference between the measured and the predicted pose.
"""

from __future__ import annotations

import math
import time
from typing import ClassVar

import numpy as np

from ..errors import ConfigError
from ..constants import G
from ..perception.pilot_cues import body_rates_from_euler
from ..perception.rotation_cues import added_rotation
from ..platform import Platform
from ..platform.actuators import actuator_limits
from .base import WashoutOutput, WashoutResult, check_cue, check_history
from .mpc_fallback import Fallback
from .mpc_params import MPCParams

__all__ = ["MPCParams", "MPCWashout"]


def _params(params) -> MPCParams:
    if params is None:
        return MPCParams()
    if isinstance(params, MPCParams):
        return params
    if isinstance(params, dict):
        return MPCParams.model_validate(params)
    raise ConfigError(f"expected MPCParams, a mapping or None, found {type(params).__name__}",
                      key="washout.params", value=params)


def _leg_limits(platform):
    """Actuator rate (m/s) and acceleration (m/s^2) limits: the servo's, as
    :func:`cueing.platform.actuators.actuator_limits` derives them (0.638 m/s and 8.21 m/s^2
    on Langley)."""
    return actuator_limits(platform)


class MPCWashout:
    """Model-predictive washout with the exact actuator-length constraints.

    Parameters
    ----------
    dt : float
        Frame period, s (default 0.01).
    params : MPCParams, dict or None
        Parameters (see :class:`MPCParams`; a dict is validated by pydantic).
    platform : cueing.Platform, optional
        Default :meth:`Platform.langley` (with Table I).

    Attributes
    ----------
    dt, params, platform
    problem : RTIProblem or NLPProblem
        The solver, built once.
    fallbacks : int
        Frames that executed a fallback instead of a fresh solve.
    solve_ms : list of float
        Wall time of every step, ms (the whole step): in :meth:`summary` only, never a
        per-frame signal (a record must not depend on the machine's load).
    realtime : bool
        False (the default, every offline run): the step is a function of its inputs,
        the SQP iterations counted by ``max_iterations`` alone and ``deadline_ms`` unused,
        so a run gives the same record on any machine under any load (a run config that
        gives ``deadline_ms`` to an offline run is refused,
        :func:`cueing.runs.build.check_offline`).  True (``cueing live``, ``cueing bench
        mpc``): the wall clock may cut the extra iterations short and a step past
        ``deadline_ms`` falls back (counted as ``late``).
    """

    signals: ClassVar[dict[str, tuple[str, ...]]] = {
        "iterations": ("count",), "fallback": ("flag",), "stroke_margin": ("min",),
        "tilt_rate": ("p", "q", "r"), "body_rate": ("p", "q", "r")}
    """Per-frame signals, all functions of the inputs (no wall clock): SQP iterations solved
    (0 when the first failed), 1 when a fallback was executed, the smallest distance of an
    executed length to the ends of the stroke (m), the rotation added beyond the aircraft's
    (:func:`cueing.perception.rotation_cues.added_rotation` of the commanded attitude rates
    ``phi', theta', psi'`` at the end of the frame against the aircraft's ``p, q, r``,
    rad/s: the tilt rate) and the platform's total commanded body rates (rad/s)."""

    def __init__(self, dt: float = 0.01, params=None, *, platform=None, g: float = G,
                 realtime: bool = False):
        if not (isinstance(dt, (int, float)) and math.isfinite(dt) and 0 < dt <= 0.1):
            raise ValueError(f"dt: expected a frame period in (0, 0.1] s, found {dt!r}")
        self.dt = float(dt)
        self.params = _params(params)
        self.platform = Platform.langley() if platform is None else platform
        self.g = float(g)
        self.realtime = bool(realtime)
        self.problem = self._build_problem()
        self.grid = self.problem.grid
        self._fade = np.exp(-np.outer(self.grid.tau - self.grid.h, self.params.reference_decay))
        self._lo, self._hi = (float(v) for v in self.platform.length_limits)
        self._fallback = Fallback(self)
        self._preview = None
        self.reset()
        self.step(np.array([0.0, 0.0, -self.g]), np.zeros(3))   # first-call set-up, untimed
        self.reset()

    def _build_problem(self):
        if self.params.solver == "ipopt":
            from .mpc_nlp import NLPProblem

            return NLPProblem(self.platform, self.dt, self.params, self.g,
                              _leg_limits(self.platform))
        from .mpc_solver import RTIProblem

        return RTIProblem(self.platform, self.dt, self.params, self.g,
                          _leg_limits(self.platform))

    def __repr__(self):
        p = self.params
        return (f"MPCWashout(dt={self.dt:g}, horizon={p.horizon:g} s, knots={p.knots}, "
                f"solver={p.solver!r})")

    # -- trim ---------------------------------------------------------------------
    def _trim_attitude(self, f0):
        s = math.sin(0.3)
        th = math.asin(min(max(f0[0] / self.g, -s), s))
        ph = -math.asin(min(max(f0[1] / (self.g * math.cos(th)), -s), s))
        return th, ph

    def reset(self, f0=None, w0=None) -> WashoutOutput:
        """Start at trim for constant cues ``f0`` (3,) m/s^2, ``w0`` (3,) rad/s; at rest.

        The trim is the attitude whose gravity gives the sustained specific force (tilt,
        at most 0.3 rad); defaults: a pilot at rest, ``(0, 0, -g)`` and 0, the neutral
        pose.  Vestibular states start at their steady state for the cues held.  Clears
        the plan, the counters and the preview position (not the preview itself).
        """
        f0 = np.array([0.0, 0.0, -self.g]) if f0 is None else check_cue(f0, "f0").copy()
        w0 = np.zeros(3) if w0 is None else check_cue(w0, "w0").copy()
        th, ph = self._trim_attitude(f0)
        self._p = np.array([0.0, 0.0, 0.0, 0.0, th, ph])
        self._v = np.zeros(6)
        self._u = np.zeros(6)
        self._plan = np.zeros((self.grid.n, 6))
        self._solved = None                             # (U, frame) of the last good solve
        perc = self.problem.perc
        c_sim = self._cues(self._u, self._p, self._v)
        self._xs = perc.steady(c_sim)
        self._xa = perc.steady(self._ac_cue(f0, w0))
        self._k = 0
        self.fallbacks = 0
        self.fallback_causes: dict = {}
        self.fallback_actions: dict = {}
        self.limit_violations = {"predicted": 0, "executed": 0}
        self.iterations_extra = 0                       # second SQP iterations done
        self.solve_ms: list = []
        self.prepare_ms: list = []
        self._prepared = None                           # (frame, p0, U_bar, Prepared) ahead
        self._iters = 0
        self._inside = True
        self._last = [0.0] * 9
        if hasattr(self.problem, "reset_duals"):
            self.problem.reset_duals()
        return WashoutOutput(self._p.copy(), np.zeros(6), np.zeros(6))

    # -- helpers ------------------------------------------------------------------
    def _ac_cue(self, f, w):
        c = np.empty(6)
        c[:3] = f
        c[2] += self.g                                  # f - f_ref, f_ref = (0, 0, -g)
        c[3:] = w
        return c

    def _cues(self, u, p, v):
        """Platform cues ``[f - f_ref, w]`` (6,) for acceleration, excursion and rate."""
        c = self.problem.kin.cues(u, p, v)[0][:, 0].copy()
        c[2] += self.g
        return c

    def lengths(self, excursion) -> np.ndarray:
        """True actuator lengths (..., 6) of pose excursions (..., 6), eq. (3), m."""
        return self.platform.leg_lengths(np.asarray(excursion) + self.platform.neutral_pose)

    def length1(self, excursion) -> np.ndarray:
        """True actuator lengths (6,) of one pose excursion (6,): the CasADi eq. (3), m."""
        return self.problem.kin.lengths1(excursion + self.platform.neutral_pose)[0][:, 0].copy()

    def _shifted_plan(self):
        """The previous plan one frame on, on the new grid (block starts), (N, 6)."""
        g = self.grid
        start = g.tau - g.h + self.dt                  # new block starts in the old time
        idx = np.searchsorted(g.tau, start + 1e-9, side="right")
        out = np.zeros((g.n, 6))
        ok = idx < g.n
        out[ok] = self._plan[idx[ok]]
        return out

    def _reference(self, c_now):
        """Aircraft cues over the horizon (N, 6): held, or the oracle preview, each faded
        by ``exp(-reference_decay tau_i)`` at the block starts ``tau_i``."""
        if not (self.params.preview and self._preview is not None):
            return self._fade * c_now
        c_all = self._preview
        starts = np.rint((self.grid.tau - self.grid.h) / self.dt).astype(int)
        return self._fade * c_all[np.minimum(self._k + starts, len(c_all) - 1)]

    def set_preview(self, t, f, w):
        """Oracle preview for offline profiles: the whole cue history t (N,), f, w (N, 3).

        Step ``k`` after :meth:`reset` is taken to be at ``t[k]``; with
        ``params.preview`` the aircraft cues of the coming blocks replace the held cue.
        """
        t, f, w = check_history(t, f, w, self.dt)
        c = np.hstack([f, w])
        c[:, 2] += self.g
        self._preview = c

    # -- one frame ----------------------------------------------------------------
    def _initial_state(self, feedback):
        p0 = self._p
        if feedback is not None:
            fb = check_cue(feedback, "feedback", 6)
            if self.params.feedback_gain > 0.0:
                p0 = p0 + self.params.feedback_gain * (fb - p0)
        return p0, self._v

    def prepare(self):
        """The real-time iteration's preparation phase: linearise and factor the next
        frame's QP about the shifted plan from the predicted state, all that the next cue
        does not enter (``RTIProblem.prepare``), leaving :meth:`step` the feedback phase.
        For a host to call once a frame's command is out (the Figure 6 loop does); timed
        in :attr:`prepare_ms`.  A step with nothing prepared for its frame and state (a
        ``feedback_gain`` that moved it) prepares itself, to the same result."""
        if self._prepared is not None or not hasattr(self.problem, "prepare"):
            return
        t0 = time.perf_counter()
        U_bar = self._shifted_plan()
        try:
            prep = self.problem.prepare(self._p, self._v, self._u, U_bar, self._xs)
        except Exception:  # noqa: BLE001 -- the step prepares again and reports what fails
            return
        self._prepared = (self._k, self._p, U_bar, prep)
        self.prepare_ms.append((time.perf_counter() - t0) * 1e3)

    def _take_prepared(self, p0):
        """(U_bar, Prepared) of :meth:`prepare` if made for this frame and state, else
        (the shifted plan, None)."""
        ahead, self._prepared = self._prepared, None
        if ahead is not None and ahead[0] == self._k and ahead[1] is p0:
            return ahead[2], ahead[3]
        return self._shifted_plan(), None

    def _solve(self, t0, p0, v0, U_bar, ref, prepared=None):
        """Real-time iterations: one QP, another about its answer while its true predicted
        lengths leave the stroke (and, in real time, 30 % of the deadline is left).
        ``prepared``: the first QP's :meth:`prepare`.  Returns (solution, cause or None)."""
        sol = None
        lin = U_bar
        self._iters = 0
        for it in range(self.params.max_iterations):
            extra = {} if prepared is None or it else {"prepared": prepared}
            try:
                sol = self.problem.solve(p0, v0, self._u, lin, (self._xs, self._xa), ref,
                                         **extra)
            except Exception as exc:  # noqa: BLE001 -- a solver must never stop the loop
                return None, f"solver: {type(exc).__name__}"
            if not sol.success:
                return sol, f"solver: {sol.status or 'failed'}"
            self._iters += 1
            self._inside = self._predicted_inside(p0, v0, sol.U)   # kept for the count
            if self._inside or it + 1 == self.params.max_iterations:
                break
            if self.realtime:
                left = self.params.deadline_ms - (time.perf_counter() - t0) * 1e3
                if left < 0.3 * self.params.deadline_ms:
                    break
            lin = sol.U
            self.iterations_extra += 1
        return sol, None

    def _predicted_inside(self, p0, v0, U) -> bool:
        L = self.lengths(self.grid.trajectory(p0, v0, U)[0])
        return bool(L.min() >= self._lo and L.max() <= self._hi)

    def _execute(self, p0, v0, u0):
        dt = self.dt
        p1 = p0 + dt * v0 + 0.5 * dt * dt * u0
        v1 = v0 + dt * u0
        return p1, v1

    def _stroke_margin(self, lengths):
        return float(min(lengths.min() - self._lo, self._hi - lengths.max()))

    def step(self, f, w, feedback=None) -> WashoutOutput:
        """One frame: cues ``f`` (3,) m/s^2, ``w`` (3,) rad/s; optional measured excursion.

        Returns the commanded excursion for the end of this frame, its velocity and the
        acceleration held over the frame (each (6,)).
        """
        t0 = time.perf_counter()
        c_ac = self._ac_cue(check_cue(f, "f"), check_cue(w, "w"))
        p0, v0 = self._initial_state(feedback)
        U_bar, prepared = self._take_prepared(p0)
        sol, cause = self._solve(t0, p0, v0, U_bar, self._reference(c_ac), prepared)
        late = self.realtime and (time.perf_counter() - t0) * 1e3 > self.params.deadline_ms
        if cause is None and late:
            cause = "late"
        if cause is None:
            U = sol.U
            p1, v1 = self._execute(p0, v0, U[0])
            L1 = self.length1(p1)
            if not (L1.min() >= self._lo and L1.max() <= self._hi):
                cause = "executed frame outside the stroke"
        if cause is not None:
            U, p1, v1, L1 = self._fallback.plan(cause, p0, v0, U_bar)
        else:
            self._solved = (U, self._k)
            self._check_prediction()
        self._commit(U, p1, v1, L1, c_ac, cause is not None)
        self.solve_ms.append((time.perf_counter() - t0) * 1e3)
        return WashoutOutput(p1, v1, U[0].copy())

    def set_servo(self, servo):
        """Plan for what this servo (a ``ServoParams``) tracks: see
        :mod:`cueing.washout.mpc_servo` (the run path passes the run's servo)."""
        self.problem.set_servo(servo)
        self._prepared = None

    def _check_prediction(self):
        """Count a solved plan whose true lengths at a grid point leave the stroke (the
        check :meth:`_solve` made of the plan it returned).

        (A fallback's plan is checked by the fallback itself: the exact continuation frame
        by frame inside the stroke less half the margin, or the braking path.)"""
        if not self._inside:
            self.limit_violations["predicted"] += 1

    def _commit(self, U, p1, v1, L1, c_ac, fell_back):
        """Advance the state, the vestibular models and the plan after a frame."""
        perc = self.problem.perc
        mid_p = 0.5 * (self._p + p1)
        c_sim = self._cues(U[0], mid_p, 0.5 * (self._v + v1))
        self._xs = perc.step(self._xs, c_sim)
        self._xa = perc.step(self._xa, c_ac)
        margin = self._stroke_margin(L1)
        if margin < 0:
            self.limit_violations["executed"] += 1
        self._p, self._v, self._u, self._plan = p1, v1, U[0].copy(), U
        self._k += 1
        w_cmd = body_rates_from_euler(p1[3:], v1[3:])
        self._last[:] = [float(self._iters), 1.0 if fell_back else 0.0, margin,
                         *added_rotation(v1[[5, 4, 3]], c_ac[3:]), *w_cmd]

    def frame_signals(self) -> list:
        """The last step's :attr:`signals` values, in declaration order."""
        return list(self._last)

    def summary(self) -> dict:
        """Fallback count, causes and actions, limit violations, step-time statistics
        (``solve_ms_*``: :meth:`step`, the cues-to-command latency) and those of the
        preparations between frames (``prepare_ms_*``, 0 when none was made)."""
        ms = np.asarray(self.solve_ms) if self.solve_ms else np.zeros(1)
        pm = np.asarray(self.prepare_ms)
        return {"type": "mpc", "frames": len(self.solve_ms), "fallbacks": self.fallbacks,
                "fallback_causes": dict(self.fallback_causes),
                "fallback_actions": dict(self.fallback_actions),
                "limit_violations": dict(self.limit_violations),
                "extra_iterations": self.iterations_extra,
                "solve_ms_median": float(np.median(ms)),
                "solve_ms_p99": float(np.percentile(ms, 99)),
                "solve_ms_max": float(ms.max()),
                "prepare_ms_median": float(np.median(pm)) if self.prepare_ms else 0.0,
                "prepare_ms_p99": float(np.percentile(pm, 99)) if self.prepare_ms else 0.0,
                "solver": self.params.solver, "horizon_s": round(float(self.grid.tau[-1]), 9),
                "knots": self.grid.n}

    def run(self, t, f, w) -> WashoutResult:
        """A whole history open loop after :meth:`reset` at the first cues.

        With ``params.preview`` the history itself is the oracle preview.  Signals: those
        of :attr:`signals` (``iterations``, ``fallback``, ``stroke_margin`` (N, 1) each,
        ``tilt_rate``, ``body_rate`` (N, 3) each).
        """
        t, f, w = check_history(t, f, w, self.dt)
        self.reset(f[0], w[0])
        if self.params.preview:
            self.set_preview(t, f, w)
        n = t.size
        out = [np.empty((n, 6)) for _ in range(3)]
        sig = np.empty((n, 9))
        for k in range(n):
            o = self.step(f[k], w[k])
            out[0][k], out[1][k], out[2][k] = o
            sig[k] = self._last
        cols, start = {}, 0
        for name, suffixes in self.signals.items():
            cols[name] = sig[:, start:start + len(suffixes)]
            start += len(suffixes)
        return WashoutResult(t, *out, cols)
