"""What the servo can track, as linear rows of the MPC washout's QP (issue 21, item 5).

The servo of :mod:`cueing.motion.servo` is linear between its limits: per actuator the
second-order position loop ``H(s)`` (with or without velocity feed-forward) behind a
transport delay ``tau``.  Its tracking error, the actual position minus the command due
(``docs/servo.md``; ``RunResult.servo``), is ``e = (H(s) e^{-s tau} - 1) cmd``.  For the
smooth commands a washout gives, the low-frequency (Taylor) expansion

    e ~ c1 cmd' + c2 cmd'' + c3 cmd'''

is accurate (the tests check it against :class:`cueing.motion.MotionBase`); with
feed-forward ``c1 = -tau`` (the delay), ``c2 = tau^2 / 2 - 1 / wn^2``,
``c3 = -tau^3 / 6 + tau / wn^2 + 2 zeta / wn^3``.  The legs are nearly linear in the pose
over the error's few millimetres, so the same expansion holds per pose axis; the MPC bounds
it at every block end (velocity ``V_i``, acceleration ``u_i``, and the change of
acceleration per mean block duration as the jerk) by ``servo_spec_fraction`` times the
paper's position specification :data:`cueing.constants.SERVO_SPEC` (3.074 mm, 0.8726 mrad),
as an exact-penalty soft constraint (:mod:`cueing.washout.mpc_solver`).
"""

from __future__ import annotations

import math

import numpy as np

from ..constants import SERVO_SPEC
from ..platform.actuators import ServoParams

__all__ = ["servo_error_coefficients", "servo_spec", "ServoRows"]


def _series(num, den, order):
    """Power-series coefficients (order + 1,) of num(s) / den(s), both lowest power first."""
    out = np.zeros(order + 1)
    num = np.concatenate([num, np.zeros(order + 1)])
    for k in range(order + 1):
        acc = num[k] - sum(den[j] * out[k - j] for j in range(1, min(k, len(den) - 1) + 1))
        out[k] = acc / den[0]
    return out


def servo_error_coefficients(servo: ServoParams) -> tuple[float, float, float]:
    """``(c1, c2, c3)`` (s, s^2, s^3) of the tracking error ``e ~ c1 v + c2 a + c3 j``.

    ``servo`` is the one servo description, :class:`cueing.platform.actuators.ServoParams`
    (``omega`` rad/s, ``damping``, ``delay`` s, ``feedforward``); the series of
    ``H(s) e^{-s tau} - 1``.
    """
    wn, z, tau = servo.omega, servo.damping, servo.delay
    num = [wn * wn, 2.0 * z * wn] if servo.feedforward else [wn * wn]
    h = _series(np.asarray(num, float), np.array([wn * wn, 2.0 * z * wn, 1.0]), 3)
    d = np.array([(-tau) ** k / math.factorial(k) for k in range(4)])
    g = np.convolve(h, d)[:4]
    return float(g[1]), float(g[2]), float(g[3])


def servo_spec(fraction: float) -> np.ndarray:
    """The bound (6,) on the predicted error per pose axis: ``fraction`` x SERVO_SPEC, m, rad."""
    return fraction * np.array([SERVO_SPEC[0]] * 3 + [SERVO_SPEC[1]] * 3)


class ServoRows:
    """Affine map from the stacked input ``U`` (N*6,) to the predicted servo error (K*6,)
    at the first ``K = min(blocks, N)`` block ends.

    ``E(U) = M U + m(v0, u_prev)`` with ``M = c1 kron(Sv, I6) + c2 I + c3 kron(D / hm, I6)``,
    ``Sv`` the block-end velocity map, ``D`` the difference ``u_i - u_{i-1}`` and ``hm`` the
    mean duration of blocks ``i - 1`` and ``i`` (``dt`` for the first, against ``u_prev``).
    """

    def __init__(self, grid, servo: ServoParams, fraction: float, blocks: int):
        self.coef = servo_error_coefficients(servo)
        c1, c2, c3 = self.coef
        n, h = grid.n, grid.h
        hm = np.concatenate([[h[0]], 0.5 * (h[1:] + h[:-1])])
        D = (np.eye(n) - np.eye(n, k=-1)) / hm[:, None]
        k = min(int(blocks), n)
        self.M = np.kron((c1 * grid.Sv + c2 * np.eye(n) + c3 * D)[:k], np.eye(6))
        self.c1, self.jerk0 = c1, c3 / hm[0]
        self.n = k
        self.bound = np.tile(servo_spec(fraction), k)

    def offset(self, v0, u_prev) -> np.ndarray:
        """``m`` (K*6,): the initial velocity's lag and the jerk against the last input."""
        m = np.tile(self.c1 * np.asarray(v0, float), self.n)
        m[:6] -= self.jerk0 * np.asarray(u_prev, float)
        return m
