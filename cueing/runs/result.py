"""``RunResult``: the named signals, metrics and servo performance of one loop run."""

from __future__ import annotations

import csv
import io
import json
from dataclasses import dataclass, field

import numpy as np

from ..files import write_atomic
from ..signals import NamedSignals
from ..platform.inverse import solve_pose
from ..perception.metrics import _jsonable, cueing_metrics
from ..perception.pilot_cues import pilot_cues
from ..motion.servo_rate import rate_summary
from ..constants import CUE_AXES, LEG_NAMES, POSE_AXES, SERVO_SPEC

__all__ = ["RunResult", "SIGNAL_COLUMNS", "build_result", "servo_lag"]


#: Signal name -> its CSV column suffixes (the CSV column is ``name_suffix``).
SIGNAL_COLUMNS = {
    "ac": CUE_AXES,        # aircraft cues at the pilot station: f (m/s^2), w (rad/s)
    "req": POSE_AXES,       # washout request, excursion from neutral (m, rad)
    "cmd": POSE_AXES,       # commanded excursion after the limiter
    "cmd_L": LEG_NAMES,     # commanded lengths (m) -- written cmd_L1..cmd_L6
    "act_L": LEG_NAMES,     # actual lengths (servo output)
    "meas_L": LEG_NAMES,    # measured lengths (sensors)
    "act": POSE_AXES,       # true actual excursion (converged inverse of act_L)
    "est": POSE_AXES,       # real-time inverse transformation estimate
    "sim": CUE_AXES,       # cues felt on the platform at the pilot station
}


@dataclass
class RunResult(NamedSignals):
    """One simulated run: its named signals (:class:`cueing.signals.NamedSignals`: read by
    name, saved as ``timeseries.csv`` and loaded back by :meth:`from_csv`) and what was
    measured of it.

    Attributes
    ----------
    t : ndarray (N,)
        Time, s.
    signals : dict of str -> ndarray (N, 6)
        Named signals, see :data:`SIGNAL_COLUMNS` (``signals["cmd"][:, 2]`` is cmd_z).
    metrics : CueingMetrics or None
        Aircraft vs simulator cue metrics (:func:`cueing.perception.metrics.cueing_metrics`).
    signal_columns : dict of str -> tuple of str
        Signal name -> its CSV column suffixes (:data:`SIGNAL_COLUMNS` and the washout's).
    servo : dict
        Servo performance: commanded vs actual pose error, lag, inverse error vs truth.
    limiter : dict
        Limiter summary and its interventions.
    timing : dict
        Frame wall time (median, p99, max in us) and the real-time factor.
    warnings : list of str
    error : str or None
    error : str or None
        Set when a frame failed; the signals then hold the frames completed before it.
    interrupted : str or None
        The signal (``"SIGINT"``, ``"SIGTERM"``) that stopped the run; the signals then
        hold the frames completed before it.
    frames_planned : int or None
        The frames the run was to have (the length of the cue histories).
    interventions : list of cueing.motion.limiter.Intervention
        Every limiter intervention of the run.
    """

    metrics: object = None
    servo: dict = field(default_factory=dict)
    limiter: dict = field(default_factory=dict)
    timing: dict = field(default_factory=dict)
    warnings: list = field(default_factory=list)
    error: str | None = None
    interventions: list = field(default_factory=list)
    washout: dict = field(default_factory=dict)
    """What the washout reports of its run (``Washout.summary()``)."""
    interrupted: str | None = None
    frames_planned: int | None = None

    signal_columns: dict = field(default_factory=lambda: dict(SIGNAL_COLUMNS))

    @classmethod
    def from_csv(cls, path, signal_columns=None) -> "RunResult":
        """The signals of a run's ``timeseries.csv`` (the other fields are in
        ``summary.json``): :meth:`NamedSignals.from_csv` with :data:`SIGNAL_COLUMNS`."""
        s = NamedSignals.from_csv(path, signal_columns or SIGNAL_COLUMNS)
        return cls(s.t, s.signals, signal_columns=s.signal_columns)

    def interventions_to_csv(self, path):
        """Every limiter intervention: t, actuator, kind, requested, limited."""
        buf = io.StringIO()
        out = csv.writer(buf, lineterminator="\n")
        out.writerow(("t", "actuator", "kind", "requested", "limited"))
        out.writerows((f"{r.t:.9g}", r.actuator, r.kind, f"{r.requested:.9g}",
                       f"{r.limited:.9g}") for r in self.interventions)
        write_atomic(path, buf.getvalue())

    @property
    def status(self) -> str:
        """``complete``, ``interrupted`` or ``failed``."""
        return "interrupted" if self.interrupted else "failed" if self.error else "complete"

    def summary(self) -> dict:
        """Everything but the time series, JSON-ready (a metric that could not be computed,
        e.g. from non-finite cues, is null)."""
        return _jsonable({
            "status": self.status,
            "frames": int(self.t.size),
            "frames_planned": self.frames_planned,
            "duration": float(self.t[-1] - self.t[0]) if self.t.size else 0.0,
            "error": self.error,
            "interrupted": self.interrupted is not None,
            "interrupted_by": self.interrupted,
            "metrics": None if self.metrics is None else self.metrics.to_dict(),
            "servo": self.servo, "limiter": self.limiter, "washout": self.washout,
            "timing": self.timing, "warnings": self.warnings})

    def write_summary(self, path):
        write_atomic(path, json.dumps(self.summary(), indent=2, allow_nan=False) + "\n")


def servo_lag(cmd, act, dt, max_lag: float = 0.25) -> np.ndarray:
    """Per DOF, the delay tau (s) that best explains ``act(t)`` as ``cmd(t - tau)``.

    Least squares over tau in [-max_lag, max_lag] with ``cmd`` interpolated linearly between
    frames (bounded scalar minimisation); NaN for a DOF whose command does not move.  Unlike
    the cross-correlation peak it is not biased by slow, trending signals.
    """
    from scipy.optimize import minimize_scalar

    t = np.arange(cmd.shape[0]) * dt
    out = np.full(cmd.shape[1], np.nan)
    for j in range(cmd.shape[1]):
        if np.ptp(cmd[:, j]) <= 1e-6:
            continue
        inner = (t >= max_lag) & (t <= t[-1] - max_lag)

        def cost(tau, j=j):
            return float(np.sum((act[inner, j] - np.interp(t[inner] - tau, t, cmd[:, j])) ** 2))

        out[j] = minimize_scalar(cost, bounds=(-max_lag, max_lag), method="bounded",
                                 options={"xatol": 1e-5}).x
    return out


def _servo_performance(dt, cmd, act, est):
    """Servo and inverse performance; ``cmd`` issued at t_k is due at t_k+1 (one frame)."""
    err = act[1:] - cmd[:-1]                             # actual vs the command due now
    inv = est - act
    spec = np.array([SERVO_SPEC[0]] * 3 + [SERVO_SPEC[1]] * 3)
    peak = np.abs(err).max(0)
    lag = servo_lag(cmd, act, dt)
    return {
        "dofs": list(POSE_AXES),
        "pose_error_max": peak, "pose_error_rms": np.sqrt((err**2).mean(0)),
        "within_spec": bool(np.all(peak <= spec)), "spec": spec,
        "lag": lag,
        "inverse_error_max": np.abs(inv).max(0),
        "note": "pose error: actual pose at t_k minus the command issued at t_k-1 (due at "
                "t_k); lag: least-squares delay of the actual pose behind the command as "
                "issued, s",
    }


def _truth(platform, act_lengths, command, warnings):
    """Converged poses of the actual lengths, warm-started from the command due (N, 6)."""
    neutral = platform.neutral_pose
    due = np.vstack([command[:1], command[:-1]]) + neutral
    truth, report = solve_pose(platform, act_lengths, guess=due, tol=1e-12, check_stroke=False)
    bad = np.flatnonzero(~np.asarray(report.converged).reshape(-1))
    for k in bad:                                       # rare: march from the last good frame
        guess = truth[k - 1] if k else due[k]
        truth[k], rep = solve_pose(platform, act_lengths[k], guess=guess, tol=1e-12,
                                   check_stroke=False)
        if not rep.converged:
            warnings.append(f"the true pose did not converge at t-index {int(k)} "
                            f"(residual {float(rep.residual):.3g} m)")
    return truth - neutral


def _measurement_warnings(platform, meas, warnings):
    lo, hi = platform.length_limits
    outside = int(np.any((meas < lo) | (meas > hi), axis=1).sum())
    if outside:
        warnings.append(f"{outside} frames measured a length outside the stroke [{lo:g}, {hi:g}] m "
                        "(sensor noise at an end stop); the inverse used them as measured")


def build_result(platform, cues_t, ac_f, ac_w, record, *, dt, r_pilot=(0.0, 0.0, 0.0),
                 limiter=None, warnings=(), error=None, max_listed: int = 1000,
                 servo_rate=None) -> RunResult:
    """Turn a :class:`cueing.motion.LoopRecord` into a :class:`RunResult`.

    The record's signals, the loop's (``req``, ``cmd``, ``cmd_L``, ``act_L``, ``meas_L``,
    ``est``) and the washout's (with their column suffixes, ``record.signal_columns``), are
    the result's, over the frames completed; the run adds the aircraft cues ``ac`` and the
    truth ``act``, the converged pose of the actual lengths, and from it the simulator cues
    ``sim`` by central differences (:func:`numpy.gradient`) and
    :func:`cueing.perception.pilot_cues.pilot_cues`.  ``summary.json`` lists the first
    ``max_listed`` limiter interventions (all are in ``RunResult.interventions``) and, with
    the servo-rate stage ``servo_rate`` (:class:`cueing.motion.ServoRate`), its summary as
    ``limiter["servo_rate"]`` (:func:`cueing.motion.servo_rate.rate_summary`).
    """
    n = record.completed
    sl = slice(0, n)
    warnings = list(warnings) + list(record.warnings)
    sig = {"ac": np.hstack([ac_f[sl], ac_w[sl]])}
    sig.update((name, values[sl]) for name, values in record.signals.items())
    command = sig["cmd"]
    sig["act"] = act = _truth(platform, sig["act_L"], command, warnings)
    _measurement_warnings(platform, sig["meas_L"], warnings)
    res = RunResult(np.asarray(cues_t[sl], dtype=float), sig, warnings=warnings, error=error,
                    interrupted=record.interrupted, frames_planned=int(record.t.size))
    for name in record.washout_signals:             # what the washout declared, by name
        res.signal_columns[name] = record.signal_columns[name]
    if n >= 3:
        vel = np.gradient(act, dt, axis=0)
        acc = np.gradient(vel, dt, axis=0)
        sim = pilot_cues(act, vel, acc, r_pilot)
        sig["sim"] = np.hstack([sim.f, sim.w])
        tilt = sig.get("tilt_rate")
        res.metrics = cueing_metrics(dt, ac_f[sl], ac_w[sl], sim.f, sim.w, platform=platform,
                                     excursion=act, tilt_rate=tilt)
        res.servo = _servo_performance(dt, command, act, sig["est"])
    if limiter is not None:
        t_last = float(record.t[n - 1]) if n else -np.inf       # none of an unfinished frame
        res.interventions = [r for r in limiter.interventions if r.t <= t_last]
        res.limiter = {**limiter.summary(), "listed": min(len(res.interventions), max_listed),
                       "interventions": [r.as_dict() for r in res.interventions[:max_listed]]}
    if servo_rate is not None:
        t_last = float(record.t[n - 1]) if n else -np.inf
        res.limiter["servo_rate"] = rate_summary(
            [r for r in servo_rate.interventions if r.t <= t_last], servo_rate.bound)
    ns = record.frame_ns[sl]
    if n:
        res.timing = {"frame_us_median": float(np.median(ns)) / 1e3,
                      "frame_us_p99": float(np.percentile(ns, 99)) / 1e3,
                      "frame_us_max": float(ns.max()) / 1e3,
                      "realtime_factor": float(dt * n / (ns.sum() * 1e-9))}
    return res
