"""The figures of one or several runs, overlaid: cues at the pilot, perceived cues with the
perception thresholds, the pose, the leg lengths against their stroke (limiter
interventions, smallest margin) and the servo's tracking against its spec.

Every figure is plain Plotly data (:mod:`cueing.report.traces`); rotations are drawn in
deg (the CSV holds rad: a trace's ``meta.scale`` says so), time in s.
"""

from __future__ import annotations

import math

import numpy as np

from ..constants import CUE_AXES, G, LEG_NAMES, POSE_AXES
from ..errors import CueingError
from ..perception.vestibular import VestibularModel
from ..runs.build import build_platform
from ..runs.config import config_from_dict
from .traces import COLORS, figure, floor_ranges, grid_layout, hline, line

__all__ = ["run_figures", "cues_figure", "perceived_figure", "pose_figure", "legs_figure",
           "servo_figure", "stroke_limits"]

CUE_LABELS = ("f_x (m/s²)", "f_y (m/s²)", "f_z (m/s²)", "p (deg/s)", "q (deg/s)",
              "r (deg/s)")
POSE_LABELS = ("x (m)", "y (m)", "z (m)", "ψ (deg)", "θ (deg)", "φ (deg)")
#: Limiter interventions drawn at most (every k-th beyond; all are in interventions.csv).
MAX_MARKERS = 2000
#: Smallest y half-span per panel (display units): cues m/s^2, deg/s; pose m, deg.
CUE_FLOOR = (0.05, 0.05, 0.05, 0.1, 0.1, 0.1)
POSE_FLOOR = (0.005, 0.005, 0.005, 0.1, 0.1, 0.1)
_SCALE = (1.0, 1.0, 1.0, math.degrees(1.0), math.degrees(1.0), math.degrees(1.0))


def _color(k: int) -> str:
    return COLORS[k % len(COLORS)]


def _label(run, runs) -> str:
    return run.name if len(runs) == 1 else f"{run.name} ({run.path.name})"


def _threshold_band(run, j, ax, trace):
    """The aircraft cue ± the perception threshold of the axis (``summary.json``
    metrics.perceptual_score.axes.*.threshold: the cue error the pilot would not notice),
    on the drawn samples of the aircraft's trace ``trace``; None without a threshold."""
    axes = ((run.summary.get("metrics") or {}).get("perceptual_score") or {}).get("axes") or {}
    thr = (axes.get(ax) or {}).get("threshold")
    if thr is None:
        return None
    x, y, d = trace["x"], trace["y"], thr * _SCALE[j]
    return {"type": "scatter", "mode": "lines", "fill": "toself", "hoverinfo": "skip",
            "x": np.concatenate([x, x[::-1]]), "y": np.concatenate([y + d, (y - d)[::-1]]),
            "xaxis": trace["xaxis"], "yaxis": trace["yaxis"], "line": {"width": 0},
            "fillcolor": "rgba(0,0,0,0.12)", "name": "aircraft ± perception threshold",
            "legendgroup": "threshold", "showlegend": j == 0, "meta": {"threshold": thr}}


def cues_figure(runs, fig_id):
    """Aircraft vs platform cues at the pilot station (``ac_*``, ``sim_*``), six panels; the
    first run's aircraft cue in a grey band of ± the perception threshold."""
    data = []
    for j, ax in enumerate(CUE_AXES):
        ac = line(runs[0].t, runs[0].signals[f"ac_{ax}"], "", scale=_SCALE[j], panel=j + 1)
        band = _threshold_band(runs[0], j, ax, ac)
        if band is not None:
            data.append(band)
    for k, run in enumerate(runs):
        name = _label(run, runs)
        for j, ax in enumerate(CUE_AXES):
            first = j == 0
            data.append(line(run.t, run.signals[f"ac_{ax}"], f"aircraft: {name}",
                             panel=j + 1, color="#000000" if k == 0 else _color(k),
                             dash="solid" if k == 0 else "dot", legend=first,
                             column=f"ac_{ax}", scale=_SCALE[j]))
            data.append(line(run.t, run.signals[f"sim_{ax}"], f"platform: {name}",
                             panel=j + 1, color=_color(k), legend=first, column=f"sim_{ax}",
                             scale=_SCALE[j]))
    layout = grid_layout(3, 2, CUE_LABELS, title="Cues at the pilot: aircraft vs platform; "
                         "grey: the aircraft's cue ± the perception threshold")
    return figure(fig_id, data, floor_ranges(layout, data, CUE_FLOOR))


def _perceived(run, prefix):
    """Perceived cues (N, 6) of ``prefix`` (``ac`` or ``sim``) by the run's vestibular
    models (``summary.json`` metrics.perception), specific force relative to rest."""
    models = (run.summary.get("metrics") or {}).get("perception") or {}
    model = VestibularModel(run.dt, canal=models.get("canal", "chalmers"),
                            otolith=models.get("otolith", "chalmers"))
    cues = run.signals[prefix]
    p = model.perceive(cues[:, :3] - [0.0, 0.0, -G], cues[:, 3:])
    return np.hstack([p.f, p.w])


def perceived_figure(runs, fig_id):
    """Perceived aircraft vs perceived platform cues, the false-cue thresholds (± of
    ``summary.json``'s ``false_cue_threshold`` per axis) dotted."""
    data, shapes = [], []
    for k, run in enumerate(runs):
        name = _label(run, runs)
        ac, sim = _perceived(run, "ac"), _perceived(run, "sim")
        for j in range(6):
            data.append(line(run.t, ac[:, j], f"perceived aircraft: {name}", panel=j + 1,
                             color="#000000" if k == 0 else _color(k),
                             dash="solid" if k == 0 else "dot", legend=j == 0,
                             scale=_SCALE[j]))
            data.append(line(run.t, sim[:, j], f"perceived platform: {name}", panel=j + 1,
                             color=_color(k), legend=j == 0, scale=_SCALE[j]))
    axes = (runs[0].summary.get("metrics") or {}).get("axes") or {}
    floors = list(CUE_FLOOR)
    for j, ax in enumerate(CUE_AXES):
        thr = (axes.get(ax) or {}).get("false_cue_threshold")
        if thr is not None:
            shapes += [hline(s * thr * _SCALE[j], j + 1) for s in (-1, 1)]
            floors[j] = max(floors[j], 1.5 * thr * _SCALE[j])
    layout = grid_layout(3, 2, CUE_LABELS, title="Perceived cues (vestibular models): "
                         "aircraft vs platform; dotted: perception thresholds")
    layout["shapes"] = shapes
    return figure(fig_id, data, floor_ranges(layout, data, floors))


def pose_figure(runs, fig_id):
    """Washout request, command after the limiter and actual pose, six panels."""
    data = []
    styles = (("req", "request", "dot", 1.0), ("cmd", "command", "solid", 1.5),
              ("act", "actual", "dash", 1.5))
    for k, run in enumerate(runs):
        name = _label(run, runs)
        for j, ax in enumerate(POSE_AXES):
            for sig, what, dash, width in styles:
                data.append(line(run.t, run.signals[f"{sig}_{ax}"], f"{what}: {name}",
                                 panel=j + 1, color=_color(k), dash=dash, width=width,
                                 legend=j == 0, column=f"{sig}_{ax}", scale=_SCALE[j]))
    layout = grid_layout(3, 2, POSE_LABELS, title="Platform pose: request, command, actual")
    return figure(fig_id, data, floor_ranges(layout, data, POSE_FLOOR))


def stroke_limits(run):
    """``(min, max)`` leg length (m) of the run's platform, or None if it cannot be built
    from ``config.yaml`` (a platform file that moved)."""
    try:
        lo, hi = build_platform(config_from_dict(run.config)).length_limits
    except (CueingError, OSError, TypeError, ValueError):
        return None
    return float(lo), float(hi)


def _margin_marker(run, k, name):
    ws = (run.summary.get("metrics") or {}).get("workspace") or {}
    leg, sample = ws.get("worst_actuator"), ws.get("worst_sample")
    if leg is None or sample is None or not 0 <= sample < run.t.size:
        return []
    value = float(run.signals[f"act_L{leg}"][sample])
    return [{"type": "scatter", "mode": "markers+text", "x": [float(run.t[sample])],
             "y": [value], "name": f"smallest margin: {name}", "legendgroup": f"m{k}",
             "marker": {"symbol": "star", "size": 14, "color": _color(k)},
             "text": [f"L{leg}: {ws.get('min_margin_overall', float('nan')):.3f} m"],
             "textposition": "top center", "meta": {"column": f"act_L{leg}"}}]


def _intervention_marker(run, k, name):
    if not run.interventions:
        return []
    step = max(1, math.ceil(len(run.interventions) / MAX_MARKERS))
    rows = run.interventions[::step]
    label = f"limiter: {name}" + (f" (every {step}th of {len(run.interventions)})"
                                  if step > 1 else "")
    return [{"type": "scatter", "mode": "markers", "name": label,
             "x": np.array([r["t"] for r in rows]), "y": np.array([r["limited"] for r in rows]),
             "text": [f"L{r['actuator']} {r['kind']}: {r['requested']:.4g} -> "
                      f"{r['limited']:.4g}" for r in rows],
             "marker": {"symbol": "x", "size": 7,
                        "color": [COLORS[(r["actuator"] - 1) % len(COLORS)] for r in rows]},
             "legendgroup": f"i{k}", "meta": {"column": "interventions.csv"}}]


def legs_figure(runs, fig_id):
    """Commanded and actual leg lengths (m) against the stroke; limiter interventions
    (``interventions.csv``) as crosses in the colour of their leg; the smallest margin
    (``summary.json`` workspace) as a star."""
    data, shapes = [], []
    for k, run in enumerate(runs):
        name = _label(run, runs)
        for i, leg in enumerate(LEG_NAMES):
            data.append(line(run.t, run.signals[f"cmd_{leg}"], f"{leg} command: {name}",
                             color=COLORS[i], group=f"{leg}{k}", column=f"cmd_{leg}"))
            data.append(line(run.t, run.signals[f"act_{leg}"], f"{leg} actual: {name}",
                             color=COLORS[i], dash="dash", width=0.8, legend=False,
                             group=f"{leg}{k}", column=f"act_{leg}"))
        data += _intervention_marker(run, k, name) + _margin_marker(run, k, name)
    limits = stroke_limits(runs[0])
    if limits is not None:
        shapes = [hline(v, 1, color="#000000", dash="dash") for v in limits]
    layout = grid_layout(1, 1, ["leg length (m)"], height=480, title="Leg lengths against "
                         "the stroke (black dashed" + ("" if limits else ": unknown") + ")")
    layout["shapes"] = shapes
    return figure(fig_id, data, layout)


def servo_figure(runs, fig_id):
    """The servo's tracking: actual pose at t_k minus the command issued at t_k-1 (due at
    t_k), per DOF, against ± its spec (``summary.json`` servo.spec) dotted."""
    data, shapes = [], []
    for k, run in enumerate(runs):
        name = _label(run, runs)
        cmd, act = run.signals["cmd"], run.signals["act"]
        err = act[1:] - cmd[:-1]
        for j in range(6):
            data.append(line(run.t[1:], err[:, j], f"actual - command: {name}", panel=j + 1,
                             color=_color(k), legend=j == 0, scale=_SCALE[j]))
    spec = (runs[0].summary.get("servo") or {}).get("spec")
    floors = POSE_FLOOR
    if spec:
        shapes = [hline(s * v * _SCALE[j], j + 1) for j, v in enumerate(spec) for s in (-1, 1)]
        floors = [1.3 * v * _SCALE[j] for j, v in enumerate(spec)]
    layout = grid_layout(3, 2, POSE_LABELS, title="Servo: actual minus commanded pose; "
                         "dotted: the tracking spec")
    layout["shapes"] = shapes
    return figure(fig_id, data, floor_ranges(layout, data, floors))


def run_figures(runs, prefix: str) -> list:
    """The five figures of ``runs`` (:class:`~cueing.report.reader.RunData`), overlaid."""
    makers = (cues_figure, perceived_figure, pose_figure, legs_figure, servo_figure)
    return [make(runs, f"{prefix}-{make.__name__.replace('_figure', '')}") for make in makers]
