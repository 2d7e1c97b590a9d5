"""The motion system between washout and inverse: the servo model of the motion base and its
potentiometers, the length-space limiter, the servo-rate stage, and the closed loop of TN D-7067 Figure 6.

Imports the core, :mod:`cueing.platform` and the :class:`~cueing.washout.Washout` protocol.
See ``docs/servo.md``.
"""

from .limiter import Intervention, Limiter
from .loop import Figure6Loop, LoopRecord
from .servo import MotionBase, Potentiometers, ServoParams
from .servo_rate import ServoRate

__all__ = ["ServoParams", "MotionBase", "Potentiometers", "Limiter", "Intervention",
           "ServoRate", "Figure6Loop", "LoopRecord"]
