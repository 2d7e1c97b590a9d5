"""The servo-rate stage: every washout's command within what the servo tracks (issue 21).

The servo's tracking error, the actual pose minus the command due (``docs/servo.md``,
``RunResult.servo``), is to first orders ``e ~ c1 v + c2 a + c3 j``
(:func:`cueing.washout.mpc_servo.servo_error_coefficients` of the run's
:class:`~cueing.platform.actuators.ServoParams`: the one servo description, no second one
here).  The first two terms are ``c1 (v + T a)``, ``T = c2 / c1`` (76.7 ms for 8 Hz, 0.7,
5 ms), so the stage keeps, per pose axis of the command (:data:`POSE_AXES`),

    |v + T a| <= V = fraction * SERVO_SPEC_i / |c1|      (m/s on x, y, z; rad/s on psi,
                                                          theta, phi)

(0.553 m/s and 0.157 rad/s = 9.0 deg/s at fraction 0.9 with 5 ms): a ramp is commanded at
most at ``V`` (steady error ``c1 V``), and the rate approaches ``V`` no faster than the
servo's acceleration error allows, ``v' <= (V - v) / T``; what is left of the spec,
``(1 - fraction) SERVO_SPEC``, is the jerk term's and the truncation's.  Per frame, with the
acceleration ``(w - v) / dt`` of the rate ``w`` of this frame and ``g = T / dt``,

    w in [(g v - V) / (1 + g), (g v + V) / (1 + g)]                          (1)

It acts on the washout's pose request, before the extension transformation (eq. 3):

1. the wanted rate ``w = (D - k lag) / dt``, ``D = r - x`` (request minus the last command),
   ``lag`` the last frame's ``r - x``, ``k = 1 - CATCH_UP dt``: a command held back closes its
   lag geometrically (time constant 1 / CATCH_UP = 0.1 s), so it rejoins the request with
   its rate, without the rate jump of a plain rate limit that catches up;
2. ``w`` within (1) (where that binds, an intervention);
3. last, ``w`` within ``[min(0, D), max(0, D)] / dt``: never away from the request, never
   past it, so a step is approached monotonically without overshoot (this wins over (1));
4. within :data:`SNAP` of the request, the request itself.

Caught up (no lag) and within (1), the command is the request, bit for bit: below the bound
the stage is the identity.  ``T <= 0`` (a delay longer than ``sqrt(2) / wn``) leaves the rate
bound alone (``g = 0``); ``c1 = 0`` (no delay, feed-forward: a ramp is tracked without error)
leaves no bound: the stage is the identity.

Its batch form (B cases as (B, 6) arrays, for sweeps) is
:class:`cueing.motion.batch_blocks.BatchServoRate`, the same arithmetic (:func:`_rate_step`);
``tests/test_servo_rate.py`` holds them equal.  A change here is a change there.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from ..constants import POSE_AXES
from ..errors import ConfigError
from ..platform.actuators import ServoParams
from ..washout.mpc_servo import servo_error_coefficients, servo_spec

__all__ = ["ServoRate", "RateIntervention", "servo_rate_bounds", "rate_summary", "CATCH_UP",
           "SNAP"]

#: Rate (1/s) at which a command the bound held back closes its lag (time constant 0.1 s).
CATCH_UP = 10.0
#: A command this close to the request (m, rad) is the request (the lag's geometric decay
#: ends there).
SNAP = 1e-12


def servo_rate_bounds(servo: ServoParams, fraction: float) -> tuple[np.ndarray, float]:
    """``(V, T)``: the rate bound V (6,) per pose axis (m/s, m/s, m/s, rad/s, rad/s, rad/s)
    at which the servo's steady ramp error ``|c1| V`` is ``fraction`` x SERVO_SPEC (+inf
    where ``c1`` is 0), and the acceleration's time ``T = c2 / c1`` (s, 0 if negative)."""
    c1, c2, _ = servo_error_coefficients(servo)
    spec = servo_spec(float(fraction))
    if c1 == 0.0:
        return np.full(6, np.inf), 0.0
    return spec / abs(c1), max(c2 / c1, 0.0)


@dataclass(frozen=True)
class RateIntervention:
    """One pose axis held to the bound (1) in one frame: the time (s), the axis
    (:data:`POSE_AXES`), requested and commanded (absolute) pose component (m or rad)."""

    t: float
    axis: str
    requested: float
    limited: float

    def as_dict(self):
        return asdict(self)


def rate_summary(interventions, bound) -> dict:
    """``{count, frames, by_axis, max_correction, bound}`` of the stage's interventions
    (``max_correction`` per axis, m or rad; ``bound`` V (6,), m/s or rad/s)."""
    by_axis, worst = {}, dict.fromkeys(POSE_AXES, 0.0)
    for r in interventions:
        by_axis[r.axis] = by_axis.get(r.axis, 0) + 1
        worst[r.axis] = max(worst[r.axis], abs(r.requested - r.limited))
    return {"count": len(interventions), "frames": len({r.t for r in interventions}),
            "by_axis": by_axis, "max_correction": [worst[a] for a in POSE_AXES],
            "bound": [float(b) for b in bound]}


def _rate_step(r, x, v, lag, bound, g, keep, dt):
    """Steps 1-4 of the module docstring on arrays (per case (6,), or batched (B, 6) with
    ``g``, ``keep`` (B, 1)): the request ``r``, the last command ``x``, its rate ``v``,
    the last lag ``lag``, the bound V; returns (the command, where (1) bound)."""
    d = r - x
    lo, hi = np.minimum(d, 0.0) / dt, np.maximum(d, 0.0) / dt
    w = np.minimum(np.maximum((d - keep * lag) / dt, lo), hi)
    w_lo, w_hi = (g * v - bound) / (1.0 + g), (g * v + bound) / (1.0 + g)
    over = (w < w_lo) | (w > w_hi)
    w = np.minimum(np.maximum(np.minimum(np.maximum(w, w_lo), w_hi), lo), hi)
    out = x + w * dt
    return np.where(~over & (np.abs(r - out) <= SNAP), r, out), over


class ServoRate:
    """The bound on the washout's pose request (see the module docstring).

    Parameters
    ----------
    dt : float
        Frame time, s.
    bound : array (6,)
        The rate bound V per pose axis (m/s, rad/s; :func:`servo_rate_bounds`), > 0 or +inf.
    accel_time : float
        ``T = c2 / c1`` (s, >= 0; 0: a rate bound alone).
    catch_up : float or None
        Rate (1/s) at which a command held back closes its lag (:data:`CATCH_UP`); at most
        ``1 / dt``.
    """

    def __init__(self, dt, bound, accel_time=0.0, catch_up=None):
        b = np.asarray(bound, dtype=float)
        if b.shape != (6,) or not (b > 0).all() or not accel_time >= 0.0:
            raise ConfigError(f"found the bounds {np.asarray(bound).tolist()}, {accel_time!r} s; "
                              "expected six positive rate bounds (m/s, rad/s) and a time >= 0",
                              key="limiter.servo_spec_fraction")
        self.dt = float(dt)
        self.bound = b
        self.g = float(accel_time) / self.dt
        self.keep = 1.0 - min(CATCH_UP if catch_up is None else float(catch_up),
                              1.0 / self.dt) * self.dt
        self.reset(np.zeros(6))

    @classmethod
    def for_servo(cls, dt, servo: ServoParams, fraction):
        """The stage for ``servo`` at ``fraction`` of the spec; None when ``fraction`` is
        0 or None (off)."""
        if not fraction:
            return None
        return cls(dt, *servo_rate_bounds(servo, fraction))

    def reset(self, pose):
        """At rest at ``pose`` (6,), absolute (the loop's trim), caught up; no interventions."""
        self.pose = np.array(pose, dtype=float)
        self.request = self.pose.copy()
        self.rate = np.zeros(6)
        self.interventions: list[RateIntervention] = []
        self.limited = False
        self._caught_up = True                          # the last command is the request
        return self

    def step(self, pose, t=0.0) -> np.ndarray:
        """The requested pose (6,), absolute -> the command (6,) (module docstring)."""
        x, v, g, dt = self.pose, self.rate, self.g, self.dt
        lag, self.request = self.request - x, pose
        w = (pose - x) / dt
        # caught up and w inside (1): |(1 + g) w - g v| <= V, the same test as (1) times 1 + g
        if self._caught_up and not (np.abs((1.0 + g) * w - g * v) > self.bound).any():
            self.pose, self.rate, self.limited = pose, w, False    # the request itself
            return pose
        out, over = _rate_step(pose, x, v, lag, self.bound, g, self.keep, dt)
        self.limited = bool(over.any())
        self._caught_up = bool((out == pose).all())
        if self.limited:
            t = round(float(t), 9)
            for i in np.flatnonzero(over).tolist():
                self.interventions.append(RateIntervention(t, POSE_AXES[i], float(pose[i]),
                                                           float(out[i])))
        self.pose, self.rate = out, (out - x) / dt
        return out

    def summary(self) -> dict:
        """:func:`rate_summary` of this run's interventions."""
        return rate_summary(self.interventions, self.bound)
