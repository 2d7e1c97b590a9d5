"""Sweeps: the sweep file's errors, the cases, one table whatever the executor (local or
a Dask LocalCluster), resume, failing runs recorded; the tuning on a tiny search."""

import csv
import json
from pathlib import Path

import pytest
import yaml

from cueing.cli import main
from cueing.errors import ConfigError
from cueing.sweeps.sweep import run_sweep
from cueing.sweeps.cases import Study, expand_cases, pareto_front
from cueing.sweeps.study_file import SweepFile, load_sweep
from cueing.configtypes import validate_model
from cueing.runs.config import config_from_dict

ROOT = Path(__file__).resolve().parents[1]

TINY = {
    "name": "tiny",
    "base": str(ROOT / "configs" / "runs" / "default.yaml"),
    "profiles": {"takeoff": {"aircraft": {"profile": "takeoff"}, "duration": 3.0},
                 "turn": {"aircraft": {"profile": "turn"}, "duration": 3.0}},
    "vary": {"washout.params.surge.wn": [0.5, 1.0],
             "washout.params.tilt.rate_limit": {"uniform": [0.03, 0.06]}},
    "samples": 2, "seed": 4,
    "executor": {"workers": 1, "batch_size": 3},
}


def _write(tmp_path, data, name="sweep.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def _table(out):
    with open(Path(out) / "results.csv") as fh:
        return list(csv.DictReader(fh))


def test_cases_grid_times_seeded_samples():
    spec = validate_model(SweepFile, TINY)
    cases = expand_cases(spec.vary, spec.samples, spec.seed)
    assert [c["washout.params.surge.wn"] for c in cases] == [0.5, 0.5, 1.0, 1.0]
    draws = [c["washout.params.tilt.rate_limit"] for c in cases]
    assert len(set(draws)) == 4 and all(0.03 <= d <= 0.06 for d in draws)
    assert expand_cases(spec.vary, spec.samples, spec.seed) == cases
    assert expand_cases(spec.vary, spec.samples, spec.seed + 1) != cases


@pytest.mark.parametrize("change, key, text", [
    ({"vary": {"washout.params.surge.wn": {"uniform": [2, 1]}}}, "vary.washout.params.surge.wn",
     "lo < hi"),
    ({"vary": {"washout.params.surge.wn": {"grid": [1]}}}, "vary.washout.params.surge.wn.grid",
     "unknown key"),
    ({"samples": 0}, "samples", "whole number"),
])
def test_sweep_file_errors_name_the_key(tmp_path, change, key, text):
    path = _write(tmp_path, {**TINY, **change})
    with pytest.raises(ConfigError) as err:
        load_sweep(path)
    assert err.value.key == key and text in str(err.value) and str(path) in str(err.value)


@pytest.mark.parametrize("vary, key", [
    ({"washout.params.surge.wn": [0.5, 500.0]}, "vary.washout.params.surge.wn"),
    ({"washout.params.surge.wm": [0.5]}, "vary.washout.params.surge.wm"),
    ({"servo.damping": [-1.0]}, "vary.servo.damping"),
])
def test_a_bad_case_is_a_config_error_naming_the_sweep_key(tmp_path, vary, key):
    path = _write(tmp_path, {**TINY, "vary": vary})
    with pytest.raises(ConfigError) as err:
        run_sweep(path, tmp_path / "out", progress=False)
    assert err.value.key == key and str(path) in str(err.value)


def test_local_and_dask_tables_are_equal_and_resume_skips_done_tasks(tmp_path):
    distributed = pytest.importorskip("distributed")
    path = _write(tmp_path, TINY)
    summary, rows, out = run_sweep(path, tmp_path / "local", progress=False)
    assert summary["runs"] == 8 and summary["failed_runs"] == 0
    assert summary["batched_runs"] == 8 and summary["per_case_runs"] == {}
    local = (out / "results.csv").read_text()
    with distributed.LocalCluster(n_workers=2, processes=False, threads_per_worker=1,
                                  dashboard_address=None) as cluster:
        s2, _, out2 = run_sweep(path, tmp_path / "dask", scheduler=cluster.scheduler_address,
                                progress=False)
    assert s2["executor"].startswith("dask")
    assert (out2 / "results.csv").read_text() == local
    # resume: a kept task is not run again (a marked value in it survives), a lost one is
    tasks = sorted((out / "tasks").glob("task_*.json"))
    kept = json.loads(tasks[0].read_text())
    kept["rows"][0]["frames"] = 12345
    tasks[0].write_text(json.dumps(kept))
    tasks[1].unlink()
    run_sweep(path, out, progress=False)
    again = _table(out)
    first = next(r for r in again if (int(r["case"]), r["profile"]) == (
        kept["rows"][0]["case"], kept["rows"][0]["profile"]))
    assert first["frames"] == "12345"
    assert tasks[1].exists()
    assert [r["perceived_error"] for r in again] == [r["perceived_error"] for r in
                                                     csv.DictReader(local.splitlines())]


def test_a_failing_run_is_recorded_and_the_sweep_goes_on(tmp_path):
    data = {**TINY, "samples": 1, "vary": {"washout.params.surge.wn": [0.5, 1.0]},
            "profiles": {**TINY["profiles"],
                         "missing": {"aircraft": {"replay": {"path": "nowhere.csv"}}}}}
    summary, rows, out = run_sweep(_write(tmp_path, data), tmp_path / "out", progress=False)
    table = _table(out)
    bad = [r for r in table if r["profile"] == "missing"]
    good = [r for r in table if r["profile"] != "missing"]
    assert len(bad) == 2 and all("nowhere.csv" in r["error"] for r in bad)
    assert all(not r["error"] and float(r["perceived_error"]) > 0 for r in good)
    assert summary["failed_runs"] == 2 and (out / "pareto.png").stat().st_size > 0


def test_pareto_front():
    pts = [(0.5, 2.0), (0.4, 3.0), (0.6, 1.0), (0.7, 1.5), (0.5, 2.5)]
    assert pareto_front(pts) == [1, 0, 2]


def test_profiles_replace_the_base_source():
    spec = validate_model(SweepFile, {**TINY, "profiles": ["landing"]})
    study = Study(spec)
    cfg = config_from_dict(study.config({}, study.profiles[0][1]))
    assert cfg.aircraft.source == "profile" and cfg.aircraft.profile == "landing"


def test_cli_sweep_and_bench_sweep_json(tmp_path, capsys):
    path = _write(tmp_path, {**TINY, "samples": 1, "vary": {"washout.params.surge.wn": [0.8]}})
    assert main(["sweep", str(path), "--out", str(tmp_path / "o"), "--quiet"]) == 0
    assert "2 runs (1 cases x 2 profiles)" in capsys.readouterr().out
    assert main(["bench", "sweep", "--cases", "4", "--batch", "4", "--serial", "2",
                 "--seconds", "1", "--json"]) == 0
    last = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    for key in ("cases", "frames_per_case", "case_frames_per_s_batched",
                "case_frames_per_s_serial", "speedup_vs_serial"):
        assert key in last
    assert last["cases"] == 4 and last["frames_per_case"] == 60
    assert main(["bench", "sweep", "--washout", "mpc", "--cases", "4"]) == 2
    assert "bench sweep --washout: found 'mpc'; expected one of classical, adaptive" \
        in capsys.readouterr().err


def test_tune_finds_the_best_feasible_and_writes_usable_params(tmp_path):
    pytest.importorskip("optuna")
    from cueing.sweeps.tune import run_tune

    data = {"name": "t", "base": TINY["base"],
            "profiles": {"turn": {"aircraft": {"profile": "turn"}, "duration": 4.0}},
            "params": {"washout.params.roll.wn": {"log_uniform": [0.5, 3.0]},
                       "washout.params.tilt.rate_limit": {"uniform": [0.02, 0.06]}},
            "trials": 5, "batch": 3, "executor": {"workers": 1}}
    report, out = run_tune(_write(tmp_path, data, "tune.yaml"), tmp_path / "t", progress=False)
    hist = list(csv.DictReader(open(out / "history.csv")))
    assert len(hist) == 5
    feas = [float(h["objective"]) for h in hist if h["feasible"] == "True"]
    assert report["best"]["objective"] == min(feas)
    assert float(hist[0]["washout.params.roll.wn"]) == 1.0          # the SIMONA value first
    tuned = yaml.safe_load((out / "best_params.yaml").read_text())
    cfg = config_from_dict({"washout": tuned["washout"]})
    assert cfg.washout_params.roll.wn == pytest.approx(report["best"]["washout.params.roll.wn"])
    assert report["table"][0]["profile"] == "turn"
    assert report["table"][0]["tuned"] <= report["table"][0]["base"] + 1e-12


@pytest.mark.parametrize("path", sorted((ROOT / "configs" / "sweeps").glob("*.yaml"))
                         + [p for p in sorted((ROOT / "configs" / "tune").glob("*.yaml"))
                            if not p.stem.endswith("_best")])
def test_shipped_files_are_valid_in_every_case(path):
    from cueing.sweeps.study_file import load_tune

    spec = load_tune(path) if path.parent.name == "tune" else load_sweep(path)
    study = Study(spec, path)
    vary = spec.params if path.parent.name == "tune" else spec.vary
    for params in expand_cases(vary, getattr(spec, "samples", 3), spec.seed)[:50]:
        for name, overlay in study.profiles:
            study.check(params, name, overlay)


def test_tuned_parameters_are_a_valid_washout_section():
    tuned = yaml.safe_load((ROOT / "configs" / "tune" / "classical_langley_best.yaml").read_text())
    cfg = config_from_dict({"washout": tuned["washout"]})
    assert cfg.washout.type == "classical" and cfg.washout_params.surge.wn != 0.8
