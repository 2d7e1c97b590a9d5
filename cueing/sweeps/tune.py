"""``cueing tune TUNE.yaml``: a washout's parameters tuned for a platform and profiles.

Minimises the objective's score averaged over the profiles (``objective.score``,
``study_file.SCORES``: the threshold score, each axis's RMS cue error in multiples of its
perception threshold combined as dimensionless numbers, by default; or ``weighted_rms``,
the weighted sum of the per-axis RMS perceived errors of
:func:`cueing.perception.metrics.cueing_metrics`) subject to no limiter
intervention (at most ``objective.max_interventions``) and a smallest stroke margin of at
least ``objective.min_stroke_margin`` on every profile.  Optuna does the search
(``sampler: tpe``, constrained, seeded; or ``random``): ``batch`` trials are asked at once
and their runs (trials x profiles) go to the executor as tasks, each stepped as a batch,
exactly as a sweep's.  Writes ``best_params.yaml`` (a ``washout`` section a run config can
use, with the parameter set it was tuned from), ``history.csv``, ``tune_progress.png`` and
``summary.json``, each stating the objective; with ``check`` profiles, the best and the
base are run on them too.
"""

from __future__ import annotations

import csv
import io
import json
import time
from pathlib import Path

import yaml

from ..errors import ConfigError
from ..files import write_atomic
from .executors import make_executor
from .sweep import run_items
from .cases import Study
from .study_file import SCORES, load_tune
from .plots import save_tune_progress

__all__ = ["run_tune", "score", "compare_table"]


def _optuna():
    try:
        import optuna
    except ImportError:
        raise ConfigError("cueing tune needs Optuna; expected pip install -e \".[tune]\"",
                          key="sampler") from None
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    return optuna


def _distribution(optuna, dim):
    if dim.kind == "uniform":
        return optuna.distributions.FloatDistribution(*dim.uniform)
    if dim.kind == "log_uniform":
        return optuna.distributions.FloatDistribution(*dim.log_uniform, log=True)
    return optuna.distributions.CategoricalDistribution(dim.choice)


def score(rows, objective) -> dict:
    """A trial's objective and constraints from its rows (one per profile).

    ``constraints`` are <= 0 when met: the worst excess of interventions over the allowed
    number, the worst shortfall of the stroke margin (m) and the worst excess of false
    rotational-cue frames over ``max_false_rotation`` (0 when it is None: no bound); a
    failed run violates all three.
    """
    if any(r.get("objective") is None for r in rows):
        return {"objective": None, "constraints": [1.0, 1.0, 1.0], "feasible": False}
    err = sum(r["objective"] for r in rows) / len(rows)
    over = max(r["interventions"] - objective["max_interventions"] for r in rows)
    short = max(objective["min_stroke_margin"] - r["min_stroke_margin"] for r in rows)
    cap = objective.get("max_false_rotation")
    false = 0 if cap is None else max(r["false_rotation_frames"] - cap for r in rows)
    return {"objective": err, "constraints": [float(over), float(short), float(false)],
            "feasible": over <= 0 and short <= 0 and false <= 0}


def _base_values(study, paths):
    """The base config's values of the tuned key paths (None where it gives none)."""
    from ..runs.config import config_from_dict

    cfg = config_from_dict(study.base or {})
    data, params = cfg.data(), cfg.washout_params.model_dump(mode="json")
    out = {}
    for p in paths:
        keys = p.split(".")
        node = {"washout": {"params": params}} if keys[:2] == ["washout", "params"] else data
        for k in keys:
            node = node.get(k) if isinstance(node, dict) else None
        if isinstance(node, dict):                   # a section, not one value: refused
            raise ConfigError(f"names a section (keys {', '.join(node)}); expected the key "
                              "path of one value", file=study.file, key=f"params.{p}")
        out[p] = node
    return out


def _items(study, trials, start):
    items = []                              # profile by profile: a task batches one profile
    for name, overlay in study.profiles:
        for j, params in enumerate(trials):
            study.check(params, name, overlay)
            items.append((start + j, name, study.config(params, overlay), str(study.base_dir)))
    return items


def _search(spec, study, executor, progress):
    optuna = _optuna()
    objective = spec.objective.model_dump()
    dists = {p: _distribution(optuna, d) for p, d in spec.params.items()}
    new_api = hasattr(optuna.trial.Trial, "set_constraint")           # Optuna >= 5
    kw = {} if new_api else {"constraints_func": lambda t: t.user_attrs["constraints"]}
    sampler = (optuna.samplers.TPESampler(seed=spec.seed, multivariate=True, **kw)
               if spec.sampler == "tpe" else optuna.samplers.RandomSampler(seed=spec.seed))
    study_o = optuna.create_study(direction="minimize", sampler=sampler)
    if spec.start_from_base:
        base = _base_values(study, spec.params)
        if all(v is not None for v in base.values()):
            study_o.enqueue_trial(base)
    history = []
    while len(history) < spec.trials:
        n = min(spec.batch, spec.trials - len(history))
        asked = [study_o.ask(dists) for _ in range(n)]
        trials = [dict(t.params) for t in asked]
        rows = run_items(_items(study, trials, len(history)), objective, executor,
                         batch_size=spec.executor.batch_size, batched=spec.executor.batched,
                         progress=progress, label=f"{spec.name} trials {len(history)}+{n}")
        for j, (trial, params) in enumerate(zip(asked, trials)):
            s = score([r for r in rows if r["case"] == len(history)], objective)
            trial.set_user_attr("constraints", s["constraints"])
            if new_api:
                trial.set_constraint("interventions_excess", s["constraints"][0])
                trial.set_constraint("margin_shortfall", s["constraints"][1])
                trial.set_constraint("false_rotation_excess", s["constraints"][2])
            value = s["objective"] if s["objective"] is not None else 1e9
            study_o.tell(trial, value)
            history.append({"trial": len(history), **params, **s})
    return history


def _best(history):
    feas = [h for h in history if h["feasible"]]
    return min(feas, key=lambda h: h["objective"]) if feas else None


def _params_yaml(spec, study, best) -> str:
    """``best_params.yaml``: the washout section of a run config with the tuned values."""
    washout = dict((study.base or {}).get("washout") or {"type": "classical"})
    section = {"washout": {k: v for k, v in washout.items() if k != "params"}}
    section["washout"]["params"] = dict(washout.get("params") or {})
    other = {}
    for path in spec.params:
        keys = path.split(".")
        node = section if keys[0] == "washout" else other
        for k in keys[:-1]:
            node = node.setdefault(k, {})
        node[keys[-1]] = best[path]
    head = (f"# Tuned by cueing tune ({spec.name}), objective.score: {spec.objective.score}\n"
            f"# = {spec.objective.label}: {best['objective']:.4g}\n"
            f"# (mean over {', '.join(n for n, _ in study.profiles)}), no limiter "
            f"intervention, stroke margin >= {spec.objective.min_stroke_margin:g} m"
            + ("" if spec.objective.max_false_rotation is None else
               f", at most {spec.objective.max_false_rotation} false rotational-cue frames")
            + " on each.\n"
            "# Paste the washout section into a run config.\n")
    return head + yaml.safe_dump({**section, **other}, sort_keys=False)


def _run_on(spec, study, params_list, executor, progress, label):
    """Rows of each parameter set (case j) on the study's profiles."""
    rows = run_items(_items(study, params_list, 0), spec.objective.model_dump(), executor,
                     batch_size=spec.executor.batch_size, batched=spec.executor.batched,
                     progress=progress, label=label)
    return rows


def compare_table(rows, labels) -> list:
    """Rows ``{profile, label: objective, ...}`` of several cases (case j = labels[j])."""
    out = {}
    for r in rows:
        line = out.setdefault(r["profile"], {"profile": r["profile"]})
        err = r.get("objective")
        line[labels[r["case"]]] = None if err is None else err
        line[f"{labels[r['case']]} ok"] = bool(r.get("feasible"))
    return list(out.values())


def _write_history(path, history, keys, score):
    """``history.csv``: one row per trial; ``score`` names the objective's score."""
    buf = io.StringIO()
    out = csv.writer(buf, lineterminator="\n")
    cols = ["trial", *keys, "objective", "score", "feasible", "interventions_excess",
            "margin_shortfall", "false_rotation_excess"]
    out.writerow(cols)
    for h in history:
        out.writerow([h["trial"], *[h[k] for k in keys], "" if h["objective"] is None else
                      repr(h["objective"]), score, h["feasible"], *h["constraints"]])
    write_atomic(path, buf.getvalue())


def _text(spec, best, table, base):
    score = spec.objective.score
    lines = [f"{spec.name}: {spec.trials} trials; objective.score: {score} = "
             f"{SCORES[score]}",
             "best feasible " + ("none" if best is None else f"trial {best['trial']}, {score} "
                                 f"{best['objective']:.4g} (base "
                                 f"{base if base is None else round(base, 4)})")]
    if table:
        lines.append(f"{'profile':20s} {'base':>10s} {'tuned':>10s}   ({score}; * = "
                     "limiter, margin or false-rotation bound violated)")
        for t in table:
            cells = [(f"{t[k]:.4g}" if t.get(k) is not None else "failed")
                     + ("" if t.get(f"{k} ok") else "*") for k in ("base", "tuned")]
            lines.append(f"{t['profile']:20s} {cells[0]:>10s} {cells[1]:>10s}")
    return "\n".join(lines)


def run_tune(path, out_dir=None, *, scheduler=None, workers=None, progress=True):
    """Run a tune file; returns ``(report, out_dir)`` (report: best, history, table, text)."""
    spec = load_tune(path)
    study = Study(spec, path)
    out = Path(out_dir or (study.folder / spec.output if spec.output else
                           Path("out") / "tune" / spec.name))
    out.mkdir(parents=True, exist_ok=True)
    executor = make_executor(scheduler or spec.executor.scheduler,
                             workers or spec.executor.workers)
    t0 = time.perf_counter()
    try:
        history = _search(spec, study, executor, progress)
        best = _best(history)
        table, base_err = [], None
        if best is not None:
            write_atomic(out / "best_params.yaml", _params_yaml(spec, study, best))
            tuned = {p: best[p] for p in spec.params}
            base = {p: v for p, v in _base_values(study, spec.params).items() if v is not None}
            both = Study(spec, path)
            if spec.check:
                both.profiles = both.profiles + Study(spec, path, profiles=spec.check).profiles
            rows = _run_on(spec, both, [base, tuned], executor, progress, f"{spec.name} check")
            table = compare_table(rows, ["base", "tuned"])
            base_err = score([r for r in rows if r["case"] == 0 and r["profile"] in
                              [n for n, _ in study.profiles]], spec.objective.model_dump())[
                                  "objective"]
    finally:
        executor.close()
    _write_history(out / "history.csv", history, list(spec.params), spec.objective.score)
    save_tune_progress(out / "tune_progress.png", history, spec.name, spec.objective.label)
    report = {"name": spec.name, "objective": spec.objective.model_dump(),
              "objective_label": spec.objective.label,
              "best": best, "table": table, "base_objective": base_err,
              "trials": len(history), "executor": executor.label,
              "wall_s": time.perf_counter() - t0, "tuned_on": [n for n, _ in study.profiles],
              "checked_on": [n for n, _ in Study(spec, path, profiles=spec.check).profiles]
              if spec.check else []}
    report["text"] = _text(spec, best, table, base_err)
    write_atomic(out / "summary.json", json.dumps({k: v for k, v in report.items()},
                                                  indent=2, default=str) + "\n")
    return report, out

