"""The closed loop of TN D-7067 Figure 6, one frame at a time.

Frame k, at time t_k (the order of a real-time motion program):

1. sensors read the actuators: ``L_meas_k`` from the actual lengths ``L_act(t_k)``;
2. the inverse transformation turns them into the pose estimate ``est_k`` (eq. 10);
3. the washout takes the aircraft cues of t_k, with ``est_k`` fed back, and requests a pose;
4. the servo-rate stage (:mod:`cueing.motion.servo_rate`, when on) bounds the request's
   rate to what the servo tracks within its spec; the extension transformation (eq. 3) and
   the limiter give the commanded lengths;
5. the servo moves towards them during the frame, reaching ``L_act(t_k+1)``.

So a row of the record holds the state of the base *at* t_k and the command issued then,
which the servo meets one frame later.  An ideal base (``servo=None``) is at every command by
the next frame exactly.  The loop only wires blocks; :mod:`cueing.runs.build` builds them.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..constants import LEG_NAMES, POSE_AXES
from ..platform import kinematics as kin
from ..signals import NamedSignals
from ..errors import ConfigError, ConvergenceError, StrokeError
from ..platform.inverse import InverseTransformation, solve_pose
from ..validation import check_array
from .limiter import Limiter
from .servo import MotionBase, Potentiometers
from .servo_rate import ServoRate

__all__ = ["Figure6Loop", "LoopRecord", "LOOP_SIGNALS", "LOOP_COLUMNS", "RESERVED_SIGNALS",
           "command_pose", "limited_pose_error"]


#: The loop's own per-frame signals, in table order, each (N, 6), named as in a run's
#: ``timeseries.csv`` (:data:`cueing.runs.result.SIGNAL_COLUMNS`): the washout's request
#: (excursion), the command after the limiter (excursion), the commanded, actual and
#: measured lengths, and the inverse transformation's estimate (excursion); name -> column
#: suffixes.
LOOP_SIGNALS = {"req": POSE_AXES, "cmd": POSE_AXES, "cmd_L": LEG_NAMES, "act_L": LEG_NAMES,
                "meas_L": LEG_NAMES, "est": POSE_AXES}
LOOP_COLUMNS = tuple(LOOP_SIGNALS)

#: Names a washout's signals may not take: the loop's and those a run adds to them (the
#: aircraft cues, the true actual pose, the platform's cues).
RESERVED_SIGNALS = LOOP_COLUMNS + ("ac", "act", "sim")


@dataclass
class LoopRecord(NamedSignals):
    """Per-frame histories of one loop run: named signals (:class:`cueing.signals.
    NamedSignals`, the one result type), read by name (``record["cmd"]``, (N, 6)) or by
    column (``record["cmd_z"]``) and saved by :meth:`~cueing.signals.NamedSignals.to_csv`.

    The signals are views of ``table`` (N, k), one row per frame: the :data:`LOOP_SIGNALS`,
    then the per-frame signals the washout declares (``washout.signals``, e.g.
    ``"tilt_rate"`` (N, 2)); ``slices`` maps each name to its columns of the table.
    ``t`` (N,) is the time, ``frame_ns`` the wall time of each frame, ``completed`` the
    number of frames done; a run that failed part-way has ``error`` set (the exception) and
    holds the frames completed before it; a run stopped by SIGINT or SIGTERM (a
    KeyboardInterrupt) has ``interrupted`` set (the signal's name) and holds the frames
    completed before it.
    """

    table: np.ndarray = None
    slices: dict = field(default_factory=dict)
    frame_ns: np.ndarray = None
    completed: int = 0
    error: Exception | None = None
    warnings: list = field(default_factory=list)
    interrupted: str | None = None

    def __contains__(self, name: str) -> bool:
        return name in self.signals

    @property
    def washout_signals(self) -> tuple:
        """Names of the washout's declared signals in the record."""
        return tuple(k for k in self.signals if k not in LOOP_SIGNALS)

    @classmethod
    def from_table(cls, t, table, slices, signal_columns, frame_ns, completed=0,
                   error=None) -> "LoopRecord":
        """The record whose signals are the ``slices`` of ``table`` (N, k), as views."""
        signals = {name: table[:, sl] for name, sl in slices.items()}
        return cls(t, signals, dict(signal_columns), table, dict(slices), frame_ns,
                   completed, error)

    @classmethod
    def allocate(cls, t, signals) -> "LoopRecord":
        """An empty (NaN) record for times ``t`` (N,) and the washout's ``signals``
        (name -> column names)."""
        slices, labels, start = {}, {}, 0
        for name, cols in [*LOOP_SIGNALS.items(), *signals.items()]:
            if name in slices or (name in RESERVED_SIGNALS and name not in LOOP_SIGNALS):
                raise ConfigError(f"washout signal {name!r}: the name is the run's own; "
                                  f"expected a name other than {', '.join(RESERVED_SIGNALS)}")
            slices[name], labels[name] = slice(start, start + len(cols)), tuple(cols)
            start += len(cols)
        t = np.asarray(t, dtype=float)
        return cls.from_table(t, np.full((t.size, start), np.nan), slices, labels,
                              np.zeros(t.size, dtype=np.int64))


def _check_histories(t, f, w):
    """``t`` (N,), ``f`` and ``w`` (N, 3) as finite float arrays, N >= 1."""
    t = check_array(t, "t", (), exact=False)
    if t.ndim != 1 or t.size < 1:
        raise ConfigError(f"expected a time history of shape (N,) with N >= 1, found shape "
                          f"{t.shape}", key="t")
    f = check_array(f, "f", (t.size, 3), exact=True)
    w = check_array(w, "w", (t.size, 3), exact=True)
    return t, f, w


def limited_pose_error(lengths, residual):
    """The :class:`ConvergenceError` of a limited-lengths pose that did not converge."""
    return ConvergenceError(f"the pose of the limited lengths {np.round(lengths, 6).tolist()} "
                            f"did not converge (residual {float(residual):.3g} m)")


def command_pose(platform, lengths, guess):
    """The pose (6,) of the limited lengths (6,), m, warm-started from ``guess`` (6,), the
    last command (one frame away, so close).

    Converged to 1e-12 m (:func:`solve_pose`), then one more Newton step of eq. (10) (the
    polish): the pose of those lengths to rounding whatever the path to it, so that the
    batched loop's own solve (:func:`cueing.platform.batch.converge_batch`) agrees with it.
    Raises :class:`ConvergenceError` naming the lengths when it does not converge.
    """
    pose, report = solve_pose(platform, lengths, guess=guess, tol=1e-12, check_stroke=False)
    if not report.converged:
        raise limited_pose_error(lengths, report.residual)
    try:
        polished = kin.newton_step_single(*platform.frame_arrays, pose, lengths * lengths)[0]
    except np.linalg.LinAlgError:
        return pose
    return polished if np.isfinite(polished).all() else pose


class Figure6Loop:
    """Washout, limiter, extension transformation, servo, sensors and inverse, closed.

    Parameters
    ----------
    platform : cueing.Platform
    washout : a :class:`cueing.washout.Washout`
    limiter : Limiter
    servo : MotionBase or None
        None: an ideal motion base (at each command by the next frame).
    sensors : Potentiometers or None
        None: perfect measurement.
    inverse : InverseTransformation or None
        None: a converged inverse (tol 1e-12) instead of the real-time one.
    feedback : bool
        Feed the inverse's estimate back to the washout (Figure 6); False runs open loop.
    servo_rate : ServoRate or None
        The rate bound on the washout's pose request (``limiter.servo_spec_fraction``);
        None: off.
    """

    def __init__(self, platform, washout, limiter: Limiter, servo: MotionBase | None = None,
                 sensors: Potentiometers | None = None,
                 inverse: InverseTransformation | None = None, feedback: bool = True,
                 servo_rate: ServoRate | None = None):
        self.platform = platform
        self.washout = washout
        self.limiter = limiter
        self.servo = servo
        self.sensors = sensors
        self.inverse = inverse
        self.feedback = feedback
        self.servo_rate = servo_rate
        self._geom = platform.frame_arrays                     # (upper_h, lower) for the frame path

    def _command_pose(self, pose_req, lengths_cmd):
        """The pose of the limited lengths (:func:`command_pose`, from the last command)."""
        return command_pose(self.platform, lengths_cmd, self._last_cmd)

    def _start(self, f0, w0):
        """Reset every block at the washout's trim for the first cues; returns the trim pose."""
        neutral = self.platform.neutral_pose
        trim = neutral + self.washout.reset(f0, w0).pose
        L0 = self.platform.leg_lengths(trim)
        try:
            self.limiter.reset(L0)
        except StrokeError as exc:
            raise StrokeError(
                f"the washout's trim for the first cues (f = {np.round(f0, 4).tolist()} m/s^2, "
                f"w = {np.round(w0, 4).tolist()} rad/s) is the excursion "
                f"{np.round(trim - neutral, 4).tolist()}, which the base cannot hold: {exc}"
            ) from None
        if self.servo is not None:
            self.servo.reset(L0)
        if self.inverse is not None:
            self.inverse.reset(trim)
        if self.servo_rate is not None:
            self.servo_rate.reset(trim)
        self._L_act = L0                              # ideal base: the last command
        self._last_cmd = trim
        return trim

    def start(self, f0, w0):
        """Reset every block for frame-by-frame use (:meth:`step`) at the washout's trim for
        the first cues f0, w0 (3,); returns the trim pose (absolute, (6,)).

        ``start`` then ``step`` for each frame is :meth:`run` one frame at a time (the live
        loop, :mod:`cueing.live`): the same blocks, the same arithmetic, the same rows.
        """
        self._neutral = self.platform.neutral_pose
        return self._start(f0, w0)

    def step(self, t, f, w):
        """One frame at time t (s) for cues f (3,) m/s^2 and w (3,) rad/s, after :meth:`start`.

        Returns ``(req, cmd, cmd_L, act_L, meas_L, est)``, each (6,), the
        :data:`LOOP_SIGNALS` row :meth:`run` records (``cmd`` and ``req`` as excursions
        from neutral, lengths in m); the washout's ``frame_signals()`` give its signals
        for the frame.  Raises what the frame raises.
        """
        neutral = self._neutral
        req, pose_cmd, L_cmd, L_act, L_meas, est = self._frame(t, f, w, neutral)
        return req, pose_cmd - neutral, L_cmd, L_act, L_meas, est

    def prepare(self):
        """Between frames, once a frame's command is out: the washout's preparation of the
        next frame (the MPC's real-time-iteration preparation phase,
        :meth:`cueing.washout.mpc.MPCWashout.prepare`), which leaves the next :meth:`step`
        less to do after its cues arrive.  Changes no result; nothing for the other
        washouts.  :meth:`run` calls it after every frame."""
        prepare = getattr(self.washout, "prepare", None)
        if prepare is not None:
            prepare()

    def run(self, t, f, w, progress=None) -> LoopRecord:
        """Run the loop over cue histories t (N,), f, w (N, 3); returns a :class:`LoopRecord`.

        A failing frame stops the run: the record holds the frames completed so far
        (``completed``) and the exception as ``error``.  A KeyboardInterrupt (SIGINT, or
        SIGTERM through :func:`cueing.runs.interrupt.interruptible`) stops it the same way,
        with ``interrupted`` set instead.  Bad histories (empty, of unequal lengths, not
        finite) and a failure before the first frame (the washout's trim outside the
        stroke) raise.
        """
        t, f, w = _check_histories(t, f, w)
        n = len(t)
        neutral = self.platform.neutral_pose
        self._start(f[0], w[0])
        signals = self.washout.signals
        rec = LoopRecord.allocate(t, signals)
        table, frame_ns = rec.table, rec.frame_ns
        frame_signals = self.washout.frame_signals if signals else None
        prepare = getattr(self.washout, "prepare", None)            # see :meth:`prepare`
        times, f_rows, w_rows = rec.t.tolist(), list(f), list(w)
        concat = np.concatenate
        try:
            for k in range(n):
                t0 = time.perf_counter_ns()
                row = self._frame(times[k], f_rows[k], w_rows[k], neutral)
                table[k] = concat(row + (frame_signals(),) if signals else row)
                frame_ns[k] = time.perf_counter_ns() - t0
                rec.completed = k + 1
                if prepare is not None:          # the command is out: ready the next frame
                    prepare()
                if progress is not None:
                    progress(k + 1, n)
        except Exception as exc:                # keep what was computed, say what failed
            rec.error = exc
        except KeyboardInterrupt as exc:        # SIGINT / SIGTERM: keep it, say so
            rec.interrupted = getattr(exc, "signal_name", "SIGINT")
        rec["cmd"][:rec.completed] -= neutral          # absolute -> excursion
        return rec

    def _frame(self, t, f, w, neutral):
        """One frame; returns (request, pose_cmd (absolute), L_cmd, L_act, L_meas, est)."""
        L_act = self._L_act if self.servo is None else self.servo.length     # at t_k
        L_meas = L_act if self.sensors is None else self.sensors.measure(L_act)
        if self.inverse is None:
            pose_est, _ = solve_pose(self.platform, L_meas, guess=self._last_cmd, tol=1e-12,
                                     check_stroke=False)
        else:
            pose_est = self.inverse.step(L_meas)                      # eq. (10), once
        est = pose_est - neutral
        out = self.washout.step(f, w, est if self.feedback else None)
        pose_req = neutral + out.pose
        if self.servo_rate is not None:
            pose_req = self.servo_rate.step(pose_req, t)
        L_req = kin.leg_lengths_single(*self._geom, pose_req)        # eq. (3)
        L_cmd = self.limiter.step(L_req, t)
        pose_cmd = self._command_pose(pose_req, L_cmd) if self.limiter.limited else pose_req
        self._last_cmd = pose_cmd
        if self.servo is None:
            self._L_act = L_cmd
        else:
            self.servo.step(L_cmd)                                    # reaches t_k+1
        return out.pose, pose_cmd, L_cmd, L_act, L_meas, est
