"""Each washout's batch form, named in its registry entry beside the washout: the optimal
(LQ) and the adaptive washouts' batches equal their per-case loop runs (1e-12; for the
adaptive one several profiles, parameters drawn per case in one batch, feedback on and off,
and turbulence cases whose gains hit their floors and ceilings and whose tilts saturate: the
nonlinear branches); a failing adaptive case is parked; a sweep of the adaptive washout runs
batched with no per-case reason; a washout without a batch form (the MPC) runs per case and
says why (the sweep's fallback column and summary); an entry must give one or the other."""

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from cueing.cli import main
from cueing.motion.batch import BatchLoop
from cueing.runs.batch import simulate_many
from cueing.runs.config import config_from_dict
from cueing.runs.simulate import prepare
from cueing.sweeps.sweep import run_sweep
from cueing.washout import ClassicalWashout
from cueing.washout.adaptive import AdaptiveWashout
from cueing.washout.adaptive_batch import AdaptiveBatch
from cueing.washout.registry import WASHOUTS, WashoutEntry, batch_reason

ROOT = Path(__file__).resolve().parents[1]


def _optimal_configs(seed=5):
    """Optimal cases that differ in gains, limits, the otolith model (26 or 29 states:
    padded), the servo and the flight (a takeoff, an engine failure: every axis moves), one
    with limiter interventions (a large surge gain)."""
    rng = np.random.default_rng(seed)
    out = []
    for i in range(4):
        params = {"surge_pitch": {"gain": 2.5 if i == 3 else float(rng.uniform(0.5, 1.0)),
                                  "limit": float(rng.uniform(1.0, 3.0))},
                  "sway_roll": {"rate_gain": float(rng.uniform(0.5, 1.0))},
                  "otolith": ["chalmers", "ormsby"][i % 2]}
        out.append(config_from_dict({
            "duration": 6.0, "aircraft": {"profile": ["engine_failure", "takeoff"][i % 2]},
            "washout": {"type": "optimal", "params": params},
            "servo": {"natural_frequency_hz": float(rng.uniform(4, 10))}}))
    return out


def _per_case_and_batch(cfgs, feedback):
    """Each case run alone (its record and its limiter interventions), and the cases
    prepared again for one batch: ``(alone, preps, t, F, W)``."""
    alone, preps = [], []
    for c in cfgs:
        _, _, (t, f, w), loop, _ = prepare(c)
        loop.feedback = feedback
        alone.append((loop.run(t, f, w), len(loop.limiter.interventions)))
        preps.append(prepare(c))
        preps[-1][3].feedback = feedback
    t = preps[0][2][0]
    F = np.stack([p[2][1] for p in preps])
    W = np.stack([p[2][2] for p in preps])
    return alone, preps, t, F, W


@pytest.mark.parametrize("feedback", [True, False])
def test_the_optimal_batch_equals_per_case_runs(feedback):
    alone, preps, t, F, W = _per_case_and_batch(_optimal_configs(), feedback)
    batch = BatchLoop([p[3] for p in preps])
    records = batch.run(t, F, W)
    assert type(batch.washout).__name__ == "OptimalBatch"
    assert sum(n for _, n in alone) > 0                  # the limiter acted somewhere
    for (rec, n), brec, p in zip(alone, records, preps):
        assert brec.completed == rec.completed == t.size and brec.error is None
        assert brec.slices == rec.slices and "tilt_rate" in brec
        np.testing.assert_allclose(brec.table, rec.table, rtol=0, atol=1e-12)
        assert len(p[3].limiter.interventions) == n


def test_simulate_many_batches_optimal_cases():
    outcomes = simulate_many(_optimal_configs()[:2])
    assert all(o.batched and o.result is not None and o.fallback == "" for o in outcomes)


def test_a_washout_without_a_batch_form_runs_per_case_and_says_why():
    cfgs = [config_from_dict({"duration": 0.5, "washout": {"type": "mpc"}}) for _ in range(2)]
    outcomes = simulate_many(cfgs)
    assert not any(o.batched for o in outcomes)
    assert all(o.fallback == "the mpc washout runs per case: " + WASHOUTS["mpc"].per_case
               for o in outcomes)
    assert "nonlinear program" in batch_reason([prepare(config_from_dict(
        {"duration": 0.1, "washout": {"type": "mpc"}}))[3].washout] * 2)


def test_every_entry_has_a_batch_form_beside_it_or_says_why_not():
    """One registry: the batch form is in the entry, defined in the washout's own family
    of modules (``classical_batch.py`` beside ``classical.py``); no entry without both."""
    for name, entry in WASHOUTS.items():
        if entry.batch is None:
            assert len(entry.per_case) > 20, name
            continue
        assert entry.batch.__module__.startswith(entry.cls.__module__ + "_"), (
            name, entry.batch.__module__)
        assert entry.batch.signals == entry.cls.signals, name
    assert {n for n, e in WASHOUTS.items() if e.batch} == {"classical", "optimal", "adaptive"}
    assert [n for n, e in WASHOUTS.items() if e.batch is None] == ["mpc"]
    with pytest.raises(TypeError, match=r"give a batch form or, without one, per_case"):
        WashoutEntry(ClassicalWashout, object)          # the test of the test: neither
    with pytest.raises(TypeError, match=r"give a batch form or, without one, per_case"):
        WashoutEntry(ClassicalWashout, object, batch=object, per_case="both")


# the adaptive washout's batch form (cueing/washout/adaptive_batch.py)
DURATION = 8.0
_GAIN_ORDER = (("surge", "p"), ("sway", "p"), ("heave", "p"), ("pitch", "q"), ("roll", "q"),
               ("yaw", "q"), ("pitch", "k"), ("roll", "k"))


def _tight(recovery):
    """Narrow gain ranges, fast adaptation and a small largest tilt: in turbulence the
    projection holds gains on their floors and ceilings and the tilt saturates."""
    def gain(initial, low, high, rate):
        return {"initial": initial, "low": low, "high": high, "rate": rate}
    tilt = {"k": gain(0.05, 0.045, 0.055, 0.05), "q": gain(0.8, 0.7, 0.9, 20.0),
            "tilt_max_angle": 0.03}
    return {"recovery": recovery, "surge": {"p": gain(0.8, 0.7, 0.9, 50.0)},
            "sway": {"p": gain(0.8, 0.7, 0.9, 50.0)}, "heave": {"p": gain(0.8, 0.7, 0.85, 50.0)},
            "pitch": tilt, "roll": tilt, "yaw": {"q": gain(0.8, 0.7, 0.9, 20.0)}}


def _drawn(rng):
    """Parameters drawn per case: filters, weights, adaptation rates, recovery."""
    u = lambda lo, hi: float(rng.uniform(lo, hi))                          # noqa: E731
    return {"recovery": u(0.0, 0.1),
            "surge": {"d": u(1.5, 3.5), "e": u(1.0, 2.5), "W_x": u(1.0, 5.0),
                      "p": {"rate": u(5.0, 30.0)}},
            "sway": {"d": u(1.5, 3.5), "W_v": u(0.5, 2.0)},
            "heave": {"e": u(2.0, 6.0), "p": {"rate": u(5.0, 30.0)}},
            "pitch": {"c": u(0.3, 0.8), "W_theta": u(5.0, 20.0),
                      "k": {"rate": u(0.001, 0.01)}, "tilt_rate_limit": u(0.03, 0.08)},
            "roll": {"c": u(0.3, 0.8), "q": {"rate": u(0.5, 3.0)}},
            "yaw": {"c": u(0.1, 0.5), "W_a": u(0.2, 1.0)}}


def _configs(seed=11):
    """Seven cases of one batch: five profiles with drawn parameters, and two turbulence
    cases with :func:`_tight` gains (recovery 0, the original algorithm, and 0.5)."""
    rng = np.random.default_rng(seed)
    flights = [{"profile": p} for p in ("takeoff", "landing", "turn", "engine_failure",
                                        "pitch_doublet")]
    params = [_drawn(rng) for _ in flights]
    turbulence = {"profile": "turbulence", "params": {"sigma_w": 4.0, "duration": 10.0,
                                                      "seed": 3}}
    flights += [turbulence, turbulence]
    params += [_tight(0.0), _tight(0.5)]
    return [config_from_dict({"duration": DURATION, "aircraft": a,
                              "washout": {"type": "adaptive", "params": p},
                              "servo": {"natural_frequency_hz": float(rng.uniform(4, 10))}})
            for a, p in zip(flights, params)]


def _branches(cfg):
    """How often the per-case washout, stepped open-loop over the case's cues (it does not
    use the feedback, so these are its frames in the loop too), took each nonlinear
    branch: gains on a floor, on a ceiling, the tilt rate limited, the tilt at its largest
    angle."""
    _, _, (t, f, w), loop, _ = prepare(cfg)
    wo = AdaptiveWashout(loop.washout.dt, loop.washout.params)
    wo.reset(f[0], w[0])
    p = wo.params
    specs = [getattr(getattr(p, ch), g) for ch, g in _GAIN_ORDER]
    tilts = [wo.channels["surge_pitch"], wo.channels["sway_roll"]]
    count = dict.fromkeys(("floor", "ceiling", "rate_limited", "largest_tilt"), 0)
    for fk, wk in zip(f, w):
        wo.step(fk, wk)
        count["floor"] += sum(g == s.low for g, s in zip(wo.gains, specs))
        count["ceiling"] += sum(g == s.high for g, s in zip(wo.gains, specs))
        count["rate_limited"] += sum(abs(ch._tilt_r) == ch.rot.tilt_rate_limit for ch in tilts)
        count["largest_tilt"] += sum(abs(ch.th_k) == ch.rot.tilt_max_angle for ch in tilts)
    return count


@pytest.mark.parametrize("feedback", [True, False])
def test_the_adaptive_batch_equals_per_case_runs(feedback):
    cfgs = _configs()
    alone, preps, t, F, W = _per_case_and_batch(cfgs, feedback)
    batch = BatchLoop([p[3] for p in preps])
    records = batch.run(t, F, W)
    assert type(batch.washout) is AdaptiveBatch
    for (rec, n), brec, p in zip(alone, records, preps):
        assert brec.completed == rec.completed == t.size and brec.error is None
        assert brec.slices == rec.slices and "gain" in brec and "tilt_rate" in brec
        np.testing.assert_allclose(brec.table, rec.table, rtol=0, atol=1e-12)
        assert len(p[3].limiter.interventions) == n
    gains = [rec["gain"] for rec, _ in alone]
    assert all(np.ptp(g, axis=0).max() > 1e-3 for g in gains)    # every case adapted


def test_the_turbulence_cases_exercise_every_nonlinear_branch():
    """The oracle above is only as good as the branches its cases reach: the two tight
    turbulence cases hold gains on floors and ceilings for many frames, limit the tilt
    rate and reach the largest tilt; with recovery 0 a held gain sits on its bound exactly."""
    cfgs = _configs()
    for cfg, recovery in zip(cfgs[-2:], (0.0, 0.5)):
        assert prepare(cfg)[3].washout.params.recovery == recovery
        count = _branches(cfg)
        assert count["rate_limited"] > 0 and count["largest_tilt"] > 0, count
        if recovery == 0.0:
            assert count["floor"] > 100 and count["ceiling"] > 100, count


def test_a_failing_case_is_parked_and_the_others_equal_their_runs():
    cfgs = _configs()[:3]
    alone, preps, t, F, W = _per_case_and_batch(cfgs, True)
    F[1, 60:, 2] = np.nan                               # case 1: cues go bad at frame 60
    records = BatchLoop([p[3] for p in preps]).run(t, F, W)
    assert records[1].completed == 60 and "non-finite" in str(records[1].error)
    assert np.isfinite(records[1].table[:60]).all()
    for i in (0, 2):
        np.testing.assert_allclose(records[i].table, alone[i][0].table, rtol=0, atol=1e-12)


def test_adaptive_cases_batch_in_simulate_many_and_in_a_sweep(tmp_path):
    assert WASHOUTS["adaptive"].batch is AdaptiveBatch and WASHOUTS["adaptive"].per_case == ""
    outcomes = simulate_many(_configs()[:2])
    assert all(o.batched and o.result is not None and o.fallback == "" for o in outcomes)
    sweep = {"name": "adaptive", "base": str(ROOT / "configs" / "runs" / "takeoff_adaptive.yaml"),
             "profiles": {"takeoff": {"aircraft": {"profile": "takeoff"}, "duration": 2.0},
                          "turn": {"aircraft": {"profile": "turn"}, "duration": 2.0}},
             "vary": {"washout.params.surge.d": [2.0, 3.0]}, "samples": 1, "seed": 1,
             "executor": {"workers": 1, "batch_size": 4}}
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(sweep))
    summary, rows, out = run_sweep(path, tmp_path / "out", progress=False)
    assert summary["runs"] == 4 and summary["failed_runs"] == 0
    assert summary["batched_runs"] == 4 and summary["per_case_runs"] == {}
    assert json.loads((out / "summary.json").read_text())["per_case_runs"] == {}
    assert all(r["batched"] and r["fallback"] == "" for r in rows)
    mpc = prepare(config_from_dict({"duration": 0.1, "washout": {"type": "mpc"}}))[3].washout
    assert "nonlinear program" in batch_reason([mpc, mpc])        # the MPC alone per case


def test_bench_sweep_measures_adaptive_cases(capsys):
    assert main(["bench", "sweep", "--washout", "adaptive", "--cases", "3", "--batch", "3",
                 "--serial", "1", "--seconds", "1", "--json"]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert out[0].startswith("Batched Figure 6 loop: 3 adaptive-washout cases x 60 frames")
    last = json.loads(out[-1])
    assert last["washout"] == "adaptive" and last["cases"] == 3 and last["speedup_vs_serial"] > 0
