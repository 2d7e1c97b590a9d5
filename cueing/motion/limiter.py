"""The guard between washout and servo: commanded lengths never leave the stroke.

Works on actuator lengths, where the stroke is a box: each frame, per actuator, the
commanded rate is clipped to the servo's rate limit, to the change its acceleration limit
allows, and to the rate from which it can still stop before the stroke (less ``margin``)
at that acceleration, in frames (:func:`stop_rate`, the exact inverse of
:func:`braking_distance`: an actuator held at its stop rate brakes at the full
acceleration limit and comes to rest exactly at the end).  Stopping before the end wins
over the acceleration limit when they conflict (it only can after a violation upstream);
a final clip to the stroke makes the guarantee unconditional.  Every intervention is
recorded.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from ..errors import ConfigError, StrokeError

__all__ = ["Limiter", "Intervention", "braking_distance", "stop_rate"]


def braking_distance(v, a, dt):
    """Distance (m) an actuator at rate ``v >= 0`` (m/s) still covers when it brakes at
    ``a`` (m/s^2) in frames of ``dt`` (s): the rates ``v - a dt, v - 2 a dt, ...`` down to 0,
    each held one frame, ``dt (m v - a dt m (m + 1) / 2)`` with ``m = floor(v / (a dt))``
    (``v^2 / (2 a) - v dt / 2`` when ``v`` is a multiple of ``a dt``; ``v^2 / (2 a)`` as
    ``dt -> 0``).  Floats or arrays."""
    dv = a * dt
    m = np.floor(v / dv)
    return m * dt * (v - 0.5 * dv * (m + 1.0))


def stop_rate(a, dt, room):
    """Largest rate (m/s) towards an end ``room`` (m) away from which an actuator, after
    one frame at that rate, still stops before the end braking at ``a`` (m/s^2):
    the inverse of ``v dt + braking_distance(v)``, piecewise linear in ``room``,
    ``v = room / ((m + 1) dt) + a dt m / 2`` with ``m = floor((sqrt(1 + 8 room / (a dt^2))
    - 1) / 2)`` (the rates ``k a dt`` are reached at ``room = a dt^2 k (k + 1) / 2``).
    Held there frame after frame, the rate falls by exactly ``a dt`` per frame: braking
    uses the whole acceleration limit.  Floats or arrays; ``room < 0`` counts as 0."""
    r = np.maximum(room, 0.0)
    m = np.floor(0.5 * (np.sqrt(1.0 + 8.0 * r / (a * dt * dt)) - 1.0))
    return r / ((m + 1.0) * dt) + 0.5 * a * dt * m


@dataclass(frozen=True)
class Intervention:
    """One actuator limited in one frame: the time (s), actuator (1-6), the binding limit
    (``"velocity"``, ``"acceleration"``, ``"stroke"``), requested and limited length (m)."""

    t: float
    actuator: int
    kind: str
    requested: float
    limited: float

    def as_dict(self):
        return asdict(self)


class Limiter:
    """Length-space limiter.

    Parameters
    ----------
    platform : cueing.Platform
    dt : float
        Frame time, s.
    velocity_limit, acceleration_limit : float
        Actuator rate (m/s) and acceleration (m/s^2) limits (those of the servo).
    margin : float
        Distance kept from each end of the stroke, m.

    Its batch form (B cases stepped as arrays, for sweeps) is
    :class:`cueing.motion.batch_blocks.BatchLimiter`, the same arithmetic on (B, 6) arrays;
    ``tests/test_batch.py`` holds them equal.  A change here is a change there.
    """

    def __init__(self, platform, dt, velocity_limit, acceleration_limit, margin=0.0):
        lo, hi = (float(v) for v in platform.length_limits)
        if not (0.0 <= margin < 0.5 * (hi - lo)):
            raise ConfigError(f"found {margin!r}; expected a value in [0, {0.5 * (hi - lo):g}) m "
                              "(less than half the stroke)", key="limiter.margin", value=margin)
        for name, value in (("velocity_limit", velocity_limit),
                            ("acceleration_limit", acceleration_limit)):
            if not (np.isfinite(value) and value > 0):
                raise ConfigError(f"found {value!r}; expected a positive number",
                                  key=f"servo.{name}", value=value)
        self.platform = platform
        self.dt = float(dt)
        self.lo, self.hi = lo + margin, hi - margin
        self.vmax, self.amax = float(velocity_limit), float(acceleration_limit)
        self.margin = float(margin)
        self.reset()

    def reset(self, lengths=None):
        """At rest at ``lengths`` (6,); the neutral lengths by default.

        Raises :class:`~cueing.errors.StrokeError` if a length is outside the stroke less
        the margin: the limiter can only guarantee what it starts inside.
        """
        L = self.platform.neutral_lengths if lengths is None else lengths
        L = np.array(L, dtype=float)
        bad = np.flatnonzero(~((L >= self.lo) & (L <= self.hi)))
        if bad.size:
            i = int(bad[0])
            raise StrokeError(f"limiter: the start puts actuator {i + 1} at {L[i]:.6g} m, outside "
                              f"the stroke less the margin [{self.lo:g}, {self.hi:g}] m")
        self.length = L
        self.velocity = np.zeros(6)
        self.interventions: list[Intervention] = []
        self.t = 0.0
        self.limited = False
        return self

    def _stop_rate(self, room):
        """:func:`stop_rate` at this limiter's acceleration limit and frame time."""
        return stop_rate(self.amax, self.dt, room)

    def _admissible(self, req, v_req) -> bool:
        """The three limits of :meth:`step` for every actuator, on plain floats (fast)."""
        a, dt, vmax, lo, hi = self.amax, self.dt, self.vmax, self.lo, self.hi
        dv_max = a * dt
        for Lr, vr, vp in zip(req.tolist(), v_req.tolist(), self.velocity.tolist()):
            speed = abs(vr)
            if speed > vmax or abs(vr - vp) > dv_max:
                return False
            m = math.floor(speed / dv_max)                  # braking_distance from L_req
            stop = m * dt * (speed - 0.5 * dv_max * (m + 1.0))
            if not (lo <= Lr <= hi) or (vr > 0 and Lr + stop > hi) or (vr < 0 and Lr - stop < lo):
                return False
        return True

    def step(self, requested, t=None) -> np.ndarray:
        """Limit one frame's requested lengths (6,) m; returns the commanded lengths (6,).

        ``self.limited`` tells whether any actuator was limited in this frame.
        """
        self.t = self.t + self.dt if t is None else float(t)
        req = np.asarray(requested, dtype=float)
        if req.shape != (6,) or not math.isfinite(sum(req.tolist())):
            raise ConfigError(f"limiter: expected six finite requested lengths (m) at t = "
                             f"{self.t:.4f} s, found {req.tolist()} (the washout's request)")
        L, v, dt = self.length, self.velocity, self.dt
        v_req = (req - L) / dt
        self.limited = not self._admissible(req, v_req)
        if not self.limited:
            self.length, self.velocity = req, v_req
            return req
        up = np.minimum(v + self.amax * dt, self.vmax)
        dn = np.maximum(v - self.amax * dt, -self.vmax)
        # the stop rates bound last: where they cross the acceleration limit (only after a
        # violation upstream), stopping before the end wins, at either end
        v_new = np.clip(np.clip(v_req, dn, up), -self._stop_rate(L - self.lo),
                        self._stop_rate(self.hi - L))
        L_new = np.clip(L + v_new * dt, self.lo, self.hi)
        self._record(req, L_new, v, v_new)
        self.length, self.velocity = L_new, (L_new - L) / dt
        return L_new

    def _record(self, req, L_new, v, v_new):
        for i in np.flatnonzero(np.abs(L_new - req) > 1e-12):
            if abs(v_new[i]) >= self.vmax * (1 - 1e-12):
                kind = "velocity"
            elif abs(v_new[i] - v[i]) >= self.amax * self.dt * (1 - 1e-9):
                kind = "acceleration"
            else:
                kind = "stroke"
            self.interventions.append(Intervention(round(self.t, 9), int(i) + 1, kind,
                                                   float(req[i]), float(L_new[i])))

    def summary(self) -> dict:
        """Counts of interventions per kind and actuator, and the largest correction (m)."""
        out = {"count": len(self.interventions), "by_kind": {}, "by_actuator": {},
               "max_correction": 0.0}
        for rec in self.interventions:
            out["by_kind"][rec.kind] = out["by_kind"].get(rec.kind, 0) + 1
            out["by_actuator"][rec.actuator] = out["by_actuator"].get(rec.actuator, 0) + 1
            out["max_correction"] = max(out["max_correction"], abs(rec.requested - rec.limited))
        return out


