"""The motion base's actuators, described once: each leg's position servo and its rate and
acceleration limits.

One description, one unit per quantity, used by every block that needs it:

* the servo model (:class:`cueing.motion.servo.MotionBase` steps :meth:`ServoParams.discrete`),
* the limiter (its rate and acceleration limits are the servo's, :mod:`cueing.runs.build`),
* the MPC washout's actuator constraints (:func:`actuator_limits`, :mod:`cueing.washout.mpc`),
* the run config's ``servo`` section (:class:`cueing.runs.config.ServoConfig`: the same keys
  in the same units, defaults from :mod:`cueing.constants`).

Units, stated once: the natural frequency in **Hz** (``natural_frequency_hz``, as in the run
config; the model's ``wn = 2 pi f`` in rad/s is :attr:`ServoParams.omega`, the one
conversion), the delay in s, lengths in m, the rate limit in m/s, the acceleration limit in
m/s^2.  The paper gives no servo dynamics (only the position specification,
:data:`cueing.constants.SERVO_SPEC`); the defaults are assumptions stated in
``docs/servo.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import control
import numpy as np
import scipy.linalg

from ..constants import (SERVO_ACCELERATION_LIMIT, SERVO_DAMPING, SERVO_DELAY,
                         SERVO_LIMIT_MARGIN, SERVO_NATURAL_FREQUENCY_HZ, SERVO_VELOCITY_LIMIT)
from ..errors import ConfigError
from .limits import single_dof_excursions

__all__ = ["ServoParams", "actuator_limits"]


def actuator_limits(platform, margin: float = SERVO_LIMIT_MARGIN) -> tuple[float, float]:
    """Actuator rate (m/s) and acceleration (m/s^2) limits that let every Table I limit be
    reached alone: the largest rate / acceleration any Table I rate / acceleration demands,
    applied alone, at neutral or at any single-DOF Table I limit pose, plus ``margin``
    (10 %), rounded to 1 mm/s and 0.01 m/s^2.  On the Langley base: 0.638 m/s and
    8.21 m/s^2.  A platform without Table I limits gets the defaults,
    :data:`~cueing.constants.SERVO_VELOCITY_LIMIT` and
    :data:`~cueing.constants.SERVO_ACCELERATION_LIMIT`."""
    if platform.limits is None:
        return SERVO_VELOCITY_LIMIT, SERVO_ACCELERATION_LIMIT
    exc, _ = single_dof_excursions(platform.limits)
    poses = platform.pose_from_excursion(np.vstack([np.zeros(6), exc]))
    J = np.abs(platform.leg_jacobian(poses))
    v = (J * platform.limits.velocity).max() * (1 + margin)
    a = (J * platform.limits.acceleration).max() * (1 + margin)
    return round(float(v), 3), round(float(a), 2)


@dataclass(frozen=True)
class ServoParams:
    """Parameters of one actuator servo (the same for all six).

    Attributes
    ----------
    natural_frequency_hz : float
        f, Hz (default 8); the model's ``wn = 2 pi f`` (rad/s) is :attr:`omega`.
    damping : float
        zeta, dimensionless (default 0.7).
    delay : float
        Transport delay from command to servo, s (default 0.005; fractional frames are
        interpolated linearly).
    velocity_limit, acceleration_limit : float
        Actuator rate (m/s) and acceleration (m/s^2) limits (:func:`actuator_limits` for a
        platform, :meth:`for_platform`).
    cushion : float
        Length of the end-stop cushion at each end of the stroke, m (0: none).  Inside it an
        actuator moving towards the end is slowed so it can stop before the end at
        ``acceleration_limit``, frame-exactly (:meth:`cueing.motion.servo.MotionBase._cushion`):
        it acts on the actual leg, when the servo overshoots the limiter's stop.
    feedforward : bool
        Velocity feed-forward of the command rate (default True).
    """

    natural_frequency_hz: float = SERVO_NATURAL_FREQUENCY_HZ
    damping: float = SERVO_DAMPING
    delay: float = SERVO_DELAY
    velocity_limit: float = SERVO_VELOCITY_LIMIT
    acceleration_limit: float = SERVO_ACCELERATION_LIMIT
    cushion: float = 0.0
    feedforward: bool = True

    def __post_init__(self):
        for name in ("natural_frequency_hz", "damping", "velocity_limit",
                     "acceleration_limit"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise ConfigError(f"found {value!r}; expected a positive number",
                                  key=f"servo.{name}", value=value)
        for name in ("delay", "cushion"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0):
                raise ConfigError(f"found {value!r}; expected a number >= 0",
                                  key=f"servo.{name}", value=value)

    @property
    def omega(self) -> float:
        """wn = 2 pi f, rad/s: the natural frequency as the model uses it."""
        return 2 * math.pi * self.natural_frequency_hz

    @classmethod
    def for_platform(cls, platform, margin: float = SERVO_LIMIT_MARGIN,
                     **overrides) -> "ServoParams":
        """The servo with the rate and acceleration limits of :func:`actuator_limits`
        (``overrides`` win: any field, in the units above)."""
        if platform.limits is None:
            return replace(cls(), **overrides)
        v, a = actuator_limits(platform, margin)
        return cls(**{"velocity_limit": v, "acceleration_limit": a, **overrides})

    def continuous(self):
        """The linear servo from command u to [L, L_dot] as a python-control system."""
        wn, z = self.omega, self.damping
        num = [2.0 * z * wn, wn * wn] if self.feedforward else [wn * wn]
        return control.tf(num, [1.0, 2.0 * z * wn, wn * wn])

    def discrete(self, dt):
        """Exact discretisation ``x+ = Ad x + Bp u_prev + Bn u`` with state x = [L, L_dot].

        Returns ``Ad`` (2, 2), ``Bp`` (2,), ``Bn`` (2,).  The command moves linearly from
        ``u_prev`` to ``u`` over the frame (first-order hold) with feed-forward, and is held
        at ``u`` (zero-order hold, ``Bp = 0``) without.
        """
        wn, z = self.omega, self.damping
        A = np.array([[0.0, 1.0], [-wn * wn, -2.0 * z * wn]])
        b_u = np.array([0.0, wn * wn])                      # on u
        b_ud = np.array([0.0, 2.0 * z * wn if self.feedforward else 0.0])   # on u_dot
        M = np.zeros((4, 4))                                # z = [L, L_dot, u, u_dot]
        M[:2, :2], M[:2, 2], M[:2, 3], M[2, 3] = A, b_u, b_ud, 1.0
        Phi = scipy.linalg.expm(M * dt)
        Ad, g_u, g_ud = Phi[:2, :2], Phi[:2, 2], Phi[:2, 3]
        if not self.feedforward:                            # zero-order hold
            return Ad, np.zeros(2), g_u
        return Ad, g_u - g_ud / dt, g_ud / dt               # u_dot = (u - u_prev) / dt
