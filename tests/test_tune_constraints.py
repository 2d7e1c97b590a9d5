"""The false-rotation bound of a sweep's or a tuning's objective (``max_false_rotation``)
and the tune file's key paths into a nested washout model (the optimal LQ washout's).

The false rotational-cue frames of a row are checked against a count made here from the
run's recorded cues: the canal model's perceived rates of the aircraft and the simulator,
and the perception thresholds written out (Benson et al. 1989: 2.04, 2.07, 1.5 deg/s), a
frame counted per axis where the simulator's perceived rate is above the threshold opposite
to the aircraft's, and again where it is above it while the aircraft's is below it."""

import csv
from pathlib import Path

import numpy as np
import pytest
import yaml

from cueing.bench.washout_table import TUNED, WASHOUT_SETS, _params
from cueing.constants import G
from cueing.errors import ConfigError
from cueing.perception import VestibularModel
from cueing.runs import simulate
from cueing.runs.config import config_from_dict
from cueing.sweeps.cases import feasible
from cueing.sweeps.study_file import load_tune
from cueing.sweeps.sweep import run_sweep
from cueing.sweeps.tune import run_tune, score

ROOT = Path(__file__).resolve().parents[1]
PROFILE = {"aircraft": {"profile": "takeoff"}, "duration": 6.0}
SWEEP = {"name": "false_rotation", "base": str(ROOT / "configs" / "runs" / "default.yaml"),
         "profiles": {"takeoff": PROFILE}, "vary": {"washout.params.surge.gain": [1.0]},
         "executor": {"workers": 1, "batch_size": 1}}
CANAL_THRESHOLDS = np.radians([2.04, 2.07, 1.5])


def _write(tmp_path, data, name):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def _independent_false_rotation_frames():
    cfg = yaml.safe_load((ROOT / "configs" / "runs" / "default.yaml").read_text())
    cfg.update(PROFILE)
    cfg["washout"].setdefault("params", {}).setdefault("surge", {})["gain"] = 1.0
    res = simulate(config_from_dict(cfg, base_dir=ROOT / "configs" / "runs"))
    ac, sim = res.signals["ac"], res.signals["sim"]
    model, rest = VestibularModel(res.metrics.dt), np.array([0.0, 0.0, -G])
    a = model.perceive(ac[:, :3] - rest, ac[:, 3:]).w
    s = model.perceive(sim[:, :3] - rest, sim[:, 3:]).w
    above = np.abs(s) > CANAL_THRESHOLDS
    opposite = above & (s * a < 0.0)
    spurious = above & (np.abs(a) <= CANAL_THRESHOLDS)
    return int(opposite.sum() + spurious.sum())


def test_false_rotation_frames_are_counted_and_bound_the_feasible_set(tmp_path):
    run_sweep(_write(tmp_path, SWEEP, "sweep.yaml"), tmp_path / "out", progress=False)
    with open(tmp_path / "out" / "results.csv") as fh:
        row = next(csv.DictReader(fh))
    frames = int(row["false_rotation_frames"])
    assert frames == _independent_false_rotation_frames()
    assert frames > 0                                 # the case exercises the bound
    base = {"max_interventions": 10**6, "min_stroke_margin": 0.0}
    metrics = {"false_rotation_frames": frames, "interventions": 0, "min_stroke_margin": 0.1,
               "objective": 1.0, "error": ""}
    assert feasible(metrics, {**base, "max_false_rotation": None})          # no bound
    assert feasible(metrics, {**base, "max_false_rotation": frames})
    assert not feasible(metrics, {**base, "max_false_rotation": frames - 1})
    s = score([metrics], {**base, "max_false_rotation": frames - 1})
    assert s["constraints"][2] == 1.0 and not s["feasible"]
    assert score([metrics], {**base, "max_false_rotation": None})["constraints"][2] == 0.0


def _tune(tmp_path, params, **extra):
    data = {"name": "lq", "base": str(ROOT / "configs" / "runs" / "turn_optimal.yaml"),
            "profiles": {"turn": {"aircraft": {"profile": "turn"}, "duration": 2.0}},
            "params": params, "trials": 2, "batch": 2, "executor": {"workers": 1}, **extra}
    return _write(tmp_path, data, "tune.yaml")


def test_a_negative_false_rotation_bound_is_refused(tmp_path):
    path = _tune(tmp_path, {"washout.params.surge_pitch.r_w": {"log_uniform": [100, 1e4]}},
                 objective={"max_false_rotation": -1})
    with pytest.raises(ConfigError) as err:
        load_tune(path)
    assert err.value.key == "objective.max_false_rotation" and "-1" in str(err.value)


@pytest.mark.parametrize("key, text", [
    ("washout.params.surge_pitch.w_zz", "unknown key 'w_zz'; allowed keys: b_f, b_w, gain, "
     "limit, r_a, r_w, rate_gain, rate_limit, w_f, w_int, w_tilt, w_v, w_w, w_x"),
    ("washout.params.zz", "allowed keys: canal, heave, limiter_knee, otolith, surge_pitch, "
     "sway_roll, yaw"),
    ("washout.params.surge_pitch", "names a section (keys gain, limit"),
])
def test_a_tune_key_path_into_the_lq_weights_is_checked(tmp_path, key, text):
    pytest.importorskip("optuna")
    path = _tune(tmp_path, {key: {"uniform": [0.1, 0.4]}})
    with pytest.raises(ConfigError) as err:
        run_tune(path, tmp_path / "out", workers=1, progress=False)
    assert err.value.key == f"params.{key}" and text in str(err.value)
    assert str(path) in str(err.value)


def test_a_tune_of_lq_weights_changes_the_runs(tmp_path):
    """Each tuned LQ key reaches the run: two values, two scores (a key that did nothing
    would give one)."""
    pytest.importorskip("optuna")
    path = _tune(tmp_path, {"washout.params.surge_pitch.r_w": {"choice": [100.0, 10000.0]}},
                 start_from_base=False, sampler="random", trials=6)
    report, out = run_tune(path, tmp_path / "out", workers=1, progress=False)
    with open(out / "history.csv") as fh:
        hist = list(csv.DictReader(fh))
    by_value = {float(h["washout.params.surge_pitch.r_w"]): float(h["objective"])
                for h in hist}
    assert len(by_value) == 2 and by_value[100.0] != by_value[10000.0]


def test_the_tuned_lq_set_is_a_valid_washout_section_the_table_runs():
    tuned = yaml.safe_load(TUNED["optimal"].read_text())
    cfg = config_from_dict({"washout": tuned["washout"]})
    assert cfg.washout.type == "optimal" and WASHOUT_SETS["optimal_tuned"] == ("optimal", "tuned")
    assert _params("optimal", "tuned") == cfg.washout_params
    assert cfg.washout_params != config_from_dict({"washout": {"type": "optimal"}}).washout_params
