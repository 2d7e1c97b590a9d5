"""The Objective Motion Cueing Test (ICAO 9625; Hosman & Advani 2016) of a run config's
complete motion system: washout, limiter, extension transformation, servo, sensors, inverse.

``run_omct(config)`` builds the Figure 6 loop the run config describes
(:func:`cueing.runs.build.build_loop`; the config's aircraft is not used) and drives it, for
each test of :data:`~cueing.omct.definitions.OMCT_TESTS` and each frequency, with the
test's sine (:func:`~cueing.omct.definitions.input_histories`).  The platform's true
pose (the converged inverse of the actual actuator lengths) is fitted, after ``settle_time``,
over two blocks of whole periods (:func:`~cueing.omct.fit.fit_phasor`): the
fundamental of each pose component gives the simulator cues at the pilot
(:func:`~cueing.omct.definitions.cue_phasors`) and the test's gain and phase.  The two
blocks must agree to ``tolerance``, or the point is reported as not settled; every limiter
intervention is counted and reported.  See ``docs/omct.md``.

Timing: the loop's frame ``k`` takes the cues of ``t_k`` and its command reaches the base at
``t_k+1`` (``docs/architecture.md``); the response is read there, so an ideal base and a
unity washout give gain 1 and phase 0.  The frame of latency this leaves out is
``omega dt`` of phase lag, reported as ``OMCTResult.frame_latency_deg``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ConfigError, bounded
from ..platform.inverse import solve_pose
from ..runs.build import build_loop, build_platform
from ..runs.simulate import as_config
from .criteria import criterion_band, point_passes
from .fit import fit_phasor, whole_period_window
from .definitions import (OMCT_FREQUENCIES, OMCT_TESTS, check_frequencies, cue_phasors,
                         default_amplitude, find_test, input_histories, omct_gain)

__all__ = ["OMCTPoint", "OMCTResponse", "OMCTResult", "run_omct", "measure_point",
           "point_warnings"]


@dataclass
class OMCTPoint:
    """One test at one frequency: the input ``amplitude`` (rad or m/s^2), the response
    ``H`` (complex, dimensionless), whether it ``settled`` (``drift``: the relative change of
    ``H`` between the two fit blocks), the limiter's ``interventions`` (its actuator-frames
    and its servo-rate stage's pose-axis frames, :mod:`cueing.motion.servo_rate`), the criterion
    ``band`` and ``passed`` (None where the criterion has no band), and ``error`` (a frame
    failed: the message)."""

    test: str
    omega: float
    amplitude: float
    H: complex = complex("nan")
    settled: bool = False
    drift: float = math.nan
    interventions: int = 0
    band: tuple | None = None
    passed: bool | None = None
    error: str | None = None

    @property
    def gain(self) -> float:
        return abs(self.H)

    @property
    def phase_deg(self) -> float:
        return math.degrees(math.atan2(self.H.imag, self.H.real))

    def as_dict(self) -> dict:
        band = self.band
        return {"test": self.test, "omega": self.omega, "amplitude": self.amplitude,
                "gain": self.gain, "phase_deg": self.phase_deg, "settled": self.settled,
                "drift": self.drift, "limiter_interventions": self.interventions,
                "gain_min": band[0] if band else None, "gain_max": band[1] if band else None,
                "phase_min_deg": band[2] if band else None,
                "phase_max_deg": band[3] if band else None, "passed": self.passed,
                "error": self.error}


@dataclass
class OMCTResponse:
    """One test's frequency response (python-control ``FrequencyResponseData`` style):
    ``omega`` (K,) rad/s, ``magnitude`` (K,), ``phase`` (K,) rad, and per point
    ``passed``, ``settled``, ``interventions``."""

    test: str
    points: list

    @property
    def omega(self) -> np.ndarray:
        return np.array([p.omega for p in self.points])

    @property
    def response(self) -> np.ndarray:
        return np.array([p.H for p in self.points])

    @property
    def magnitude(self) -> np.ndarray:
        return np.abs(self.response)

    @property
    def phase(self) -> np.ndarray:
        return np.angle(self.response)

    @property
    def phase_deg(self) -> np.ndarray:
        return np.degrees(self.phase)

    @property
    def passed(self) -> list:
        return [p.passed for p in self.points]

    @property
    def interventions(self) -> np.ndarray:
        return np.array([p.interventions for p in self.points])

    def to_frd(self):
        """The response as a ``control.FrequencyResponseData``."""
        import control

        return control.frd(self.response, self.omega)


@dataclass
class OMCTResult:
    """The OMCT of one run config: ``result["pitch"]`` (or ``result[1]``) is an
    :class:`OMCTResponse`; ``points`` all of them; ``warnings`` what a reader must know
    (limiter interventions, points that did not settle, frames that failed)."""

    name: str
    washout: str
    dt: float
    frequencies: tuple
    points: list = field(default_factory=list)
    warnings: list = field(default_factory=list)

    @property
    def tests(self) -> tuple:
        return tuple(dict.fromkeys(p.test for p in self.points))

    def __getitem__(self, key) -> OMCTResponse:
        test = find_test(key)
        pts = [p for p in self.points if p.test == test.key]
        if not pts:
            raise KeyError(f"test {test.key!r} was not run; run: {', '.join(self.tests)}")
        return OMCTResponse(test.key, pts)

    @property
    def frame_latency_deg(self) -> dict:
        """The phase lag (deg) of the one frame left out of the response, per frequency."""
        return {w: math.degrees(w * self.dt) for w in self.frequencies}

    def rows(self) -> list:
        return [p.as_dict() for p in self.points]


def point_warnings(test, pt, settle_time: float, tolerance: float) -> list:
    """What a reader of point ``pt`` of ``test`` must be told: a failed run, the limiter's
    interventions, a response that did not settle."""
    where = (f"test {test.number} ({test.key}) at {pt.omega:g} rad/s, amplitude "
             f"{pt.amplitude:.4g} {'rad' if test.rotational_input else 'm/s^2'}")
    out = []
    if pt.error:
        out.append(f"{where}: the run failed: {pt.error}")
    if pt.interventions:
        out.append(f"{where}: the limiter intervened in {pt.interventions} actuator-frames "
                   f"(or pose-axis frames of its servo-rate stage); "
                   f"the response is that of the limited platform (lower --scale to stay "
                   f"inside the limits)")
    if not pt.error and not pt.settled:
        out.append(f"{where}: the response did not settle: its fundamental changed by "
                   f"{100 * pt.drift:.3g} % between the two fit blocks (expected at most "
                   f"{100 * tolerance:g} %); lengthen the settle time (now {settle_time:g} s)")
    return out


def _true_poses(platform, record, rows):
    """Converged poses (excursions) of the actual lengths at record rows ``rows`` (slice)."""
    neutral = platform.neutral_pose
    guess = record["cmd"][rows.start - 1:rows.stop - 1] + neutral
    pose, report = solve_pose(platform, record["act_L"][rows], guess=guess, tol=1e-12,
                              check_stroke=False)
    if not np.all(report.converged):
        raise ConfigError("the true pose of the actual lengths did not converge in the fit "
                          "window; expected a platform inside its workspace")
    return pose - neutral


def measure_point(loop, test, omega, amplitude, *, settle_time=20.0, fit_time=5.0,
                  harmonics=4, tolerance=0.01, r_pilot=(0.0, 0.0, 0.0)) -> OMCTPoint:
    """Run ``loop`` (a :class:`~cueing.motion.Figure6Loop`) for one test point; see the
    module docstring.  ``fit_time`` (s) is the least length of each of the two fit blocks
    (whole periods, at least one)."""
    dt = loop.limiter.dt
    period = 2.0 * math.pi / omega
    block = max(1, math.ceil(fit_time / period - 1e-9))
    n = int(math.ceil((settle_time + 2 * block * period) / dt)) + 3
    t = np.arange(n) * dt
    f, w = input_histories(test, omega, amplitude, t, fade=0.5 * settle_time)
    record = loop.run(t, f, w)
    stage = loop.servo_rate                     # limiter.servo_spec_fraction: it limits too
    pt = OMCTPoint(test.key, float(omega), float(amplitude),
                   interventions=len(loop.limiter.interventions)
                   + (0 if stage is None else len(stage.interventions)))
    if record.error is not None:
        pt.error = f"{type(record.error).__name__} at frame {record.completed}: " \
                   f"{bounded(record.error)}"
        return pt
    i0, i1 = whole_period_window(t[:-1], omega, settle_time, 2 * block)
    pose = _true_poses(loop.platform, record, slice(i0 + 1, i1 + 1))   # reached at t_k+1
    tk = t[i0:i1]
    half = (i1 - i0) // 2
    H = []
    for sl in (slice(0, half), slice(half, i1 - i0), slice(0, i1 - i0)):
        P = [fit_phasor(tk[sl], pose[sl, j], omega, harmonics) for j in range(6)]
        H.append(omct_gain(test, cue_phasors(P, omega, r_pilot), omega, amplitude))
    pt.H = H[2]
    pt.drift = abs(H[0] - H[1]) / max(abs(H[2]), 0.01)
    pt.settled = bool(pt.drift <= tolerance)
    return pt


def run_omct(config, tests=None, frequencies=None, *, scale: float = 1.0,
             amplitudes=None, settle_time: float = 20.0, fit_time: float = 5.0,
             harmonics: int = 4, tolerance: float = 0.01, progress=None) -> OMCTResult:
    """The OMCT of the complete motion system of a run config.

    Parameters
    ----------
    config : RunConfig, path or mapping
        The run config (its washout, limiter, servo, sensors, inverse, feedback, pilot).
    tests : iterable of int or str, optional
        Test numbers or keys; default all ten.
    frequencies : iterable of float, optional
        rad/s; default :data:`OMCT_FREQUENCIES`.
    scale : float
        Factor on the default amplitudes (:func:`default_amplitude`).
    amplitudes : callable(test, omega) -> float, optional
        Replaces the default amplitudes (rad or m/s^2).
    settle_time, fit_time : float
        Time left for the transient, and least length of each of the two fit blocks, s.
    harmonics : int
        Harmonics fitted with the fundamental.
    tolerance : float
        Largest relative change of the response between the fit blocks of a settled point.
    progress : callable(done, total, point), optional

    Returns
    -------
    OMCTResult
    """
    cfg = as_config(config)
    freqs = OMCT_FREQUENCIES if frequencies is None else frequencies
    freqs = check_frequencies(freqs, cfg.dt)
    chosen = [find_test(k) for k in (tests or [t.number for t in OMCT_TESTS])]
    for name, value, least in (("scale", scale, "> 0"), ("settle_time", settle_time, ">= 0"),
                               ("fit_time", fit_time, "> 0"), ("tolerance", tolerance, "> 0")):
        if not (isinstance(value, (int, float)) and math.isfinite(value)
                and (value >= 0 if least == ">= 0" else value > 0)):
            raise ConfigError(f"{name}: found {value!r}; expected a finite number {least}")
    platform = build_platform(cfg)
    loop = build_loop(cfg, platform)
    result = OMCTResult(cfg.name, cfg.washout.type, cfg.dt, freqs)
    total, done = len(chosen) * len(freqs), 0
    for test in chosen:
        for omega in freqs:
            amp = amplitudes(test, omega) if amplitudes else default_amplitude(test, omega,
                                                                                scale)
            pt = measure_point(loop, test, omega, amp, settle_time=settle_time,
                               fit_time=fit_time, harmonics=harmonics, tolerance=tolerance,
                               r_pilot=cfg.pilot.offset)
            pt.band = criterion_band(test.key, omega)
            pt.passed = point_passes(pt)
            result.points.append(pt)
            result.warnings += point_warnings(test, pt, settle_time, tolerance)
            done += 1
            if progress is not None:
                progress(done, total, pt)
    return result
