"""Constants written once for the whole project: gravity, axis names, the servo defaults.

Conventions: ``docs/conventions.md``.  Everything here is plain Python (no imports), so
every layer, ``aircraft`` included, may use it.
"""

from __future__ import annotations

__all__ = [
    "G",
    "POSE_AXES",
    "CUE_AXES",
    "LEG_NAMES",
    "SERVO_SPEC",
    "SERVO_NATURAL_FREQUENCY_HZ",
    "SERVO_DAMPING",
    "SERVO_DELAY",
    "SERVO_SPEC_FRACTION",
    "SERVO_VELOCITY_LIMIT",
    "SERVO_ACCELERATION_LIMIT",
    "SERVO_LIMIT_MARGIN",
]

#: Standard gravity, m/s^2 (+g along the fixed frame's z, which points down).
G = 9.80665

#: Pose components in order, the paper's alpha: position (m) then yaw, pitch, roll (rad).
POSE_AXES = ("x", "y", "z", "psi", "theta", "phi")

#: Pilot-station cue components in order: specific force (m/s^2), then body rates (rad/s).
CUE_AXES = ("fx", "fy", "fz", "p", "q", "r")

#: Actuator names, 1-based as in the paper.
LEG_NAMES = tuple(f"L{i}" for i in range(1, 7))

#: The paper's servo position specification: (translation m, rotation rad), TN D-7067.
SERVO_SPEC = (3.074e-3, 8.726e-4)

#: Default actuator servo: natural frequency (Hz), damping ratio, transport delay (s).
#: Assumptions stated in ``docs/servo.md`` (the paper gives no servo dynamics).
SERVO_NATURAL_FREQUENCY_HZ = 8.0
SERVO_DAMPING = 0.7
SERVO_DELAY = 0.005
#: Default fraction of SERVO_SPEC the servo-rate stage keeps the servo's delay error
#: ``|c1| v`` within (``limiter.servo_spec_fraction``, :mod:`cueing.motion.servo_rate`).
SERVO_SPEC_FRACTION = 0.9
#: Default actuator rate (m/s) and acceleration (m/s^2) limits, for a platform without
#: Table I limits (with them, ``cueing.platform.actuators.actuator_limits`` derives them,
#: adding ``SERVO_LIMIT_MARGIN`` (10 %) to what the Table I limits demand).
SERVO_VELOCITY_LIMIT = 0.64
SERVO_ACCELERATION_LIMIT = 8.2
SERVO_LIMIT_MARGIN = 0.1
