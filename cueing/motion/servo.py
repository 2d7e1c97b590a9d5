"""The motion base as six position servos, and the potentiometers that measure them.

Each actuator is a second-order position servo (natural frequency ``wn``, damping ``zeta``)
with a transport delay, velocity and acceleration limits and optional end-stop cushions.
With velocity feed-forward (the default, as motion-base servo controllers are built)

    L_ddot = wn^2 (u - L) + 2 zeta wn (u_dot - L_dot),   u = L_cmd(t - delay),

which tracks a constant-rate command without lag; without it the damping acts on L_dot
alone (``- 2 zeta wn L_dot``) and a ramp lags by ``2 zeta / wn``.  Limits:
``|L_dot| <= v_max``, ``|L_ddot| <= a_max``, the stroke's hard ends.

The linear part is discretised exactly, once: with feed-forward the command is taken as
moving linearly between frames (first-order hold, so ``u_dot`` is the frame's command
rate); without, as held over each frame (zero-order hold).  The limits are applied to each
frame's result.  The paper gives no servo dynamics, only the position
specification (3.074e-3 m, 8.726e-4 rad); the servo's parameters, their units and defaults
are described once, in :mod:`cueing.platform.actuators` (``ServoParams``, re-exported here);
``docs/servo.md``.
"""

from __future__ import annotations

import numpy as np

from ..errors import ConfigError
from ..platform.actuators import ServoParams     # the one servo description
from ..validation import check_lengths
from .limiter import braking_distance, stop_rate

__all__ = ["ServoParams", "MotionBase", "Potentiometers"]



class MotionBase:
    """Six actuator servos stepped at the frame time ``dt``.

    Parameters
    ----------
    platform : cueing.Platform
        Gives the stroke (hard end stops).
    dt : float
        Frame time, s.
    params : ServoParams, optional
        Defaults to ``ServoParams.for_platform(platform)``.

    Its batch form (B cases stepped as arrays, for sweeps) is
    :class:`cueing.motion.batch_blocks.BatchServo`, the same arithmetic on (B, 6) arrays;
    ``tests/test_batch.py`` holds them equal.  A change here is a change there.
    """

    def __init__(self, platform, dt: float, params: ServoParams | None = None):
        if not (np.isfinite(dt) and dt > 0):
            raise ConfigError(f"dt: expected a positive frame time in s, found {dt!r}")
        self.platform = platform
        self.dt = float(dt)
        self.params = ServoParams.for_platform(platform) if params is None else params
        Ad, Bp, Bn = self.params.discrete(self.dt)
        delay_frames = self.params.delay / self.dt
        n = int(np.floor(delay_frames + 1e-9))
        frac = max(delay_frames - n, 0.0)
        # One linear map does hold, delay and interpolation: with the commands c_j of the
        # last n + 3 frames, the servo input u_k = (1 - frac) c_{k-n} + frac c_{k-n-1}, and
        # x_{k+1} = Ad x_k + Bp u_{k-1} + Bn u_k = W @ [x_k; c_{k-n-2}; ...; c_k].
        W = np.zeros((2, 2 + n + 3))
        W[:, :2] = Ad
        W[:, 2] = Bp * frac                                # c_{k-n-2}
        W[:, 3] = Bp * (1.0 - frac) + Bn * frac            # c_{k-n-1}
        W[:, 4] = Bn * (1.0 - frac)                        # c_{k-n}
        self._W = W
        self._lo, self._hi = (float(v) for v in platform.length_limits)
        self._dv_max = self.params.acceleration_limit * self.dt
        self.reset()

    def reset(self, lengths=None):
        """At rest at ``lengths`` (6,), m; the neutral lengths by default."""
        L = self.platform.neutral_lengths if lengths is None else check_lengths(lengths)
        X = np.empty((self._W.shape[1], 6))     # [L; L_dot; the last n + 3 commands]
        X[0] = L
        X[1] = 0.0
        X[2:] = L
        self._X = X
        return self

    @property
    def length(self) -> np.ndarray:
        """Actual actuator lengths (6,), m."""
        return self._X[0].copy()

    @property
    def velocity(self) -> np.ndarray:
        """Actual actuator rates (6,), m/s."""
        return self._X[1].copy()

    def step(self, command) -> np.ndarray:
        """Advance one frame towards the commanded lengths (6,) m; returns actual lengths."""
        X = self._X
        X[2:-1] = X[3:]                                    # shift the command history
        X[-1] = command
        S_lin = self._W @ X                                # exact linear step
        dv = (S_lin[1] - X[1]).tolist()
        v_lin = S_lin[1].tolist()
        L_lin = S_lin[0].tolist()
        vmax, dvmax = self.params.velocity_limit, self._dv_max
        if (max(dv) <= dvmax and min(dv) >= -dvmax and max(v_lin) <= vmax
                and min(v_lin) >= -vmax and self.params.cushion == 0.0
                and min(L_lin) >= self._lo and max(L_lin) <= self._hi):
            X[:2] = S_lin
            return S_lin[0]
        S_new = self._limited_step(X[:2], S_lin)
        X[:2] = S_new
        return S_new[0]

    def _limited_step(self, S, S_lin):
        """A rate, acceleration, cushion or end-stop limit acts: integrate the limited rate."""
        p = self.params
        L, v = S
        v_new = np.clip(S_lin[1], v - self._dv_max, v + self._dv_max)
        v_new = np.clip(v_new, -p.velocity_limit, p.velocity_limit)
        limited = v_new != S_lin[1]
        if p.cushion > 0.0:
            v_new, limited = self._cushion(L, v, v_new, S_lin[0], limited)
        L_new = np.where(limited, L + 0.5 * (v + v_new) * self.dt, S_lin[0])
        hit = (L_new < self._lo) | (L_new > self._hi)
        L_new = np.clip(L_new, self._lo, self._hi)               # hard end stop
        v_new = np.where(hit, 0.0, v_new)
        return np.vstack([L_new, v_new])

    def _cushion(self, L, v, v_new, L_lin, limited):
        """The end-stop cushion: rates ``v_new`` (6,) m/s at the end of the frame, from the
        lengths ``L`` and rates ``v`` at its start, for the legs inside it (room ``r`` to an
        end below ``cushion``), and which legs are integrated as limited.

        After the frame (trapezoidal, ``r' = r - (v + v') dt / 2``) a leg in the cushion can
        still stop before the end braking at ``acceleration_limit`` ``a`` by ``a dt`` a
        frame: ``r' >= braking_distance(v') + v' dt / 2`` (the interpolation of
        ``v'^2 / (2 a)`` between the rates ``k a dt``, so ``v'^2 <= 2 a r'``).  The largest
        such ``v'`` is :func:`cueing.motion.limiter.stop_rate` of ``r - v dt / 2``: held
        there the rate falls by ``a dt`` a frame and the leg comes to rest exactly at the
        end.  A linear step (``L_lin``) that ends where the leg could not stop is taken
        trapezoidally too."""
        p, dt = self.params, self.dt
        a = p.acceleration_limit
        room_hi, room_lo = self._hi - L, L - self._lo
        in_hi, in_lo = room_hi < p.cushion, room_lo < p.cushion
        v_up = np.where(in_hi, stop_rate(a, dt, room_hi - 0.5 * v * dt), np.inf)
        v_dn = np.where(in_lo, stop_rate(a, dt, room_lo + 0.5 * v * dt), np.inf)
        speed = np.abs(v_new)
        stop = braking_distance(speed, a, dt) + 0.5 * speed * dt
        late = ((in_hi & (v_new > 0) & (self._hi - L_lin < stop))
                | (in_lo & (v_new < 0) & (L_lin - self._lo < stop)))
        v_out = np.clip(v_new, -v_dn, v_up)
        return v_out, limited | late | (v_out != v_new)

    def run(self, commands) -> np.ndarray:
        """Step through commanded lengths (N, 6) -> actual lengths (N, 6)."""
        C = check_lengths(commands)
        return np.stack([self.step(C[k]) for k in range(C.shape[0])])


class Potentiometers:
    """Length sensors: additive Gaussian noise then quantisation.

    Parameters
    ----------
    noise_std : float
        Standard deviation of the noise, m (default 0).
    quantum : float
        Resolution, m (0: none); readings are rounded to multiples of it.
    rng : numpy.random.Generator, optional
        Required when ``noise_std > 0``; pass a seeded one.
    """

    def __init__(self, noise_std: float = 0.0, quantum: float = 0.0, rng=None):
        for name, value in (("noise_std", noise_std), ("quantum", quantum)):
            if not (np.isfinite(value) and value >= 0):
                raise ConfigError(f"found {value!r}; expected a number >= 0 in m",
                                  key=f"sensors.{name}", value=value)
        if noise_std > 0 and not isinstance(rng, np.random.Generator):
            raise ConfigError("sensors: noise_std > 0 needs a seeded numpy.random.Generator "
                             f"(rng), found {type(rng).__name__}")
        self.noise_std = float(noise_std)
        self.quantum = float(quantum)
        self.rng = rng

    def measure(self, lengths) -> np.ndarray:
        """Measured lengths |l_i|_a, same shape as ``lengths``, m."""
        L = np.asarray(lengths, dtype=float)
        if self.noise_std > 0:
            L = L + self.rng.normal(0.0, self.noise_std, size=L.shape)
        if self.quantum > 0:
            L = np.round(L / self.quantum) * self.quantum
        return L
