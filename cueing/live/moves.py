"""What the platform does in each state of the operator's state machine, frame by frame:
the rise, the hold at neutral, the Figure 6 loop with the cue fade, the park (fade out,
washout settle, return, settle) and the E-stop brake (``docs/live.md``).

:class:`StateMotion` belongs to one :class:`~cueing.live.session.LiveSession` (``s``): it reads
the session's telemetry (held cues, fresh, paused) and its output guard, moves the state
machine on when a state's own motion ends (:meth:`cueing.live.operator.Operator.done`), and
records the loop frames of the first engagement.  It never starts a move by itself.
"""

from __future__ import annotations

import math

import numpy as np

from .engage import F_REST, W_REST, Fade, LengthRamp, brake_step
from .rig_protocol import status_word

__all__ = ["StateMotion"]


class StateMotion:
    """The motion of each state for session ``s``; :meth:`enter` on every transition,
    :meth:`move` once a frame."""

    def __init__(self, session):
        self.s = session
        self._looping = self._from_stop = self.recording = False
        self._segment, self._k, self._rest_frames = 0, 0, 0
        self._sub, self._n = None, 0
        self._ramp = self._fade = None

    def enter(self, state):
        """Set up the motion of a state just entered."""
        s = self.s
        self._sub, self._n = None, 0
        if state == "stopping":
            self._looping = False                        # the loop's state is void now
        elif state == "engaging":
            self._sub = "rising"
            self._ramp = LengthRamp(s.guard.length, s.L_neutral, s.dt, s.vmax,
                                    s.amax, s.live.engage.speed)
        elif state == "parking":
            if self._looping:
                self._sub = "fadeout"
            else:
                self._start_return() if self._from_stop else self._start_settle()
        self._from_stop = state == "stopping"

    def prepare(self):
        """After a frame's command is out: the loop's preparation of its next frame (the
        MPC's, :meth:`cueing.motion.loop.Figure6Loop.prepare`), while the loop runs."""
        if self._looping:
            self.s.loop.prepare()

    def _park_ramp(self, sub, target):
        """A park's ramp from where the output guard is to ``target`` at ``park_speed``."""
        s = self.s
        self._sub, self._n = sub, 0
        self._looping = False
        self._ramp = LengthRamp(s.guard.length, target, s.dt, s.vmax, s.amax,
                                s.live.engage.park_speed)

    def _start_return(self):
        self._park_ramp("returning", self.s.L_neutral)

    def _start_settle(self):
        self._park_ramp("settling", self.s.L_settled)

    def _ramp_frame(self):
        """The next length of the current ramp (then its end); True when the ramp is done."""
        self._n += 1
        return self._ramp.lengths(self._n), self._n >= self._ramp.n

    def move(self, now):
        """This frame's command ``(lengths, phase, flags)`` for the state."""
        s = self.s
        state, dt = s.operator.state, s.dt
        hold_n = int(math.ceil(s.live.engage.hold / dt - 1e-9))
        if state == "parked":
            return s.L_settled, "settled", ()
        if state == "stopping":
            L, _ = brake_step(s.guard.length, s.guard.velocity, dt, s.amax)
            return L, "estop", ()
        if state == "engaging" and self._sub in ("rising", "neutral"):
            if self._sub == "rising":
                L, end = self._ramp_frame()
                if end:
                    self._sub, self._n = "neutral", 0
                return L, "rising", ()
            self._n += 1
            if self._n >= hold_n:
                self._begin_loop()
            return s.L_neutral, "neutral", ()
        if state in ("engaging", "engaged", "paused") or self._sub in ("fadeout", "rest"):
            return self._loop_frame(now, state)
        # parking after the loop: return, settle
        if self._sub == "returning":
            L, end = self._ramp_frame()
            if end:
                self._start_settle()
            return L, "returning", ()
        if self._n >= self._ramp.n:                      # settling: the ramp is done ...
            if np.array_equal(s.guard.length, s.L_settled) and not s.guard.limited:
                # ... and arrived: the guard's braking towards the stops ends on them exactly
                s.operator.done(s.t)
                return s.L_settled, "settled", ()
            return s.L_settled, "settling", ()
        L, _ = self._ramp_frame()
        return L, "settling", ()

    def _begin_loop(self):
        s = self.s
        self._sub = "loop"
        self._looping = True
        self._fade = Fade(s.live.engage.fade, s.dt)
        self._k = 0
        self._segment += 1
        if self._segment > 1:
            s.loop.start(F_REST, W_REST)
        self._rest_frames = 0

    def _loop_frame(self, now, state):
        """One Figure 6 frame with the fade; returns ``(lengths, phase, flags)``."""
        s = self.s
        parking = state == "parking"
        target = 1.0 if s._fresh and not s._paused and not parking else 0.0
        rx_f, rx_w = s.intensity.apply(*s._rx)           # the per-axis gains, then the fade
        f, w = self._fade.mix(rx_f, rx_w)                # frame 0: weight 0, the cues of rest
        k, loop = self._k, s.loop
        try:
            row = loop.step(k * s.dt, f, w)
        except Exception as exc:                         # park from the last good command
            s.record.error = f"{type(exc).__name__} at t = {k * s.dt:.4f} s: {exc}"
            s.operator.safety("fault", s.t, s.record.error[:200])
            self._looping = False
            self._start_return()
            return self.move(now)
        flags = [n for n, on in (("fading", self._fade.level != target),
                                 ("telemetry_lost", not s._fresh and not s._paused),
                                 ("limited", loop.limiter.limited),
                                 ("stopping", parking)) if on]
        phase = "paused" if state == "paused" else "engaged"
        if self._segment == 1:
            self._record_loop(row, k, f, w, phase, flags, now)
        self._fade.step(target)
        self._k += 1
        if state == "engaging" and self._fade.level == 1.0:
            s.operator.done(s.t + s.dt)
        if parking:
            self._rest_frames = self._rest_frames + 1 if self._fade.level == 0.0 else 0
            if self._rest_frames > int(math.ceil(s.live.engage.washout_settle / s.dt
                                                 - 1e-9)):
                self._start_return()
        return row[2], phase, flags

    def _record_loop(self, row, k, f, w, phase, flags, now):
        s = self.s
        rec, signals = s.record, s.loop.washout.frame_signals
        rec.rows.append(np.concatenate(row + (signals(),)) if s.loop.washout.signals
                        else np.concatenate(row))
        rec.t.append(k * s.dt)
        rec.rx.append(np.concatenate(s._rx))
        rec.fed.append(np.concatenate([f, w]))
        rec.weight.append(self._fade.weight)
        rec.status.append(status_word(phase, flags))
        arrival = s._arrival
        rec.age.append(math.nan if arrival is None else (now - arrival) * 1e-9)
        self.recording = True

