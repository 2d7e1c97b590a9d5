"""The coordinated adaptive washout of Parrish, Dieudonne & Martin (J. Aircraft 12(1), 1975).

Per channel, with the aircraft cue deviations from rest ``f`` (m/s^2, ``f - (0, 0, -g)``
per body axis) and ``w`` (rad/s), small-angle (linear) kinematics:

* translation (surge, sway, heave): ``x'' = p f - d x' - e x``;
* rotation with coordinated tilt (pitch from surge, roll from sway, sign ``s = +1`` for
  pitch, ``-1`` for roll): ``theta' = q w + s k f - c theta``; yaw: ``psi' = q r - c psi``;
* simulator cues: ``f_s = x'' + s g theta`` (the tilt's gravity component; heave
  ``f_s = z''``), ``w_s = theta'``.

The gains ``p`` (translational), ``q`` (rotational) and ``k`` (tilt) adapt by steepest
descent on ``J = 1/2 (f - f_s)^2 + 1/2 W_theta (w - w_s)^2 + 1/2 W_v x'^2 + 1/2 W_x x^2
(+ 1/2 W_a theta^2)``: ``g' = -G_g dJ/dg + lambda (g_0 - g)``, clipped to
``[g_min, g_max]``, the gradient from the sensitivity equations (for ``p``:
``s'' = f - d s' - e s``, ``s = dx/dp``; for ``k``: ``sigma' = s f - c sigma``; for ``q``:
``sigma' = w - c sigma``).  ``lambda`` (``recovery``, default small) pulls the gains back
towards their initial values; ``recovery = 0`` is the original algorithm.  Every linear part
is discretised exactly (zero-order hold on the frame's input).  See ``docs/washout.md``.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg
from pydantic import BaseModel, ConfigDict, Field, model_validator

from ..constants import G
from ..platform import Platform
from .base import WashoutOutput, WashoutResult, check_cue, check_history
from ..errors import ConfigError
from ..validation import finite_float

__all__ = ["AdaptiveWashout", "AdaptiveParams", "GainParams", "TranslationalParams",
           "RotationalParams", "YawParams"]

_CFG = ConfigDict(extra="forbid", frozen=True)


def _f(default, desc, **kw):
    return Field(default, allow_inf_nan=False, description=desc, **kw)


class GainParams(BaseModel):
    """One adaptive gain: initial value, floor and ceiling, adaptation rate.

    ``low`` is the gain's floor: adaptation never takes it lower, so it can never switch
    its channel off; it must be in ``(0, initial]`` unless the gain is fixed
    (``low = high``), and may be fixed at 0.
    """

    model_config = _CFG
    initial: float = _f(0.8, "initial (and recovery) value, unit of the gain")
    low: float = _f(0.1, "floor of the gain, in (0, initial] unless fixed (low = high); "
                    "unit of the gain", ge=0.0)
    high: float = _f(1.0, "upper bound, unit of the gain")
    rate: float = _f(1.0, "steepest-descent adaptation rate G (gain change per unit of "
                     "dJ/dgain per s)", ge=0.0)

    @model_validator(mode="after")
    def _ordered(self):
        if not self.low <= self.initial <= self.high:
            raise ConfigError(f"expected low <= initial <= high, found low = {self.low}, "
                             f"initial = {self.initial}, high = {self.high}")
        if self.low <= 0.0 and self.high > self.low:
            raise ConfigError(f"low: found {self.low}; expected a floor in (0, initial = "
                              f"{self.initial}]: a gain adapted down to 0 switches its "
                              "channel off (a fixed gain, low = high, may be 0)")
        return self


class TranslationalParams(BaseModel):
    """``x'' = p f - d x' - e x`` and its cost weights."""

    model_config = _CFG
    p: GainParams = Field(default_factory=lambda: GainParams(initial=0.8, low=0.05, rate=10.0),
                          description="translational gain p, 1")
    d: float = _f(2.5, "damping term d, 1/s", gt=0.0)
    e: float = _f(1.56, "stiffness term e, 1/s^2", gt=0.0)
    W_v: float = _f(1.0, "weight W_v on the platform velocity, (m/s^2)^2/(m/s)^2 = 1/s^2",
                    ge=0.0)
    W_x: float = _f(3.0, "weight W_x on the platform displacement, (m/s^2)^2/m^2 = 1/s^4",
                    ge=0.0)


class YawParams(BaseModel):
    """``psi' = q r - c psi`` and its cost weights (no tilt in yaw)."""

    model_config = _CFG
    q: GainParams = Field(default_factory=lambda: GainParams(initial=0.8, low=0.2, rate=1.0),
                          description="rotational gain q, 1")
    c: float = _f(0.3, "angular washout rate c, 1/s", gt=0.0)
    W_theta: float = _f(1.0, "weight W_theta on the angular-rate error, (m/s^2)^2/(rad/s)^2",
                        ge=0.0)
    W_a: float = _f(0.5, "weight W_a on the angle, (m/s^2)^2/rad^2", ge=0.0)


class RotationalParams(YawParams):
    """``theta' = q w + s k f - c theta``: yaw's keys and the tilt coordination ``k``."""

    k: GainParams = Field(default_factory=lambda: GainParams(initial=0.05, low=0.01, high=0.1,
                                                             rate=0.002),
                          description="tilt gain k, rad/s per m/s^2")
    c: float = _f(0.5, "angular washout rate c, 1/s", gt=0.0)
    W_theta: float = _f(10.0, "weight W_theta on the angular-rate error, (m/s^2)^2/(rad/s)^2",
                        ge=0.0)
    W_a: float = _f(1.0, "weight W_a on the angle, (m/s^2)^2/rad^2", ge=0.0)
    tilt_rate_limit: float = _f(math.radians(3.0), "largest rate of the tilt coordination's "
                                "part of the angle, rad/s (3 deg/s, Groen & Bles)", gt=0.0)
    tilt_max_angle: float = _f(math.radians(20.0), "largest tilt, rad", gt=0.0,
                               le=math.pi / 2)


class AdaptiveParams(BaseModel):
    """All parameters of :class:`AdaptiveWashout` (defaults chosen for the Langley base)."""

    model_config = _CFG
    surge: TranslationalParams = Field(default_factory=TranslationalParams, description="surge")
    sway: TranslationalParams = Field(default_factory=TranslationalParams, description="sway")
    heave: TranslationalParams = Field(
        default_factory=lambda: TranslationalParams(
            d=4.0, e=4.0, p=GainParams(initial=0.8, low=0.1, rate=10.0)),
        description="heave (no tilt to carry a sustained cue: a higher floor)")
    pitch: RotationalParams = Field(default_factory=RotationalParams,
                                    description="pitch, tilt-coordinated with surge")
    roll: RotationalParams = Field(default_factory=RotationalParams,
                                   description="roll, tilt-coordinated with sway")
    yaw: YawParams = Field(default_factory=YawParams, description="yaw")
    recovery: float = _f(0.02, "rate lambda pulling every gain back to its initial value, "
                         "applied after the bounds so that it acts on a gain held at its "
                         "floor or ceiling too, 1/s (0: the original algorithm)", ge=0.0,
                         lt=30.0)


def _gain_update(g, spec, grad, recovery, dt):
    """One frame of adaptation of gain ``g`` (``spec`` a :class:`GainParams`): the projected
    steepest-descent step ``P(g - dt G dJ/dg)`` (``P`` the clip to ``[low, high]``), then
    the recovery ``dt lambda (g_0 - g)``, clipped again.  Applied after the projection, the
    recovery moves a gain that sits on a bound back towards ``g_0`` by exactly
    ``dt lambda |g_0 - bound|`` however hard the gradient pushes outwards."""
    step = min(max(g - dt * spec.rate * grad, spec.low), spec.high)
    return min(max(step + dt * recovery * (spec.initial - g), spec.low), spec.high)


class _Channel:
    """One channel: optional translation (x, x'), optional rotation theta, gains, gradient.

    Written once for a case and for a batch: every state, gain and parameter is a float
    here and a (B,) array in :class:`cueing.washout.adaptive_batch._BatchChannel`, which
    overrides only the value-dependent branches (:meth:`_tilt`, :meth:`_tilt_drate`,
    :meth:`_advance_tilt`, :attr:`_update`) with their elementwise forms.
    """

    _update = staticmethod(_gain_update)      # one gain's adaptation step

    def __init__(self, dt, tr, rot, sign, g, recovery):
        self.dt, self.sign, self.g, self.rec = dt, sign, g, recovery
        self.tr, self.rot = tr, rot
        self.specs = []
        if tr is not None:
            A = np.array([[0.0, 1.0], [-tr.e, -tr.d]])
            M = scipy.linalg.expm(np.block([[A, np.array([[0.0], [1.0]])],
                                            [np.zeros((1, 3))]]) * dt)
            self.Phi, self.Gam = M[:2, :2].tolist(), M[:2, 2].tolist()   # ZOH
            self.specs.append(tr.p)
        if rot is not None:
            self.a = math.exp(-rot.c * dt)
            self.b = (1.0 - self.a) / rot.c
            self.specs.append(rot.q)
            if sign:
                self.specs.append(rot.k)
        self.reset()

    def reset(self):
        self.gains = [s.initial for s in self.specs]
        self.x = [0.0, 0.0]            # x, x'
        self.s = [0.0, 0.0]            # d[x, x']/dp
        self.th_q = 0.0                # the rotational cue's part of theta
        self.th_k = 0.0                # the tilt's part: th_k' = sat(s k f - c th_k)
        self.tilt_rate = 0.0           # th_k' of the last frame, rad/s
        self._tilt_r, self._sat = 0.0, False
        self.sig = [0.0, 0.0]          # d th_q / dq, d th_k / dk
        self.grad = [0.0] * len(self.specs)
        self.J = 0.0

    @property
    def th(self) -> float:
        """The platform angle: rotational cue plus tilt, rad."""
        return self.th_q + self.th_k

    def _tilt(self, f):
        """``(th_k', saturated)``: the tilt rate ``s k f - c th_k``, rate-limited, and held
        at the largest tilt angle."""
        if not self.sign:
            return 0.0, False
        rot = self.rot
        u = self.sign * self.gains[-1] * f - rot.c * self.th_k
        r = min(max(u, -rot.tilt_rate_limit), rot.tilt_rate_limit)
        if abs(self.th_k) >= rot.tilt_max_angle and r * self.th_k > 0.0:
            r = 0.0                                            # at the tilt limit
        return r, r != u

    def outputs(self, f, w):
        """Cues and motion of this frame for the current gains and states (no update)."""
        tr, rot = self.tr, self.rot
        acc = 0.0
        if tr is not None:
            acc = self.gains[0] * f - tr.d * self.x[1] - tr.e * self.x[0]   # x''
        rate = 0.0
        if rot is not None:
            i = 0 if tr is None else 1
            self._tilt_r, self._sat = self._tilt(f)
            rate = self.gains[i] * w - rot.c * self.th_q + self._tilt_r       # theta'
        f_s = acc + self.sign * self.g * self.th
        return acc, rate, f_s

    def cost_and_gradient(self, f, w, acc, rate, f_s):
        """J of this frame and dJ/d(gains) from the sensitivities (``docs/washout.md``)."""
        tr, rot, sg = self.tr, self.rot, self.sign
        ef, grad, J = f - f_s, [], 0.0
        if tr is not None:
            J += 0.5 * ef * ef + 0.5 * tr.W_v * self.x[1] ** 2 + 0.5 * tr.W_x * self.x[0] ** 2
            dacc = f - tr.d * self.s[1] - tr.e * self.s[0]                   # d x'' / dp
            grad.append(-ef * dacc + tr.W_v * self.x[1] * self.s[1]
                        + tr.W_x * self.x[0] * self.s[0])
        if rot is not None:
            ew = w - rate
            J += 0.5 * rot.W_theta * ew * ew + 0.5 * rot.W_a * self.th ** 2
            drate = (w - rot.c * self.sig[0], self._tilt_drate(f) if sg else 0.0)
            for j in range(2 if sg else 1):
                grad.append(-ef * sg * self.g * self.sig[j] * (tr is not None)
                            - rot.W_theta * ew * drate[j] + rot.W_a * self.th * self.sig[j])
        return J, grad

    def _tilt_drate(self, f):
        """``d th_k' / dk`` of this frame: ``s f - c sigma``, 0 while the tilt saturates."""
        return 0.0 if self._sat else self.sign * f - self.rot.c * self.sig[1]

    def advance(self, f, w):
        """One frame: outputs, cost, gradient, then gain update and state propagation."""
        acc, rate, f_s = self.outputs(f, w)
        self.J, self.grad = self.cost_and_gradient(f, w, acc, rate, f_s)
        pose = (self.x[0], self.th)
        vel = (self.x[1], rate)
        gains, update, rec, dt = list(self.gains), self._update, self.rec, self.dt
        self.gains = [update(g, spec, gr, rec, dt)
                      for g, spec, gr in zip(gains, self.specs, self.grad)]
        if self.tr is not None:                           # exact ZOH, gains of this frame
            P, Gm, u = self.Phi, self.Gam, gains[0] * f
            x, s = self.x, self.s
            self.x = [P[0][0] * x[0] + P[0][1] * x[1] + Gm[0] * u,
                      P[1][0] * x[0] + P[1][1] * x[1] + Gm[1] * u]
            self.s = [P[0][0] * s[0] + P[0][1] * s[1] + Gm[0] * f,
                      P[1][0] * s[0] + P[1][1] * s[1] + Gm[1] * f]
        if self.rot is not None:
            self._advance_rotation(f, w, gains)
        return pose, vel, acc

    def _advance_rotation(self, f, w, gains):
        """Exact ZOH for th_q and the unsaturated tilt; the saturated tilt moves at its
        limit (its sensitivity then holds: d th_k' / dk = 0)."""
        i = 0 if self.tr is None else 1
        a, b = self.a, self.b
        self.th_q = a * self.th_q + b * gains[i] * w
        self.sig[0] = a * self.sig[0] + b * w
        if self.sign:
            self._advance_tilt(f, gains[i + 1])

    def _advance_tilt(self, f, k):
        """The tilt th_k with gain ``k`` of this frame, held within the largest angle."""
        a, b, lim = self.a, self.b, self.rot.tilt_max_angle
        self.tilt_rate, sat = self._tilt_r, self._sat         # of this frame (outputs)
        if sat:
            self.th_k += self.tilt_rate * self.dt
        else:
            self.th_k = a * self.th_k + b * self.sign * k * f
            self.sig[1] = a * self.sig[1] + b * self.sign * f
        self.th_k = min(max(self.th_k, -lim), lim)


class _Frame:
    """The frame of the four channels, shared by :class:`AdaptiveWashout` (floats) and
    :class:`cueing.washout.adaptive_batch.AdaptiveBatch` ((B,) rows): it needs
    ``channels``, the trim cues ``_f0``, ``_w0`` (3 entries each), ``_rate_prev`` and
    ``dt``."""

    signals = {"gain": ("px", "py", "pz", "ptheta", "pphi", "ppsi", "ktheta", "kphi"),
               "tilt_rate": ("theta", "phi")}

    @property
    def gains(self) -> list:
        """Current gains in the order of ``signals["gain"]``."""
        c = self.channels
        sp, sr = c["surge_pitch"].gains, c["sway_roll"].gains
        return [sp[0], sr[0], c["heave"].gains[0], sp[1], sr[1], c["yaw"].gains[0], sp[2],
                sr[2]]

    def _advance(self, f, w):
        """One frame from cues ``f``, ``w`` (3 entries each): pose, velocity, acceleration
        (6 entries each: x y z m, psi theta phi rad, and their rates)."""
        f0, w0, c = self._f0, self._w0, self.channels
        (x, th), (vx, rth), ax = c["surge_pitch"].advance(f[0] - f0[0], w[1] - w0[1])
        (y, ph), (vy, rph), ay = c["sway_roll"].advance(f[1] - f0[1], w[0] - w0[0])
        (z, _), (vz, _), az = c["heave"].advance(f[2] - f0[2], 0.0)
        (_, ps), (_, rps), _ = c["yaw"].advance(0.0, w[2] - w0[2])
        prev, dt = self._rate_prev, self.dt
        rate = [rps, rth, rph]
        acc = [ax, ay, az, (rps - prev[0]) / dt, (rth - prev[1]) / dt, (rph - prev[2]) / dt]
        self._rate_prev = rate
        self.tilt_rate = [c["surge_pitch"].tilt_rate, c["sway_roll"].tilt_rate]
        return [x, y, z, ps, th, ph], [vx, vy, vz, *rate], acc


class AdaptiveWashout(_Frame):
    """Coordinated adaptive washout; see the module docstring and ``docs/washout.md``.

    Parameters
    ----------
    dt : float
        Frame period, s.
    params : AdaptiveParams, dict or None
    platform : cueing.Platform, optional
        Default ``Platform.langley()``.

    Notes
    -----
    ``feedback`` is accepted and checked but not used: the algorithm's platform states are
    its own model's (``docs/washout.md``, Feedback).
    """

    def __init__(self, dt: float = 1.0 / 60.0, params=None, *, platform=None):
        if not (finite_float(dt) or 0) > 0:
            raise ConfigError(f"dt: expected a positive frame period in s, found {dt!r}")
        if params is None:
            params = AdaptiveParams()
        elif not isinstance(params, AdaptiveParams):
            params = AdaptiveParams.model_validate(params)
        self.dt, self.params = float(dt), params
        self.platform = Platform.langley() if platform is None else platform
        p, r = params, params.recovery
        self.channels = {"surge_pitch": _Channel(dt, p.surge, p.pitch, 1.0, G, r),
                         "sway_roll": _Channel(dt, p.sway, p.roll, -1.0, G, r),
                         "heave": _Channel(dt, p.heave, None, 0.0, G, r),
                         "yaw": _Channel(dt, None, p.yaw, 0.0, G, r)}
        self.reset()

    def __repr__(self):
        return f"AdaptiveWashout(dt={self.dt:g})"

    def reset(self, f0=None, w0=None) -> WashoutOutput:
        """Gains at their initial values, states at rest.

        The cue deviations are taken from ``f0`` (default ``(0, 0, -g)``) and ``w0``
        (default 0), so those cues held give no motion.
        """
        f0 = [0.0, 0.0, -G] if f0 is None else check_cue(f0, "f0").tolist()
        w0 = [0.0, 0.0, 0.0] if w0 is None else check_cue(w0, "w0").tolist()
        self._f0, self._w0 = f0, w0
        for ch in self.channels.values():
            ch.reset()
        self._rate_prev = [0.0, 0.0, 0.0]
        self.tilt_rate = [0.0, 0.0]
        zero = np.zeros(6)
        return WashoutOutput(zero, zero.copy(), zero.copy())

    def summary(self) -> dict:
        """The gains at the end of the run, in the order of ``signals["gain"]``."""
        return {"type": "adaptive", "final_gains": dict(zip(self.signals["gain"], self.gains))}

    def frame_signals(self) -> list:
        """``gain`` (8) then ``tilt_rate`` (2) of the last step."""
        return self.gains + list(self.tilt_rate)

    def step(self, f, w, feedback=None) -> WashoutOutput:
        """One frame: cues f (3,) m/s^2, w (3,) rad/s; ``feedback`` (6,) checked, unused."""
        f = check_cue(f, "f").tolist()
        w = check_cue(w, "w").tolist()
        if feedback is not None:
            check_cue(feedback, "feedback", 6)
        return WashoutOutput(*(np.array(v) for v in self._advance(f, w)))

    def run(self, t, f, w) -> WashoutResult:
        """A whole history open-loop, after :meth:`reset` at ``f[0]``, ``w[0]``.

        Signals: ``gain`` (N, 8) in the order of ``signals["gain"]``, ``tilt_rate`` (N, 2),
        ``cost`` (N, 4) the instantaneous J of surge-pitch, sway-roll, heave, yaw.
        """
        t, f, w = check_history(t, f, w, self.dt)
        self.reset(f[0], w[0])
        n = t.size
        out = [np.empty((n, 6)) for _ in range(3)]
        sig = {"gain": np.empty((n, 8)), "tilt_rate": np.empty((n, 2)),
               "cost": np.empty((n, 4))}
        for k, (fk, wk) in enumerate(zip(f.tolist(), w.tolist())):
            sig["gain"][k] = self.gains                   # the gains used in frame k
            out[0][k], out[1][k], out[2][k] = self._advance(fk, wk)
            sig["tilt_rate"][k] = self.tilt_rate
            sig["cost"][k] = [ch.J for ch in self.channels.values()]
        return WashoutResult(t, out[0], out[1], out[2], sig)
