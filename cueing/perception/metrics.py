"""Cueing metrics: aircraft vs simulator perceived cues, tilt rate and workspace use.

Definitions (``docs/perception.md`` has the full text).  Six axes, ``fx, fy, fz`` (perceived
specific force, m/s^2) and ``p, q, r`` (perceived angular velocity, rad/s); ``a_k`` is the
aircraft's perceived cue, ``s_k`` the simulator's, ``e_k = s_k - a_k``, N samples at ``dt``:

- RMS error ``sqrt(mean(e^2))``, peak error ``max |e|``;
- correlation: Pearson's coefficient of ``a`` and ``s`` (NaN if either is constant);
- delay: the lag ``d`` (s, within ``+-max_lag``) maximising the cross-correlation of the
  mean-removed signals, positive when the simulator lags (``s(t) ~ a(t - d)``);
- false cues: samples with ``s_k a_k < 0`` and ``|s_k| > threshold`` (the simulator is felt
  moving the opposite way), as a count, a fraction, a duration and a number of events
  (runs of consecutive samples); also *spurious* cues, felt in the simulator above the
  threshold while the aircraft's stays below it.  Specific force is taken relative to
  ``f_ref`` (default ``(0, 0, -g)``) so that the 1 g at rest is no cue;
- tilt-rate exceedances: samples where ``|tilt rate|`` of pitch or roll exceeds the limit;
- workspace use (:func:`workspace_use`): per actuator the fraction of the stroke used and
  the minimum margin to the length limits;
- the perceptual score (:mod:`cueing.perception.thresholds`): the cue errors at the pilot
  (not through the vestibular models) in multiples of each axis's perception threshold,
  per axis and combined as dimensionless numbers only (``perceptual_score`` in
  :meth:`CueingMetrics.to_dict`).
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field

import numpy as np
import scipy.signal

from .thresholds import PERCEPTION_THRESHOLDS, ThresholdScore, threshold_score
from .vestibular import VestibularModel
from ..constants import G
from ..constants import CUE_AXES
from ..validation import check_array
from ..errors import ConfigError

__all__ = [
    "UNITS",
    "CueingMetrics",
    "WorkspaceUse",
    "cueing_metrics",
    "cue_delay",
    "false_cues",
    "tilt_rate_exceedances",
    "workspace_use",
]

UNITS = ("m/s^2", "m/s^2", "m/s^2", "rad/s", "rad/s", "rad/s")
DEFAULT_THRESHOLDS = PERCEPTION_THRESHOLDS
"""False-cue thresholds on perceived cues (m/s^2, rad/s): the literature's direction-detection
thresholds of :data:`cueing.perception.thresholds.PERCEPTION_THRESHOLDS` (Benson et al. 1986,
1989), the same as the perceptual score's.  Applied to the vestibular models' outputs: the
canal models' gain is about 1 over 0.3-3 rad/s, the default otolith model's 0.4-0.85, so for
specific force the threshold is the stimulus threshold only approximately
(``docs/perception.md``)."""


def _jsonable(obj):
    """Arrays to lists, NaN and inf to None, recursively."""
    if isinstance(obj, dict):
        return {k: _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return float(obj) if math.isfinite(obj) else None
    return obj


def _series(value, name, k):
    arr = check_array(value, name, (k,))
    if arr.ndim != 2 or arr.shape[0] < 1:
        raise ConfigError(f"{name}: expected shape (N, {k}), found shape {arr.shape}")
    return arr


# -- single metrics ----------------------------------------------------------------
def cue_delay(reference, signal, dt: float, max_lag: float = 2.0) -> np.ndarray:
    """Lag of maximum cross-correlation per column, s; positive when ``signal`` lags.

    Parameters
    ----------
    reference, signal : array_like (N, k)
    dt : float
        Sample period, s.
    max_lag : float
        Largest lag searched, s.

    Returns
    -------
    ndarray (k,)
        NaN for a column where either signal is constant, or where the peak sits on the
        edge of the search window (no maximum inside it).
    """
    ref = _series(reference, "reference", np.shape(reference)[-1])
    sig = _series(signal, "signal", ref.shape[1])
    if sig.shape != ref.shape:
        raise ConfigError(f"signal: expected shape {ref.shape}, found shape {sig.shape}")
    n = ref.shape[0]
    lags = scipy.signal.correlation_lags(n, n, mode="full")
    window = np.abs(lags) <= int(round(max_lag / dt))
    out = np.full(ref.shape[1], np.nan)
    for j in range(ref.shape[1]):
        a = ref[:, j] - ref[:, j].mean()
        s = sig[:, j] - sig[:, j].mean()
        if not (np.any(a) and np.any(s)):
            continue
        xc = scipy.signal.correlate(s, a, mode="full")[window]
        i = int(np.argmax(xc))
        if i == 0 or i == xc.size - 1:
            continue                                   # peak on the window's edge
        out[j] = lags[window][i] * dt
    return out


def false_cues(reference, signal, threshold, dt: float) -> dict:
    """Samples where ``signal`` opposes ``reference`` in sign with ``|signal| > threshold``.

    Returns a dict of (k,) arrays: ``samples`` (int), ``fraction``, ``duration`` (s),
    ``events`` (runs of consecutive false-cue samples), and ``spurious_samples``: samples
    where ``|signal| > threshold`` while ``|reference| <= threshold`` (a cue felt in the
    simulator where the aircraft gives none, e.g. the tilt of tilt coordination).
    """
    ref = _series(reference, "reference", np.shape(reference)[-1])
    sig = _series(signal, "signal", ref.shape[1])
    thr = np.broadcast_to(np.asarray(threshold, dtype=float), (ref.shape[1],))
    mask = (sig * ref < 0.0) & (np.abs(sig) > thr)
    samples = mask.sum(axis=0)
    starts = mask & ~np.vstack([np.zeros((1, mask.shape[1]), bool), mask[:-1]])
    spurious = ((np.abs(sig) > thr) & (np.abs(ref) <= thr)).sum(axis=0)
    return {"samples": samples, "fraction": samples / ref.shape[0],
            "duration": samples * dt, "events": starts.sum(axis=0),
            "spurious_samples": spurious}


def tilt_rate_exceedances(tilt_rate, limit: float = math.radians(3.0)) -> dict:
    """Exceedances of ``|tilt_rate|`` (N, k) rad/s over ``limit`` rad/s (any column).

    Returns ``samples`` (int), ``fraction``, ``max_rate`` (rad/s), ``limit``.
    """
    rate = _series(tilt_rate, "tilt_rate", np.shape(tilt_rate)[-1])
    over = np.any(np.abs(rate) > limit * (1.0 + 1e-9), axis=1)   # 1e-9: rounding only
    return {"samples": int(over.sum()), "fraction": float(over.mean()),
            "max_rate": float(np.abs(rate).max()), "limit": float(limit)}


@dataclass
class WorkspaceUse:
    """How much of the actuator stroke a trajectory uses.

    Attributes
    ----------
    stroke_fraction : ndarray (6,)
        ``(max l_i - min l_i) / (l_max - l_min)``: the share of the stroke swept.
    travel_fraction : ndarray (6,)
        Largest travel from the neutral length as a fraction of the travel available in
        that direction (1: a limit reached, > 1: exceeded).
    min_margin : ndarray (6,)
        ``min_k min(l_i - l_min, l_max - l_i)``, m (negative: outside the stroke).
    worst_actuator : int
        Actuator (1-6) with the smallest margin; ``worst_sample`` its sample index.
    samples_outside : int
        Samples with any actuator outside the stroke.
    """

    stroke_fraction: np.ndarray
    travel_fraction: np.ndarray
    min_margin: np.ndarray
    worst_actuator: int
    worst_sample: int
    samples_outside: int

    @property
    def min_margin_overall(self) -> float:
        """Smallest margin of any actuator, m."""
        return float(self.min_margin.min())

    def to_dict(self) -> dict:
        return _jsonable({**asdict(self), "min_margin_overall": self.min_margin_overall})


def workspace_use(platform, excursion) -> WorkspaceUse:
    """Workspace use of a pose-excursion history (N, 6) on ``platform`` (a cueing.Platform)."""
    exc = _series(excursion, "excursion", 6)
    L = platform.leg_lengths(platform.pose_from_excursion(exc))
    lo, hi = (float(v) for v in platform.length_limits)
    neutral = np.asarray(platform.neutral_lengths, dtype=float)
    travel = np.maximum(np.maximum(L.max(0) - neutral, 0.0) / (hi - neutral),
                        np.maximum(neutral - L.min(0), 0.0) / (neutral - lo))
    margin_t = np.minimum(L - lo, hi - L)                       # (N, 6)
    k, i = np.unravel_index(np.argmin(margin_t), margin_t.shape)
    return WorkspaceUse(stroke_fraction=(L.max(0) - L.min(0)) / (hi - lo),
                        travel_fraction=travel, min_margin=margin_t.min(0),
                        worst_actuator=int(i) + 1, worst_sample=int(k),
                        samples_outside=int(np.any(margin_t < 0.0, axis=1).sum()))


# -- all together -----------------------------------------------------------------
@dataclass
class CueingMetrics:
    """All cueing metrics of one run; arrays are per axis in :data:`CUE_AXES` order."""

    dt: float
    n_samples: int
    rms_error: np.ndarray
    peak_error: np.ndarray
    correlation: np.ndarray
    delay: np.ndarray
    false_cues: dict
    false_cue_thresholds: np.ndarray
    tilt_rate: dict | None = None
    workspace: WorkspaceUse | None = None
    perception: dict = field(default_factory=dict)
    perceptual: ThresholdScore | None = None
    axes: tuple = CUE_AXES
    units: tuple = UNITS

    def to_dict(self) -> dict:
        """Nested plain-Python dict (JSON-ready; NaN and inf become None)."""
        per_axis = {
            ax: {"unit": unit, "rms_error": self.rms_error[j], "peak_error": self.peak_error[j],
                 "correlation": self.correlation[j], "delay": self.delay[j],
                 "false_cues": {k: v[j] for k, v in self.false_cues.items()},
                 "false_cue_threshold": self.false_cue_thresholds[j]}
            for j, (ax, unit) in enumerate(zip(self.axes, self.units))}
        return _jsonable({
            "dt": self.dt, "n_samples": self.n_samples, "perception": self.perception,
            "axes": per_axis, "tilt_rate": self.tilt_rate,
            "workspace": None if self.workspace is None else self.workspace.to_dict(),
            "perceptual_score": None if self.perceptual is None else self.perceptual.to_dict()})

    def to_json(self, indent: int = 2) -> str:
        return json.dumps(self.to_dict(), indent=indent, allow_nan=False)


def cueing_metrics(dt: float, f_aircraft, w_aircraft, f_sim, w_sim, *, perception=None,
                   thresholds=DEFAULT_THRESHOLDS, f_ref=(0.0, 0.0, -G), max_lag: float = 2.0,
                   tilt_rate=None, tilt_rate_limit: float = math.radians(3.0),
                   platform=None, excursion=None) -> CueingMetrics:
    """Compare aircraft and simulator cues through a vestibular model.

    Parameters
    ----------
    dt : float
        Sample period, s.
    f_aircraft, w_aircraft, f_sim, w_sim : array_like (N, 3)
        Specific force (m/s^2) and angular velocity (rad/s) at the pilot, body axes.
    perception : VestibularModel, optional
        Default: ``VestibularModel(dt)`` (the default canal and otolith sets).
    thresholds : array_like (6,)
        False-cue thresholds on perceived cues (m/s^2 for fx..fz, rad/s for p..r).
    f_ref : array_like (3,)
        Specific force taken as no cue, m/s^2.
    max_lag : float
        Delay search range, s.
    tilt_rate : array_like (N, k), optional
        Tilt rates (rad/s) to check against ``tilt_rate_limit``; when omitted and
        ``excursion`` is given, the backward difference of its pitch and roll is used.
    platform, excursion : cueing.Platform and array_like (N, 6), optional
        For :func:`workspace_use`.
    """
    series = [_series(v, n, 3) for v, n in ((f_aircraft, "f_aircraft"), (w_aircraft, "w_aircraft"),
                                            (f_sim, "f_sim"), (w_sim, "w_sim"))]
    n = series[0].shape[0]
    for arr, name in zip(series, ("f_aircraft", "w_aircraft", "f_sim", "w_sim")):
        if arr.shape != (n, 3):
            raise ConfigError(f"{name}: expected shape ({n}, 3), found shape {arr.shape}")
    model = VestibularModel(dt) if perception is None else perception
    if abs(model.dt - dt) > 1e-9 * dt:
        raise ConfigError(f"perception: expected a model at dt = {dt:g} s, found dt = "
                         f"{model.dt:g} s")
    ref = check_array(f_ref, "f_ref", (3,), exact=True)
    a = np.hstack(model.perceive(series[0] - ref, series[1]))
    s = np.hstack(model.perceive(series[2] - ref, series[3]))
    e = s - a
    thr = check_array(thresholds, "thresholds", (6,), exact=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        da, ds = a - a.mean(0), s - s.mean(0)
        corr = (da * ds).sum(0) / np.sqrt((da * da).sum(0) * (ds * ds).sum(0))
    tilt = None
    if tilt_rate is None and excursion is not None:
        exc = _series(excursion, "excursion", 6)
        tilt_rate = np.vstack([np.zeros((1, 2)), np.diff(exc[:, 4:6], axis=0) / dt])
    if tilt_rate is not None:
        tilt = tilt_rate_exceedances(tilt_rate, tilt_rate_limit)
    work = None
    if platform is not None:
        if excursion is None:
            raise ConfigError("excursion: expected the pose-excursion history (N, 6) "
                             "when a platform is given, found None")
        work = workspace_use(platform, excursion)
    return CueingMetrics(
        dt=float(dt), n_samples=n, rms_error=np.sqrt((e * e).mean(0)),
        peak_error=np.abs(e).max(0), correlation=corr,
        delay=cue_delay(a, s, dt, max_lag), false_cues=false_cues(a, s, thr, dt),
        false_cue_thresholds=thr, tilt_rate=tilt, workspace=work,
        perception={"canal": model.canal.name, "otolith": model.otolith.name},
        perceptual=threshold_score(*series))
