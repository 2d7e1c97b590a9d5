"""Each washout's batch form, named in its registry entry beside the washout: the optimal
(LQ) washout's batch equals its per-case loop runs (the adaptive one's:
``tests/test_adaptive_batch.py``); a washout without one (the MPC) runs per case and says why
(the sweep's fallback column and summary); an entry must give one or the other."""

import numpy as np
import pytest

from cueing.motion.batch import BatchLoop
from cueing.runs.batch import simulate_many
from cueing.runs.config import config_from_dict
from cueing.runs.simulate import prepare
from cueing.washout import ClassicalWashout
from cueing.washout.registry import WASHOUTS, WashoutEntry, batch_reason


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


@pytest.mark.parametrize("feedback", [True, False])
def test_the_optimal_batch_equals_per_case_runs(feedback):
    cfgs = _optimal_configs()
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
