"""The cases of a sweep or a tuning: run configs built from key paths, checked with the
typed :class:`~cueing.runs.config.RunConfig`, run in tasks, and turned into table rows.

A case is one set of parameter values (key path -> value); it runs on every profile of
the file, each (case, profile) a complete run.  A *task* is a list of such runs, the unit
an executor ships to a worker (:func:`run_task`, a top-level function of plain data, so
local processes and Dask workers run the same code); it runs them with
:func:`~cueing.runs.batch.simulate_many` (batched).
"""

from __future__ import annotations

import copy
import itertools
import math
from pathlib import Path

import numpy as np

from ..configtypes import merged
from ..constants import CUE_AXES
from ..errors import ConfigError
from ..runs.batch import simulate_many
from ..runs.config import config_from_dict
from ..yamlio import load_yaml

__all__ = ["Study", "expand_cases", "set_path", "run_task", "case_row", "ROW_METRICS",
           "perceived_error", "feasible", "false_rotation_frames", "pareto_front"]

#: Metric columns of a row, after case, profile and the parameters: ``objective`` is the
#: value of the objective's score, ``score`` its name (``study_file.SCORES``); both scores
#: are in every row (``perceived_error``: the weighted RMS; ``threshold_score``: the
#: perceptual score, with its per-axis RMS scores ``thr_*``, dimensionless).
ROW_METRICS = (["objective", "score", "perceived_error", "threshold_score", "feasible"]
               + [f"rms_{a}" for a in CUE_AXES] + [f"thr_{a}" for a in CUE_AXES]
               + [f"peak_{a}" for a in CUE_AXES] + [f"corr_{a}" for a in CUE_AXES]
               + ["stroke_fraction", "min_stroke_margin", "interventions",
                  "interventions_velocity", "interventions_acceleration",
                  "interventions_stroke", "tilt_rate_exceedances", "false_rotation_frames",
                  "servo_within_spec",
                  "frames", "batched", "fallback", "washout_fallbacks", "error"])


def set_path(data: dict, path: str, value) -> None:
    """Set ``data[a][b][c] = value`` for the key path ``a.b.c`` (mappings made as needed)."""
    keys = path.split(".")
    node = data
    for k in keys[:-1]:
        if not isinstance(node.get(k), dict):
            node[k] = {}
        node = node[k]
    node[keys[-1]] = value


def _absolute_sources(overlay: dict, folder: Path) -> dict:
    """Replay and segment file paths of a profile entry made absolute (workers elsewhere)."""
    src = overlay.get("aircraft")
    if not isinstance(src, dict):
        return overlay
    if isinstance(src.get("segments"), str):
        src["segments"] = str((folder / src["segments"]).resolve())
    if isinstance(src.get("replay"), dict) and isinstance(src["replay"].get("path"), str):
        src["replay"]["path"] = str((folder / src["replay"]["path"]).resolve())
    return overlay


class Study:
    """The base run config and the profiles of a sweep or tune file, ready to make cases.

    Parameters
    ----------
    spec : SweepFile or TuneFile
    file : path, optional
        The file it came from (errors name it; relative paths resolve against it).
    profiles : mapping or list, optional
        Profiles to use instead of ``spec.profiles`` (the tuning's check profiles).
    """

    def __init__(self, spec, file=None, profiles=None):
        self.spec, self.file = spec, None if file is None else Path(file)
        self.folder = self.file.resolve().parent if self.file else Path.cwd()
        self.base_dir = self.folder
        base = spec.base
        if isinstance(base, str):
            path = self.folder / base
            base = load_yaml(path)
            self.base_dir = path.resolve().parent
        self.base = _absolute_sources(copy.deepcopy(base or {}), self.base_dir)
        self.base.pop("output", None)
        self.profiles = self._profiles(spec.profiles if profiles is None else profiles)

    def _profiles(self, spec):
        items = spec.items() if isinstance(spec, dict) else [(None, p) for p in spec]
        out = []
        for name, entry in items:
            if isinstance(entry, str) and entry.endswith((".yaml", ".yml")):
                run = load_yaml(self.folder / entry)
                overlay = {k: run[k] for k in ("aircraft", "duration", "dt") if k in run}
                folder = (self.folder / entry).resolve().parent
                name = name or Path(entry).stem
            elif isinstance(entry, str):
                overlay, folder, name = {"aircraft": {"profile": entry}}, self.folder, \
                    name or entry
            elif isinstance(entry, dict) and not set(entry) - {"aircraft", "duration", "dt"}:
                overlay, folder = copy.deepcopy(entry), self.folder
            elif isinstance(entry, dict):                  # a bare aircraft section
                overlay, folder = {"aircraft": copy.deepcopy(entry)}, self.folder
            else:
                raise ConfigError(f"found {entry!r}; expected a profile name, a run config "
                                  "file or an aircraft section", file=self.file,
                                  key=f"profiles.{name}" if name else "profiles", value=entry)
            out.append((str(name or f"profile{len(out)}"), _absolute_sources(overlay, folder)))
        return out

    def config(self, params: dict, overlay: dict) -> dict:
        """The run-config mapping of one case on one profile."""
        base = {k: v for k, v in self.base.items() if k != "aircraft" or "aircraft" not in overlay}
        data = copy.deepcopy(merged(base, overlay))             # a profile's source replaces
        for path, value in params.items():
            set_path(data, path, value)
        data.setdefault("name", "case")
        return data

    def check(self, params: dict, profile: str, overlay: dict):
        """Validate one case's config; a ConfigError names this file and the key path."""
        try:
            return config_from_dict(self.config(params, overlay), base_dir=self.base_dir)
        except ConfigError as exc:
            key = exc.key or ""
            hit = next((p for p in params if key == p or key.startswith(p + ".")
                        or p.startswith(key + ".")), None)
            root = "vary" if hasattr(self.spec, "vary") else "params"   # sweep or tune file
            where = (f"{root}.{hit}" if hit else f"profiles.{profile}.{key}"
                     if key.split(".")[0] in overlay else f"base.{key}")
            raise ConfigError(exc.detail, file=self.file, key=where.rstrip("."),
                              value=exc.value) from None


def _grid_values(dim):
    if dim.kind == "values":
        return list(dim.values)
    start, stop, num = dim.linspace
    return [float(v) for v in np.linspace(start, stop, int(num))]


def _draw(dim, rng):
    if dim.kind == "uniform":
        return float(rng.uniform(*dim.uniform))
    if dim.kind == "log_uniform":
        lo, hi = dim.log_uniform
        return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))
    return dim.choice[int(rng.integers(len(dim.choice)))]


def expand_cases(vary: dict, samples: int = 1, seed: int = 0) -> list:
    """Every case of a sweep: the grid of the list dimensions (in file order, the last
    fastest) times ``samples`` draws of the random ones, from one seeded generator in case
    order.  Returns a list of {key path: value}."""
    grid = [(p, _grid_values(d)) for p, d in vary.items() if not d.random]
    rand = [(p, d) for p, d in vary.items() if d.random]
    rng = np.random.default_rng(seed)
    cases = []
    for combo in itertools.product(*[v for _, v in grid]):
        for _ in range(samples if rand else 1):
            case = {p: v for (p, _), v in zip(grid, combo)}
            case.update({p: _draw(d, rng) for p, d in rand})
            cases.append({p: case[p] for p in vary})
    return cases


def perceived_error(rms, weights) -> float:
    """The weighted sum of the per-axis RMS perceived errors (``CUE_AXES`` order)."""
    return float(sum(weights[a] * float(r) for a, r in zip(CUE_AXES, rms)))


def feasible(row, objective) -> bool:
    """No error, at most ``max_interventions``, the smallest margin above the bound and,
    when ``max_false_rotation`` is set (not None), at most that many false rotational-cue
    frames."""
    cap = objective.get("max_false_rotation")
    return (not row.get("error") and row.get("interventions") is not None
            and row["interventions"] <= objective["max_interventions"]
            and row["min_stroke_margin"] >= objective["min_stroke_margin"]
            and (cap is None or row["false_rotation_frames"] <= cap))


def false_rotation_frames(metrics) -> int:
    """False rotational-cue frames of a run, summed over p, q, r: the canal model's
    perceived rate above the perception threshold opposite to the aircraft's, or while the
    aircraft's is below it (``samples`` + ``spurious_samples`` of
    :func:`cueing.perception.metrics.false_cues`, the run's ``metrics.false_cues``)."""
    fc = metrics.false_cues
    return int(np.sum(fc["samples"][3:]) + np.sum(fc["spurious_samples"][3:]))


def case_row(outcome, weights, objective) -> dict:
    """The metric columns (:data:`ROW_METRICS`) of one :class:`CaseOutcome`; ``objective``
    is the objective mapping (its ``score`` picks the ``objective`` column)."""
    row = dict.fromkeys(ROW_METRICS)
    row.update(batched=outcome.batched, fallback=outcome.fallback, error=outcome.error or "",
               score=objective["score"])
    res = outcome.result
    if res is not None:
        row["frames"] = int(res.t.size)
        lim = res.limiter or {}
        kinds = lim.get("by_kind", {})
        row.update(interventions=int(lim.get("count", 0)),
                   **{f"interventions_{k}": int(kinds.get(k, 0))
                      for k in ("velocity", "acceleration", "stroke")})
        row["servo_within_spec"] = res.servo.get("within_spec")
        m = res.metrics
        if m is not None:
            for j, a in enumerate(CUE_AXES):
                row[f"rms_{a}"] = float(m.rms_error[j])
                row[f"peak_{a}"] = float(m.peak_error[j])
                c = float(m.correlation[j])
                row[f"corr_{a}"] = c if math.isfinite(c) else None
            row["perceived_error"] = perceived_error(m.rms_error, weights)
            if m.perceptual is not None:
                row["threshold_score"] = m.perceptual.combined
                row.update({f"thr_{a}": float(m.perceptual.rms[j])
                            for j, a in enumerate(CUE_AXES)})
            row["objective"] = row["threshold_score" if row["score"] == "threshold"
                                   else "perceived_error"]
            row["stroke_fraction"] = float(np.max(m.workspace.stroke_fraction))
            row["min_stroke_margin"] = m.workspace.min_margin_overall
            row["tilt_rate_exceedances"] = (m.tilt_rate or {}).get("samples")
            row["false_rotation_frames"] = false_rotation_frames(m)
    row["feasible"] = feasible(row, objective)
    return row


def run_task(items, objective: dict, batched: bool = True, max_batch: int = 4096) -> list:
    """Run one task: ``items`` are ``(case, profile, config mapping, base_dir)``; returns
    one row per item, ``{"case", "profile", **metrics}`` (the worker function)."""
    from threadpoolctl import threadpool_limits       # one BLAS thread per worker

    with threadpool_limits(1):
        configs, rows = [], []
        for case, profile, data, base_dir in items:
            try:
                configs.append(config_from_dict(data, base_dir=base_dir))
            except ConfigError as exc:
                configs.append(exc)
        runnable = [c for c in configs if not isinstance(c, ConfigError)]
        outcomes = iter(simulate_many(runnable, batch=batched, max_batch=max_batch))
        for (case, profile, _, _), cfg in zip(items, configs):
            if isinstance(cfg, ConfigError):
                row = dict.fromkeys(ROW_METRICS)
                row.update(error=f"ConfigError: {cfg}", feasible=False,
                           score=objective["score"])
            else:
                outcome = next(outcomes)
                row = case_row(outcome, objective["weights"], objective)
                row["washout_fallbacks"] = outcome.washout_fallbacks
            rows.append({"case": case, "profile": profile, **row})
    return rows


def pareto_front(points):
    """Indices of the points (x, y) not dominated (smaller x and y better), sorted by x."""
    idx = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    front, best = [], math.inf
    for i in idx:
        if points[i][1] < best:
            front.append(i)
            best = points[i][1]
    return front
