"""The live loop: network cues in, the Figure 6 loop on the frame of their arrival, one rig
datagram out per frame, the platform moved only as the operator's state machine says
(``docs/live.md``).

Who may start a move is :class:`~cueing.live.operator.Operator`'s business: the session
starts **parked** and stays there, receiving and showing packets, until ``engage`` is
commanded (control socket, keyboard, :meth:`LiveSession.command`) and the engage checks
(:class:`~cueing.live.readiness.EngageChecks`) pass, or ``engage.auto_engage`` engages
once at the start.  What each state does with the platform, every frame:

* *parked*: hold the settled base (every leg at its minimum);
* *engaging*: a raised-cosine ramp to the neutral lengths (``engage.speed`` of the rate and
  acceleration limits), ``engage.hold`` s there, then the Figure 6 loop
  (:meth:`cueing.motion.Figure6Loop.step`, started at rest) with the cues faded in;
* *engaged*: the loop on the received cues (the latest valid sample held); no valid packet
  for ``input.timeout`` s fades them to rest, ``input.park_after`` s parks;
* *paused* (the source's time stands still while it sends): the cues fade to rest, the loop
  runs on, the platform holds at the washout's rest; time moving again fades them back in;
* *parking*: fade out, ``engage.washout_settle`` s of rest cues, a ramp to neutral
  (``engage.park_speed``), a ramp down to the settled base (parked once every leg is on
  its stop, at rest);
* *stopping* (E-stop): every leg's rate to zero at the acceleration limit, then hold, until
  ``reset`` parks.

Every command of every state passes one last limiter with no margin (the stroke itself, the
servo's rate and acceleration limits), the loop's own commands included (which it leaves
unchanged: they are already inside the loop's limits).  The frames of the first engagement
are exactly a ``cueing run`` of the cues fed to the washout (:mod:`cueing.live.recording`
writes them as a replay).  Frames run on packet arrival (:class:`~cueing.live.frameclock.
ArrivalClock`) or on the fixed wall-clock schedule (``live.frame: clock``, :class:`Pacer`).
"""

from __future__ import annotations

import json
import math
import signal
import threading
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from ..errors import ConfigError
from ..motion import Limiter
from ..runs.build import build_loop, build_platform, servo_params
from ..runs.live_config import LiveConfig
from .control import ControlServer
from .engage import F_REST, W_REST
from .frameclock import ArrivalClock
from .inputs import CueInput, PacketChecks, make_decoder
from .intensity import Intensity
from .moves import StateMotion
from .operator import Operator
from .outputs import build_output
from .pacing import Pacer, percentiles
from .readiness import EngageChecks
from .rig_protocol import FLAGS, PHASES, status_word

__all__ = ["LiveSession", "LiveRecord"]


@dataclass
class LiveRecord:
    """What a session recorded.

    ``sent`` (M, 8): every datagram sent -- session time (s), status word, lengths L1..L6
    (m).  For the K loop frames of the first engagement: ``t`` (K,) the loop time from the
    engage (s), ``rx`` (K, 6) the cues as received (held), ``fed`` (K, 6) the cues fed to
    the washout, ``weight`` (K,), ``status`` (K,), ``age`` (K,) s since the latest valid
    sample arrived (NaN: none yet), ``latency`` (K,) s from a new sample's arrival to the
    command sent (NaN: no new sample that frame), ``rows`` the Figure 6 rows,
    ``frame_ns`` their compute time.  ``events``: every state transition (dicts).
    """

    sent: list = field(default_factory=list)
    t: list = field(default_factory=list)
    rx: list = field(default_factory=list)
    fed: list = field(default_factory=list)
    weight: list = field(default_factory=list)
    status: list = field(default_factory=list)
    age: list = field(default_factory=list)
    latency: list = field(default_factory=list)
    rows: list = field(default_factory=list)
    frame_ns: list = field(default_factory=list)
    events: list = field(default_factory=list)
    telemetry_losses: int = 0
    error: str | None = None
    send_errors: int = 0


class LiveSession:
    """One live session of a run config with a ``live:`` section.

    Parameters
    ----------
    cfg : cueing.runs.RunConfig
        ``cfg.live`` (a :class:`~cueing.runs.live_config.LiveConfig`; None: the defaults).
    events_path : path, optional
        Where to append every transition as it happens (JSON lines); the folder's
        ``events.jsonl`` is written from :attr:`LiveRecord.events` in any case.
    """

    def __init__(self, cfg, events_path=None):
        if getattr(cfg.washout_params, "preview", False):
            raise ConfigError("preview: true needs the whole profile ahead (an offline "
                              "`cueing run`); a live session has no future to preview",
                              file=cfg.source, key="washout.params.preview", value=True)
        self.cfg = cfg
        self.live = cfg.live or LiveConfig()
        self.dt = cfg.dt
        self.platform = build_platform(cfg)
        self.loop = build_loop(cfg, self.platform, realtime=True)   # the deadline counts
        servo = servo_params(cfg, self.platform)
        self.vmax, self.amax = servo.velocity_limit, servo.acceleration_limit
        trim = self.loop.start(F_REST, W_REST)
        self.L_neutral = self.platform.leg_lengths(trim)       # the engaged loop starts here
        self.L_settled = np.full(6, float(self.platform.length_limits[0]))
        self._ext0 = self.platform.neutral_lengths
        self.record = LiveRecord()
        self._events_path = events_path
        self.output = build_output(self.live.output, self.platform, self.dt)
        self.operator = Operator(log=self._event)
        self.checks = EngageChecks(self.live.engage, self.live.input.timeout)
        self.intensity = Intensity(self.live.intensity, self.dt)
        self.input = None
        self.control = None
        self._commands: deque = deque()
        self._lock = threading.Lock()
        self._sigints = 0
        self.status_text = "parked"

    # -- commands ------------------------------------------------------------------------
    def command(self, line: str, reply=None) -> None:
        """Queue an operator command (thread-safe); it is carried out at the next frame and
        its answer line passed to ``reply`` (a callable) if given."""
        with self._lock:
            self._commands.append((line, reply))

    def stop(self):
        """Park and end the session (thread-safe; what Ctrl-C and ``quit`` do)."""
        self.command("quit")

    def _event(self, event: dict):
        self.record.events.append(event)
        self.output.on_transition(event)
        if self._events_path is not None:
            with open(self._events_path, "a", encoding="utf-8") as fh:
                fh.write(json.dumps(event) + "\n")

    # -- sending -------------------------------------------------------------------------
    def _send(self, phase: str, flags, lengths):
        status = status_word(phase, flags)
        seq = len(self.record.sent)
        t = seq * self.dt
        self.output.send(seq, t, status, lengths, lengths - self._ext0)
        self.record.send_errors = self.output.errors
        if self.output.fault is not None and not self.operator.quit_requested:
            why = f"rig output lost: {self.output.fault}"     # park (if moving) and end
            self.operator.safety("fault", t, why)
            self.operator.safety("quit", t, why)
        end = self.clock.done()
        self.record.sent.append((t, status, *lengths.tolist()))
        return end

    @property
    def t(self) -> float:
        """Session time, s: the frames sent so far times dt."""
        return len(self.record.sent) * self.dt

    # -- the telemetry, every frame ------------------------------------------------------
    def _observe(self, now):
        """Read the input: the held cues, whether they are fresh, lost, or frozen in time."""
        inp = self.live.input
        sample, arrival, count = self.input.latest()
        self._new = count != self._seen
        self._seen = count
        if sample is not None:
            self._rx = (sample.f, sample.w)
            if self._new:                        # every state: engage right after a park
                self.checks.add(arrival, sample.f, sample.w)
        self._arrival = arrival
        age = math.inf if arrival is None else (now - arrival) * 1e-9
        heard = self.input.heard()
        silent = math.inf if heard is None else (now - heard) * 1e-9
        self._fresh = age < inp.timeout
        self._paused = silent < inp.timeout and age >= inp.pause_after
        self._lost_for = silent                              # s since the source was heard
        self.record.telemetry_losses += int(self._was_fresh and not self._fresh
                                            and not self._paused)
        self._was_fresh = self._fresh

    def _ready(self, now):
        return self.checks.verdict(now) if self._fresh else "no valid telemetry"

    def _handle_commands(self, now):
        with self._lock:
            pending = list(self._commands)
            self._commands.clear()
        if self.control is not None:
            pending += self.control.pending()
        for line, reply in pending:
            name = line.strip().lower()
            words = name.split()
            if name == "status":
                answer = f"ok {self.status_line()}"
            elif words and words[0] == "gain":
                answer = (self.intensity.describe() if len(words) == 1 else
                          self.intensity.set(words[1], words[2]) if len(words) == 3 else
                          "refused gain: expected 'gain AXIS VALUE' (AXIS one of fx fy fz p "
                          "q r master) or 'gain'")
            else:
                answer = self.operator.command(
                    name, self.t, ready=self._ready(now) if name == "engage" else None,
                    at_rest=not np.any(self.guard.velocity)).line()
            if reply is not None:
                reply(answer)
            self.last_answer = answer

    def _safety(self, now):
        op, inp = self.operator, self.live.input
        if self._sigints:
            n, self._sigints = self._sigints, 0
            op.safety("quit", self.t, "Ctrl-C")
            if n > 1 or self._estop_sigint:
                op.command("stop", self.t)
            self._estop_sigint = True
        if self._lost_for >= max(inp.park_after, inp.timeout):
            op.safety("telemetry_lost", self.t, f"no packet for {self._lost_for:.2f} s")
        elif self._paused:
            op.safety("paused", self.t, "simulation time stands still")
        elif self._fresh:
            op.safety("resumed", self.t, "simulation time moves again")
        if (self.live.engage.auto_engage and op.state == "parked" and not op.engages
                and not op.lost_park):
            op.auto_engage(self.t, self._ready(now))
        if op.engages and self._engaged_at is None:
            self._engaged_at = self.t
        duration = self.live.duration
        if (duration is not None and self._engaged_at is not None
                and self.t - self._engaged_at >= duration and not op.quit_requested):
            op.safety("quit", self.t, f"duration {duration:g} s after the first engage")

    # -- the whole session ---------------------------------------------------------------
    def run(self) -> LiveRecord:
        """Run frames until the session is quit and parked; returns the :class:`LiveRecord`."""
        inp, live = self.live.input, self.live
        checks = PacketChecks(inp.max_g, inp.max_rate, inp.timeout, inp.invert)
        previous = self._catch_sigint()
        self.input = CueInput(make_decoder(inp), checks, inp.host, inp.port)
        try:
            if live.control.enabled:
                self.control = ControlServer(live.control.host, live.control.port)
            self.output.open()
            self.clock = (ArrivalClock(self.dt, self.input) if live.frame == "arrival"
                          else Pacer(self.dt, live.spin))
            self._frames()
        finally:
            self.input.close()
            if self.control is not None:
                self.control.close()
            self.output.close()
            if previous is not None:
                signal.signal(signal.SIGINT, previous)
        return self.record

    def _frames(self):
        self.guard = Limiter(self.platform, self.dt, self.vmax, self.amax, margin=0.0)
        self.guard.reset(self.L_settled)
        self._seen, self._rx, self._arrival = 0, (F_REST, W_REST), None
        self._fresh = self._paused = self._was_fresh = self._new = False
        self._lost_for = math.inf
        self._estop_sigint = False
        self._engaged_at = None
        self.motion = StateMotion(self)
        self.last_answer = None
        state = self.operator.state
        while True:
            start = self.clock.wait()
            self._observe(start)
            self._handle_commands(start)
            self.intensity.step()
            self._safety(start)
            if self.operator.state != state:
                state = self.operator.state
                self.motion.enter(state)
            self.motion.recording = False
            L, phase, flags = self.motion.move(start)
            L = self.guard.step(L)
            flags = tuple(flags) + (("limited",) if self.guard.limited and "limited" not in
                                    flags else ())
            if self.operator.finished:
                end = self._send("settled", flags + ("final",), L)
            else:
                end = self._send(phase, flags, L)
            if self.motion.recording:
                rec = self.record
                rec.frame_ns.append(end - start)
                rec.latency.append((end - self._arrival) * 1e-9 if self._new and
                                   self._arrival is not None else math.nan)
            self._status(L)
            if self.operator.finished:
                return
            self.motion.prepare()                         # the command is out: ready the next
            if self.operator.state != state:              # a state's motion ended
                state = self.operator.state
                self.motion.enter(state)

    # -- the operator's view -------------------------------------------------------------
    def _status(self, L):
        self._last_L = L                                  # the margin, when asked for

    @property
    def _margin(self) -> float:
        L = getattr(self, "_last_L", None)
        if L is None:
            return math.nan
        lo, hi = self.platform.length_limits
        return float(min((L - lo).min(), (hi - L).min()))

    def status_line(self) -> str:
        """``state=... packets_per_s=... latency_p99_ms=... stroke_margin_mm=... reason=...``."""
        snap = self.input.snapshot() if self.input is not None else {"accepted": 0}
        rate = self._packet_rate(snap["accepted"])
        lat = [v for v in self.record.latency[-600:] if not math.isnan(v)]
        p99 = percentiles(lat, 1e3)["p99"] if lat else None
        margin = getattr(self, "_margin", math.nan) * 1e3
        return (f"state={self.operator.state} packets_per_s={rate:.1f} latency_p99_ms="
                f"{'-' if p99 is None else f'{p99:.2f}'} stroke_margin_mm={margin:.1f} "
                f"reason={self.operator.reason.replace(' ', '_')}")

    def _packet_rate(self, accepted: int) -> float:
        """Valid packets per second over about the last second of session time."""
        hist = getattr(self, "_rate_hist", None)
        if hist is None:
            hist = self._rate_hist = deque()
        t = self.t
        hist.append((t, accepted))
        while len(hist) > 2 and t - hist[0][0] > 1.0:
            hist.popleft()
        span = t - hist[0][0]
        return (accepted - hist[0][1]) / span if span > 0 else 0.0

    def _catch_sigint(self):
        """Ctrl-C parks and ends; a second is the E-stop; a third interrupts at once."""
        if threading.current_thread() is not threading.main_thread():
            return None
        previous = signal.getsignal(signal.SIGINT)

        def handler(signum, frame):
            self._sigints += 1
            self._sigint_total = getattr(self, "_sigint_total", 0) + 1
            if self._sigint_total > 2:
                signal.default_int_handler(signum, frame)

        signal.signal(signal.SIGINT, handler)
        return previous

    def stats(self) -> dict:
        """The live figures of ``summary.json``: packets, frames, deadlines, latency, states."""
        rec = self.record
        lat = [v for v in rec.latency if not math.isnan(v)]
        phases = {}
        for row in rec.sent:
            name = PHASES[int(row[1]) & 0xF]
            phases[name] = phases.get(name, 0) + 1
        lost = sum(1 for s in rec.status if s & FLAGS["telemetry_lost"])
        return {
            "input": {"format": self.live.input.format, "host": self.live.input.host,
                      "port": self.input.port, **self.input.snapshot()},
            "output": self.output.stats(),
            "frames": {"sent": len(rec.sent), "engaged": len(rec.t), "by_phase": phases},
            "deadline": self.clock.stats(),
            "latency_ms": {**percentiles(lat, 1e3), "samples": len(lat),
                           "note": "from a valid packet's arrival (stamped by the listener "
                                   "thread) to the first command sent with it"},
            "telemetry": {"losses": rec.telemetry_losses, "lost_s": lost * self.dt,
                          "timeout_s": self.live.input.timeout,
                          "park_after_s": self.live.input.park_after},
            "states": {"final": self.operator.state, "transitions": len(rec.events),
                       "engages": self.operator.engages},
            "control": None if self.control is None else
            {"host": self.control.host, "port": self.control.port,
             "garbage_refused": self.control.refused},
            "error": rec.error,
        }
