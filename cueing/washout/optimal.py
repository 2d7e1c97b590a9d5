"""The optimal (LQ) washout of Sivan, Ish-Shalom & Huang (1982), per coupled channel.

In the form Reid & Nahon and Telban & Cardullo (NASA CR-2005-213747) use it, channel by
channel: surge-pitch, sway-roll, heave, yaw.  Each channel's state holds the vestibular
models of :mod:`cueing.perception` driven by the difference of simulator and aircraft cues
(otolith on specific force, semicircular canal on angular rate), the platform states
(integral of displacement, displacement, velocity; the tilt angle in the coupled channels,
whose gravity component enters the simulator's specific force ``f_s = x'' +- g theta``) and
a first-order noise filter for each aircraft cue.  The cost
``E[e' Q e + x_d' R_d x_d + u' R u]`` (``e`` the perceived error, ``x_d`` the platform
states, ``u`` the platform acceleration and tilt rate) is minimised by ``u = -K x``, solved
once at construction with python-control's ``lqr`` including the cross term ``N`` (see
:mod:`cueing.washout.optimal_design` and ``docs/washout.md``).  The result is a linear filter
from aircraft cues to platform motion, discretised with zero-order hold and stepped as one
:class:`cueing.lti.DiscreteLTI`.

Per frame: ``d = L(K_in (f - f_rest))``, ``L(K_in w)`` per axis (``f_rest = (0, 0, -g)``;
``L`` the smooth limiter of the classical washout), then the filter.  With ``feedback`` (the
measured pose excursion), the measured platform pose and its rate replace the modelled ones
in the control law and in the simulator cues (Figure 6; ``docs/washout.md``).
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ..lti import DiscreteLTI, discretize, stack
from ..perception import CANAL_SETS, OTOLITH_SETS, canal_tf, otolith_tf
from ..constants import G
from ..errors import ConfigError
from ..platform import Platform
from . import optimal_design as od
from .base import WashoutOutput, WashoutResult, check_cue, check_history

__all__ = ["OptimalWashout", "OptimalParams", "CoupledChannelParams", "HeaveParams",
           "YawParams"]

_CFG = ConfigDict(extra="forbid", frozen=True)
_W = "weight on "


def _weight(default, what, unit):
    return Field(default, ge=0.0, allow_inf_nan=False, description=f"{_W}{what}, {unit}")


def _bandwidth(default, what):
    return Field(default, gt=0.0, allow_inf_nan=False,
                 description=f"bandwidth of the first-order noise filter modelling {what}, rad/s")


class CoupledChannelParams(BaseModel):
    """Surge-pitch or sway-roll channel: input conditioning, LQ weights, noise bandwidths."""

    model_config = _CFG
    gain: float = Field(1.0, ge=0.0, le=10.0, description="scale of the specific-force "
                        "deviation from rest, 1")
    limit: float = Field(2.0, gt=0.0, description="smooth limit of the scaled specific-force "
                         "deviation, m/s^2 (inf: none); bounds the sustained tilt and its rate")
    rate_gain: float = Field(1.0, ge=0.0, le=10.0, description="scale of the angular rate, 1")
    rate_limit: float = Field(0.2, gt=0.0, description="smooth limit of the scaled angular "
                              "rate, rad/s (inf: none)")
    w_f: float = _weight(1.0, "the perceived specific-force error", "(m/s^2)^-2")
    w_w: float = _weight(10.0, "the perceived angular-rate error", "(rad/s)^-2")
    w_int: float = _weight(0.01, "the integral of displacement", "(m s)^-2")
    w_x: float = _weight(0.03, "the displacement", "m^-2")
    w_v: float = _weight(0.1, "the velocity", "(m/s)^-2")
    w_tilt: float = _weight(0.01, "the tilt angle", "rad^-2")
    r_a: float = Field(0.1, gt=0.0, allow_inf_nan=False,
                       description=f"{_W}the platform acceleration, (m/s^2)^-2")
    r_w: float = Field(1000.0, gt=0.0, allow_inf_nan=False,
                       description=f"{_W}the tilt rate, (rad/s)^-2")
    b_f: float = _bandwidth(0.005, "the aircraft specific force")
    b_w: float = _bandwidth(1.0, "the aircraft angular rate")


class HeaveParams(BaseModel):
    """Heave channel: input conditioning, LQ weights, noise bandwidth."""

    model_config = _CFG
    gain: float = Field(1.0, ge=0.0, le=10.0, description="scale of the specific-force "
                        "deviation from rest, 1")
    limit: float = Field(2.0, gt=0.0, description="smooth limit of the scaled deviation, "
                         "m/s^2 (inf: none)")
    w_f: float = _weight(1.0, "the perceived specific-force error", "(m/s^2)^-2")
    w_int: float = _weight(0.01, "the integral of displacement", "(m s)^-2")
    w_x: float = _weight(0.1, "the displacement", "m^-2")
    w_v: float = _weight(0.1, "the velocity", "(m/s)^-2")
    r_a: float = Field(0.1, gt=0.0, allow_inf_nan=False,
                       description=f"{_W}the platform acceleration, (m/s^2)^-2")
    b_f: float = _bandwidth(0.2, "the aircraft specific force")


class YawParams(BaseModel):
    """Yaw channel: input conditioning, LQ weights, noise bandwidth."""

    model_config = _CFG
    rate_gain: float = Field(1.0, ge=0.0, le=10.0, description="scale of the yaw rate, 1")
    rate_limit: float = Field(0.2, gt=0.0, description="smooth limit of the scaled yaw rate, "
                              "rad/s (inf: none)")
    w_w: float = _weight(1.0, "the perceived yaw-rate error", "(rad/s)^-2")
    w_int: float = _weight(0.01, "the integral of the yaw angle", "(rad s)^-2")
    w_x: float = _weight(0.1, "the yaw angle", "rad^-2")
    w_v: float = _weight(1.0, "the yaw rate", "(rad/s)^-2")
    r_a: float = Field(0.1, gt=0.0, allow_inf_nan=False,
                       description=f"{_W}the yaw acceleration, (rad/s^2)^-2")
    b_w: float = _bandwidth(1.0, "the aircraft yaw rate")


class OptimalParams(BaseModel):
    """All parameters of :class:`OptimalWashout` (defaults: chosen for the Langley base)."""

    model_config = _CFG
    surge_pitch: CoupledChannelParams = Field(default_factory=CoupledChannelParams,
                                              description="surge-pitch channel")
    sway_roll: CoupledChannelParams = Field(default_factory=CoupledChannelParams,
                                            description="sway-roll channel")
    heave: HeaveParams = Field(default_factory=HeaveParams, description="heave channel")
    yaw: YawParams = Field(default_factory=YawParams, description="yaw channel")
    canal: Literal[tuple(CANAL_SETS)] = Field("chalmers", description="semicircular-canal "
                                              "parameter set of cueing.perception")
    otolith: Literal[tuple(OTOLITH_SETS)] = Field("chalmers", description="otolith parameter "
                                                  "set of cueing.perception")
    limiter_knee: float = Field(0.5, ge=0.0, lt=1.0, description="fraction of each limit "
                                "below which the input limiter is exactly linear, 1")


def _soft(u: float, limit: float, knee: float) -> float:
    """Smooth limiter, as ``cueing.washout.classical.smooth_limit`` (scalar)."""
    if math.isinf(limit):
        return u
    kl, a = knee * limit, abs(u)
    if a <= kl:
        return u
    span = limit - kl
    return math.copysign(kl + span * math.tanh((a - kl) / span), u)


_CHANNELS = ("surge_pitch", "sway_roll", "heave", "yaw")


def _solve(name, model):
    """:func:`optimal_design.solve`, its failure (no stabilising solution: weights that
    leave the platform's integrators free) as a ConfigError naming the channel."""
    try:
        return od.solve(model)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ConfigError(f"the LQ design has no stabilising solution ({exc}); expected "
                          "weights on the platform states (w_int, w_x, w_v) that are not all "
                          "zero", key=f"washout.params.{name}") from None


def design_channels(params: OptimalParams, g: float = G) -> dict:
    """The four LQ designs (:class:`optimal_design.ChannelDesign`) for ``params``."""
    oto = od.vestibular_matrices(otolith_tf(params.otolith))
    can = [od.vestibular_matrices(canal_tf(params.canal, i)) for i in range(3)]
    out = {}
    for name, canal, sign in (("surge_pitch", can[1], g), ("sway_roll", can[0], -g)):
        c = getattr(params, name)
        out[name] = _solve(name, od.coupled_model(oto, canal, sign, c.w_f, c.w_w, c.w_int,
                                                  c.w_x, c.w_v, c.w_tilt, c.r_a, c.r_w, c.b_f,
                                                  c.b_w))
    h, y = params.heave, params.yaw
    out["heave"] = _solve("heave", od.heave_model(oto, h.w_f, h.w_int, h.w_x, h.w_v, h.r_a,
                                                  h.b_f))
    out["yaw"] = _solve("yaw", od.yaw_model(can[2], y.w_w, y.w_int, y.w_x, y.w_v, y.r_a, y.b_w))
    return out


def channel_filter(design):
    """The continuous washout filter of one channel as a python-control ``ss``.

    Inputs ``[d (cues), delta (measured platform states)]``; outputs: coupled channel
    ``[x, x', x'', theta, theta']``, heave and yaw ``[q, q', q'']``.
    """
    import control

    m = design.model
    A_c, B_c, K_f, K_d, E = od.closed_loop(design)
    n = A_c.shape[0]
    I = np.eye(n)
    idx = [m.n_v + i for i in m.measured]
    rows = [I[m.n_v + 1], I[m.n_v + 2], -K_f[0]]               # q, q', q'' = u_1
    feed = [np.zeros(m.n_d), np.zeros(m.n_d), -K_d[0]]
    if m.B.shape[1] == 2:                                        # theta (state), theta' = u_2
        rows += [I[m.n_v + 3], -K_f[1]]
        feed += [np.zeros(m.n_d), -K_d[1]]
    C = np.vstack(rows)
    D = np.hstack([np.vstack(feed), np.zeros((len(rows), len(idx)))])
    D[2, m.n_d:] = -K_f[0, idx]                                  # u on the measured states
    if m.B.shape[1] == 2:
        D[4, m.n_d:] = -K_f[1, idx]
    return control.ss(A_c, np.hstack([B_c, E]), C, D)


class OptimalWashout:
    """Optimal (LQ) washout; see the module docstring and ``docs/washout.md``.

    Parameters
    ----------
    dt : float
        Frame period, s.
    params : OptimalParams, dict or None
        Parameters (a dict is validated by :meth:`OptimalParams.model_validate`).
    platform : cueing.Platform, optional
        The base the design is for (default ``Platform.langley()``); kept as ``platform``.

    Attributes
    ----------
    designs : dict of str -> ChannelDesign
        The LQ solutions (``K``, ``P``, closed-loop poles) of ``surge_pitch``, ``sway_roll``,
        ``heave``, ``yaw``.
    filters : dict of str -> control.StateSpace
        The continuous washout filters (:func:`channel_filter`).
    block : DiscreteLTI
        All four filters stacked and discretised (ZOH).
    tilt_rate : list of 2 floats
        Pitch and roll rates of the last step, rad/s.
    """

    signals = {"tilt_rate": ("theta", "phi")}

    def __init__(self, dt: float = 1.0 / 60.0, params=None, *, platform=None):
        if params is None:
            params = OptimalParams()
        elif not isinstance(params, OptimalParams):
            params = OptimalParams.model_validate(params)
        self.params = params
        self.platform = Platform.langley() if platform is None else platform
        self.designs = design_channels(params)
        self.filters = {k: channel_filter(self.designs[k]) for k in _CHANNELS}
        self.block: DiscreteLTI = stack(*[discretize(self.filters[k], dt, name=k)
                                          for k in _CHANNELS], name="optimal")
        self.dt = self.block.dt
        sp, sr, hv, yw = (getattr(params, k) for k in _CHANNELS)
        self._cond = ((sp.gain, sp.limit), (sr.gain, sr.limit), (hv.gain, hv.limit),
                      (sr.rate_gain, sr.rate_limit), (sp.rate_gain, sp.rate_limit),
                      (yw.rate_gain, yw.rate_limit))
        self._knee = params.limiter_knee
        self._f_rest = (0.0, 0.0, -G)
        self.reset()

    def __repr__(self):
        return f"OptimalWashout(dt={self.dt:g})"

    def _inputs(self, f, w):
        """Conditioned cue deviations ``[fx, q, fy, p, fz, r]`` (the filters' input order)."""
        c, k, fr = self._cond, self._knee, self._f_rest
        fx, fy, fz = (_soft(c[i][0] * (f[i] - fr[i]), c[i][1], k) for i in range(3))
        p, q, r = (_soft(c[3 + i][0] * w[i], c[3 + i][1], k) for i in range(3))
        return [fx, q, fy, p, fz, r]

    def reset(self, f0=None, w0=None) -> WashoutOutput:
        """Start at the filters' steady state for the cues ``f0`` (3,), ``w0`` (3,) held.

        Defaults: a pilot at rest, ``(0, 0, -g)`` and 0, for which every state is zero.  A
        sustained specific force starts tilted (the steady tilt of the design) and at zero
        displacement (the integral states make every steady displacement zero).
        """
        f0 = [0.0, 0.0, -G] if f0 is None else check_cue(f0, "f0").tolist()
        w0 = [0.0, 0.0, 0.0] if w0 is None else check_cue(w0, "w0").tolist()
        self._d = self._inputs(f0, w0)
        u0 = self._block_input(self._d, [0.0] * 10)
        self.block.reset(u0=u0)
        y = self.block.dc_gain() @ np.array(u0)
        pose = [y[0], y[5], y[10], y[13], y[3], y[8]]
        self._pose_prev = pose
        self._delta_prev = [0.0] * 6
        self._rate_prev = [0.0, 0.0, 0.0]
        self.tilt_rate = [0.0, 0.0]
        zero = np.zeros(6)
        return WashoutOutput(np.array(pose), zero, zero.copy())

    def summary(self) -> dict:
        """Nothing beyond the recorded signals: the design is fixed at construction."""
        return {"type": "optimal"}

    def frame_signals(self) -> list:
        """Values of :attr:`signals` for the last step: ``[theta', phi']``, rad/s."""
        return list(self.tilt_rate)

    def _delta(self, feedback):
        """Measured minus modelled platform states, in the filters' delta input order."""
        meas = check_cue(feedback, "feedback", 6).tolist()
        prev = self._pose_prev
        dp = [meas[i] - prev[i] for i in range(6)]            # pose discrepancy (6)
        dv = [(dp[i] - self._delta_prev[i]) / self.dt for i in range(6)]
        self._delta_prev = dp
        # surge-pitch [x, x', theta], sway-roll [y, y', phi], heave [z, z'], yaw [psi, psi']
        return [dp[0], dv[0], dp[4], dp[1], dv[1], dp[5], dp[2], dv[2], dp[3], dv[3]]

    @staticmethod
    def _block_input(d, delta):
        """The stacked filters' input: per channel its cues, then its delta."""
        return [d[0], d[1], *delta[0:3], d[2], d[3], *delta[3:6], d[4], *delta[6:8], d[5],
                *delta[8:10]]

    def _advance(self, f, w, delta):
        self._d = self._inputs(f, w)
        y = self.block.step(self._block_input(self._d, delta)).tolist()
        # outputs: surge [x x' x'' th th'], sway [y y' y'' ph ph'], heave [z z' z''],
        # yaw [psi psi' psi'']
        pose = [y[0], y[5], y[10], y[13], y[3], y[8]]
        rate = [y[14], y[4], y[9]]                              # psi', theta', phi'
        vel = [y[1], y[6], y[11], *rate]
        acc = [y[2], y[7], y[12], y[15], (rate[1] - self._rate_prev[1]) / self.dt,
               (rate[2] - self._rate_prev[2]) / self.dt]
        self._rate_prev = rate
        self._pose_prev = pose
        self.tilt_rate = [rate[1], rate[2]]
        return pose, vel, acc

    def step(self, f, w, feedback=None) -> WashoutOutput:
        """One frame.

        Parameters
        ----------
        f : array_like (3,)
            Specific force at the pilot station, body axes, m/s^2.
        w : array_like (3,)
            Angular velocity (p, q, r), rad/s.
        feedback : array_like (6,), optional
            Measured pose excursion ``[x, y, z, psi, theta, phi]`` (m, rad) from the
            inverse transformation; its pose and (differenced) rate replace the modelled
            platform states in the control law.  None: open loop.

        Returns
        -------
        WashoutOutput
            Commanded pose excursion, velocity, acceleration, each (6,).
        """
        f = check_cue(f, "f").tolist()
        w = check_cue(w, "w").tolist()
        delta = [0.0] * 10 if feedback is None else self._delta(feedback)
        return WashoutOutput(*(np.array(v) for v in self._advance(f, w, delta)))

    def run(self, t, f, w) -> WashoutResult:
        """A whole history open-loop, after :meth:`reset` at ``f[0]``, ``w[0]``.

        Returns
        -------
        WashoutResult
            ``pose``, ``velocity``, ``acceleration`` (N, 6); signals ``tilt_rate`` (N, 2)
            (pitch, roll rates, rad/s) and ``input`` (N, 6), the conditioned cue deviations
            ``[fx, q, fy, p, fz, r]``.
        """
        t, f, w = check_history(t, f, w, self.dt)
        self.reset(f[0], w[0])
        n = t.size
        out = [np.empty((n, 6)) for _ in range(3)]
        sig = {"tilt_rate": np.empty((n, 2)), "input": np.empty((n, 6))}
        zero = [0.0] * 10
        for k, (fk, wk) in enumerate(zip(f.tolist(), w.tolist())):
            pose, vel, acc = self._advance(fk, wk, zero)
            out[0][k], out[1][k], out[2][k] = pose, vel, acc
            sig["tilt_rate"][k] = self.tilt_rate
            sig["input"][k] = self._d
        return WashoutResult(t, out[0], out[1], out[2], sig)
