"""The servo-rate stage (issue 21, item 5): its closed forms against the servo model, no
overshoot on steps, the identity below the bound, the batch twin, the config key."""

from __future__ import annotations

import numpy as np
import pytest

from cueing.constants import SERVO_SPEC
from cueing.errors import ConfigError
from cueing.motion import MotionBase, ServoParams, ServoRate
from cueing.motion.batch import BatchLoop
from cueing.motion.batch_blocks import BatchServoRate
from cueing.motion.servo_rate import servo_rate_bounds
from cueing.platform import Platform
from cueing.runs.config import config_from_dict
from cueing.runs.simulate import prepare, simulate
from cueing.washout.mpc_servo import servo_error_coefficients

DT = 0.01
Z = 2                                         # the heave axis of POSE_AXES


@pytest.fixture(scope="module")
def langley():
    return Platform.langley()


@pytest.fixture(scope="module")
def servo(langley):
    return ServoParams.for_platform(langley)


def test_bounds_are_the_spec_over_the_delay_and_c2_over_c1(servo):
    V, T = servo_rate_bounds(servo, 0.9)
    c1, c2, _ = servo_error_coefficients(servo)
    assert c1 == pytest.approx(-servo.delay, rel=1e-12)
    np.testing.assert_allclose(V, 0.9 * np.repeat(SERVO_SPEC, 3) / servo.delay, rtol=1e-12)
    assert T == pytest.approx(c2 / c1, rel=1e-12) and T == pytest.approx(0.07666, abs=1e-5)
    ideal = ServoParams(delay=0.0)                   # c1 = 0: no bound, the identity
    assert np.isinf(servo_rate_bounds(ideal, 0.9)[0]).all()


def test_a_heave_ramp_is_commanded_at_the_bound_with_the_servo_error_c1_times_it(langley, servo):
    """1 m/s requested: the rate approaches V as ``V (1 - (g / (1 + g))^k)`` (the bound (1)
    held every frame, ``g = T / dt``) and then is V; through ``MotionBase`` (the heave ramp
    on every leg alike) the steady error, actual minus the command due, is ``c1 V``."""
    V, T = servo_rate_bounds(servo, 0.9)
    stage = ServoRate(DT, V, T)
    n = 250                                               # 1.3 m of stroke
    req = np.zeros((n, 6))
    req[:, Z] = 1.0 * DT * np.arange(1, n + 1)
    out = np.array([stage.step(r) for r in req])
    rate = np.diff(np.vstack([np.zeros(6), out]), axis=0)[:, Z] / DT
    g = T / DT
    want = V[Z] * (1.0 - (g / (1.0 + g)) ** np.arange(1, n + 1))
    np.testing.assert_allclose(rate, want, rtol=0, atol=1e-12)
    assert abs(rate[-1] - V[Z]) < 1e-12
    assert len(stage.interventions) == n                  # every frame at the bound
    np.testing.assert_array_equal(out[:, [0, 1, 3, 4, 5]], 0.0)
    cmd = 2.65 + out[:, Z][:, None] * np.ones(6)          # inside the stroke [2.62, 4.14]
    act = MotionBase(langley, DT, servo).run(cmd)         # act[k]: after the command of k
    err = (act - cmd)[-50:]
    c1 = servo_error_coefficients(servo)[0]
    np.testing.assert_allclose(err, c1 * V[Z], rtol=0, atol=1e-12)
    assert abs(c1 * V[Z]) == pytest.approx(0.9 * SERVO_SPEC[0], rel=1e-12)


def test_below_the_bound_the_stage_is_the_identity_bit_for_bit(servo):
    rng = np.random.default_rng(21)
    V, T = servo_rate_bounds(servo, 0.9)
    stage = ServoRate(DT, V, T).reset(np.zeros(6))
    t = np.arange(2000) * DT
    om = 2 * np.pi * rng.uniform(0.2, 2.0, 6)             # from rest: |v + T a| <= V / 2
    amp = rng.uniform(0.2, 0.5, 6) * V / (om * np.hypot(1.0, om * T))
    req = amp * (1.0 - np.cos(om * t[:, None]))
    out = np.array([stage.step(r) for r in req])
    np.testing.assert_array_equal(out, req)
    assert not stage.interventions


def test_a_step_is_approached_monotonically_never_past_it(servo):
    """Seeded random steps (held for random times, each axis its own): every frame the
    command moves towards the held request or stays, and never passes it."""
    rng = np.random.default_rng(7)
    V, T = servo_rate_bounds(servo, 0.9)
    stage = ServoRate(DT, V, T)
    target, x_prev, moved = np.zeros(6), np.zeros(6), 0
    for k in range(3000):
        change = rng.random(6) < 0.01
        target = np.where(change, rng.normal(0, 0.3, 6) * np.repeat([1.0, 0.3], 3), target)
        x = stage.step(target.copy(), k * DT)
        before, after = target - x_prev, target - x
        assert (before * after >= 0).all()                 # never past the request
        assert (np.abs(after) <= np.abs(before)).all()     # never away from it
        assert (np.abs(x - x_prev) <= V * DT * (1 + 1e-12)).all()
        moved += int((x != x_prev).any())
        x_prev = x
    assert moved > 100 and stage.interventions


def test_the_batched_stage_equals_the_per_case_stages(servo):
    rng = np.random.default_rng(3)
    fractions = (0.9, 0.5, None, 0.9)
    cases = [ServoRate.for_servo(DT, servo, f) for f in fractions]
    alone = [ServoRate.for_servo(DT, servo, f) for f in fractions]
    start = rng.normal(0, 0.05, (4, 6))
    for c, a, p in zip(cases, alone, start):
        for s in (c, a):
            if s is not None:
                s.reset(p)
    batch = BatchServoRate(cases, start)
    req = start.copy()
    for k in range(1500):
        req = req + rng.normal(0, 0.01, (4, 6)) * (rng.random((4, 1)) < 0.3)
        out = batch.step(req.copy(), k * DT)
        for b, s in enumerate(alone):
            want = req[b] if s is None else s.step(req[b].copy(), k * DT)
            np.testing.assert_array_equal(out[b], want)
    for c, a in zip(cases, alone):
        if a is not None:
            assert c.interventions == a.interventions and a.interventions


def _doublets(fraction):
    return config_from_dict({
        "duration": 6.0, "aircraft": {"profile": "pitch_doublet"},
        "limiter": {"servo_spec_fraction": fraction}})


def test_the_batched_loop_equals_the_per_case_loops_where_the_stage_acts():
    cfgs = [_doublets(f) for f in (0.9, 0.3, 0.0, None)]
    alone = []
    for c in cfgs:
        _, _, (t, f, w), loop, _ = prepare(c)
        alone.append((loop.run(t, f, w), loop.servo_rate))
    preps = [prepare(c) for c in cfgs]
    t = preps[0][2][0]
    records = BatchLoop([p[3] for p in preps]).run(
        t, np.stack([p[2][1] for p in preps]), np.stack([p[2][2] for p in preps]))
    assert alone[2][1] is None and alone[3][1] is None
    assert alone[0][1].interventions and len(alone[1][1].interventions) > \
        len(alone[0][1].interventions)
    for (rec, stage), brec, p in zip(alone, records, preps):
        assert brec.completed == rec.completed == t.size
        np.testing.assert_allclose(brec.table, rec.table, rtol=0, atol=1e-12)
        if stage is not None:                 # the batched washout's request: to rounding
            got, want = p[3].servo_rate.interventions, stage.interventions
            assert [(x.t, x.axis) for x in got] == [(x.t, x.axis) for x in want]
            np.testing.assert_allclose([(x.requested, x.limited) for x in got],
                                       [(x.requested, x.limited) for x in want],
                                       rtol=0, atol=1e-12)


def test_the_run_summary_counts_the_interventions_and_the_spec_holds():
    on, off = simulate(_doublets(0.9)), simulate(_doublets(0.0))
    s = on.limiter["servo_rate"]
    assert s["count"] > 0 and s["count"] == sum(s["by_axis"].values())
    assert s["bound"][Z] == pytest.approx(0.9 * SERVO_SPEC[0] / 0.005, rel=1e-12)
    assert "servo_rate" not in off.limiter
    assert on.servo["pose_error_max"][Z] < off.servo["pose_error_max"][Z]
    assert on.servo["pose_error_max"][Z] <= SERVO_SPEC[0]


@pytest.mark.parametrize("value", [-0.1, 1.5, "a lot"])
def test_a_bad_fraction_is_a_config_error_naming_the_key(value):
    with pytest.raises(ConfigError, match="servo_spec_fraction") as info:
        config_from_dict({"limiter": {"servo_spec_fraction": value}})
    assert "expected" in str(info.value)
