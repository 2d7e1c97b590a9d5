"""The batched Figure 6 loop equals per-case runs (to 1e-12), and its parts the per-pose
kinematics; a case failing in a batch is recorded, the others go on."""

import numpy as np
import pytest

from cueing.motion.batch import BatchLoop, batch_reason
from cueing.motion.loop import command_pose
from cueing.platform import Platform
from cueing.platform import kinematics as kin
from cueing.platform.batch import converge_batch, leg_lengths_batch, newton_step_batch, \
    pivot_order
from cueing.platform.inverse import _max_steps
from cueing.runs.batch import simulate_many
from cueing.runs.config import config_from_dict
from cueing.runs.simulate import prepare, simulate


def _configs(seed=3):
    """Cases that differ in filter matrices (wb adds states), servo delay and bandwidth,
    sensor quantisation, and include limiter interventions (large surge gain)."""
    rng = np.random.default_rng(seed)
    out = []
    for i in range(5):
        params = {"surge": {"wn": float(rng.uniform(0.3, 1.5)),
                            "gain": 1.8 if i == 4 else float(rng.uniform(0.4, 1.0)),
                            "limit": 10.0},
                  "pitch": {"wb": [0.0, 0.3][i % 2]},
                  "tilt": {"rate_limit": float(rng.uniform(0.03, 0.08))}}
        out.append(config_from_dict({
            "duration": 7.0, "aircraft": {"profile": "takeoff"},
            "washout": {"params": params},
            "servo": {"natural_frequency_hz": float(rng.uniform(4, 10)),
                      "delay": [0.005, 0.02][i % 2]},
            "sensors": {"quantum": [0.0, 1e-5][i % 2]}}))
    return out


def test_batch_equals_per_case_runs():
    cfgs = _configs()
    alone = []
    for c in cfgs:
        _, _, (t, f, w), loop, _ = prepare(c)
        alone.append((loop.run(t, f, w), loop.limiter.interventions))
    preps = [prepare(c) for c in cfgs]
    t = preps[0][2][0]
    F = np.stack([p[2][1] for p in preps])
    W = np.stack([p[2][2] for p in preps])
    records = BatchLoop([p[3] for p in preps]).run(t, F, W)
    assert sum(len(iv) for _, iv in alone) > 0            # the limiter acted somewhere
    for (rec, iv), brec, p in zip(alone, records, preps):
        assert brec.completed == rec.completed == t.size and brec.error is None
        assert brec.slices == rec.slices and brec.signal_columns == rec.signal_columns
        np.testing.assert_allclose(brec.table, rec.table, rtol=0, atol=1e-12)
        biv = p[3].limiter.interventions
        assert [(x.t, x.actuator, x.kind) for x in biv] == [(x.t, x.actuator, x.kind) for x in iv]


def test_simulate_many_results_equal_simulate():
    cfgs = _configs()[:3]
    outcomes = simulate_many(cfgs)
    assert all(o.batched and o.result is not None for o in outcomes)
    for c, o in zip(cfgs, outcomes):
        ref = simulate(c)
        np.testing.assert_allclose(o.result.metrics.rms_error, ref.metrics.rms_error,
                                   rtol=0, atol=1e-12)
        assert o.result.limiter["count"] == ref.limiter["count"]
        np.testing.assert_allclose(o.result["act"], ref["act"], rtol=0, atol=1e-12)


def test_unbatchable_cases_fall_back_with_the_reason():
    cfgs = [config_from_dict({"duration": 2.0, "sensors": {"noise_std": 1e-5, "seed": s}})
            for s in (1, 2)]
    outcomes = simulate_many(cfgs)
    assert not any(o.batched for o in outcomes)
    assert all("noise" in o.fallback for o in outcomes)
    ref = simulate(cfgs[0])
    np.testing.assert_array_equal(outcomes[0].result["cmd"], ref["cmd"])
    loops = [prepare(config_from_dict({"duration": 1.0, "inverse": {"converged": True}}))[3]]
    assert "converged" in batch_reason(loops)


def test_a_failing_case_is_recorded_and_the_others_go_on():
    cfgs = _configs()[:3]
    preps = [prepare(c) for c in cfgs]
    t = preps[0][2][0]
    F = np.stack([p[2][1] for p in preps])
    W = np.stack([p[2][2] for p in preps])
    F[1, 50:, 0] = np.nan                              # case 1: cues go bad at frame 50
    records = BatchLoop([p[3] for p in preps]).run(t, F, W)
    assert records[1].completed == 50 and "non-finite" in str(records[1].error)
    assert np.isnan(records[1].table[50:]).all() and np.isfinite(records[1].table[:50]).all()
    ref = prepare(cfgs[0])
    rec0 = ref[3].run(*ref[2])
    np.testing.assert_allclose(records[0].table, rec0.table, rtol=0, atol=1e-12)
    assert records[2].completed == t.size


def test_batched_kinematics_match_the_per_pose_functions():
    plat = Platform.langley()
    rng = np.random.default_rng(0)
    exc = rng.uniform(-1, 1, (40, 6)) * [0.3, 0.3, 0.2, 0.2, 0.2, 0.2]
    pose = plat.pose_from_excursion(exc)
    np.testing.assert_allclose(leg_lengths_batch(*plat.frame_arrays, pose), plat.leg_lengths(pose),
                               rtol=0, atol=1e-13)
    L = plat.leg_lengths(pose + rng.normal(0, 0.01, pose.shape))
    new, step, singular = newton_step_batch(*plat.frame_arrays, pose, L * L)
    assert not singular.any()
    for k in range(pose.shape[0]):
        ref, _, ref_step = kin.newton_step_single(*plat.frame_arrays, pose[k], L[k] ** 2)
        np.testing.assert_allclose(new[k], ref, rtol=0, atol=1e-13)
        np.testing.assert_allclose(step[k], ref_step, rtol=0, atol=1e-13)


def test_converged_batch_equals_the_per_case_command_pose():
    """converge_batch is the per-case solve and polish, from guesses 1e-8 to 1e-2 off (so
    cases converge at different iterations; path-independent to rounding), and it flags
    lengths no pose reaches."""
    plat = Platform.langley()
    rng = np.random.default_rng(4)
    pose = plat.pose_from_excursion(rng.uniform(-1, 1, (30, 6)) * [0.3, 0.3, 0.2, 0.2, 0.2, 0.2])
    L = plat.leg_lengths(pose)
    guess = pose + rng.normal(0, 0.01, pose.shape) * np.logspace(-6, 0, pose.shape[0])[:, None]
    L[-1] = plat.neutral_lengths * [1.0, 1.0, 1.0, 1.0, 1.0, 3.0]    # one leg three times long
    got, residual, converged = converge_batch(*plat.frame_arrays, guess, L, 1e-12, _max_steps(plat))
    assert converged[:-1].all() and not converged[-1] and residual[-1] > 1e-3
    for k in range(pose.shape[0] - 1):
        np.testing.assert_allclose(got[k], command_pose(plat, L[k], guess[k]), rtol=0,
                                   atol=2e-15)
        np.testing.assert_allclose(got[k], pose[k], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(got[-1][None], got[-1:])      # finite, left as it ended


def test_pivot_order_is_a_permutation_with_strong_pivots_at_neutral():
    """In the pivot order LAPACK's partial pivoting of eq. (9) at neutral exchanges no rows
    (scipy's LU, independent), and the Newton step is the one of the given order."""
    from scipy.linalg import lu

    plat = Platform.langley()
    order = pivot_order(*plat.frame_arrays, plat.neutral_pose)
    assert sorted(order.tolist()) == list(range(6))
    J = kin.nr_jacobian(plat.upper_points, plat.lower_points, plat.neutral_pose)
    assert not np.array_equal(lu(J)[0], np.eye(6))            # the given order needs them
    np.testing.assert_array_equal(lu(J[order])[0], np.eye(6))
    upper_h, lower = plat.frame_arrays
    L = plat.neutral_lengths * 1.01
    pose = plat.neutral_pose[None]
    a = newton_step_batch(upper_h, lower, pose, (L * L)[None])[1]
    b = newton_step_batch(upper_h[order], lower[order], pose, (L[order] ** 2)[None])[1]
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-15)


def test_batch_rejects_mixed_structures():
    a = prepare(config_from_dict({"duration": 1.0}))[3]
    b = prepare(config_from_dict({"duration": 1.0, "inverse": {"iterations": 2}}))[3]
    with pytest.raises(ValueError, match="iterations"):
        BatchLoop([a, b])


def test_a_limited_pose_failing_frames_later_stops_the_case_at_its_own_frame(monkeypatch):
    """The limited-pose solves end a few frames after their own (batch_poses); a failing
    one stops its case at its frame, with the interventions after it dropped: the record,
    the error and the interventions of the case run alone with that solve failing."""
    from cueing.errors import ConvergenceError
    from cueing.motion import batch_poses
    from cueing.motion.loop import Figure6Loop

    cfgs = _configs()
    X = 4                                               # the case the limiter acts on most
    _, _, (t, f, w), loop, _ = prepare(cfgs[X])
    loop.run(t, f, w)
    t_fail = loop.limiter.interventions[len(loop.limiter.interventions) // 2].t
    K = int(np.argmin(np.abs(t - t_fail)))
    real = Figure6Loop._command_pose

    def failing(self, pose_req, lengths_cmd):           # case X alone, its solve at K fails
        if self is alone_x and self.limiter.interventions[-1].t == t_fail:
            raise ConvergenceError("forced")
        return real(self, pose_req, lengths_cmd)

    monkeypatch.setattr(Figure6Loop, "_command_pose", failing)
    _, _, (t, f, w), alone_x, _ = prepare(cfgs[X])
    ref = alone_x.run(t, f, w)
    assert ref.completed == K and isinstance(ref.error, ConvergenceError)

    advance = batch_poses.PendingPoses.advance

    def slow(self, new, step, singular, f):              # the batch: that solve goes on
        hit = (self.case == X) & (self.frame == K)       # for five frames, then fails
        if hit.any():
            f = f.copy()
            f[:, hit] = 1.0
            if self.used[hit][0] >= 4:
                step = step.copy()
                step[hit] = np.nan
        return advance(self, new, step, singular, f)

    found = []
    fail = BatchLoop._fail

    def spy(self, b, k, exc):
        found.append((b, k, self._k))
        return fail(self, b, k, exc)

    monkeypatch.setattr(batch_poses.PendingPoses, "advance", slow)
    monkeypatch.setattr(BatchLoop, "_fail", spy)
    preps = [prepare(c) for c in cfgs]
    F = np.stack([p[2][1] for p in preps])
    W = np.stack([p[2][2] for p in preps])
    records = BatchLoop([p[3] for p in preps]).run(t, F, W)
    got = records[X]
    assert found == [(X, K, found[0][2])] and found[0][2] == K + 5   # found frames later
    assert got.completed == K and isinstance(got.error, ConvergenceError)
    np.testing.assert_allclose(got.table, ref.table, rtol=0, atol=1e-12)
    assert [(x.t, x.actuator, x.kind) for x in preps[X][3].limiter.interventions] == \
        [(x.t, x.actuator, x.kind) for x in alone_x.limiter.interventions]
    assert all(r.completed == t.size for i, r in enumerate(records) if i != X)


@pytest.mark.campaign
def test_campaign_batch_equals_per_case_at_bench_scale():
    """``cueing bench sweep``'s population (its own parameters and flights): 200 cases of
    the 60 s, 60 Hz flight as one batch equal each case run alone to 1e-12, with the same
    interventions (thousands of limited frames, so the limited-pose solves are exercised).
    About a minute; ``-m campaign``."""
    from cueing.bench.loop import _flight
    from cueing.bench.sweep import _case_configs
    from cueing.runs.build import build_loop, build_platform

    cfgs = _case_configs(200, 1.0 / 60.0, 0)
    plat = build_platform(cfgs[0])
    cues = [_flight(1.0 / 60.0, 1.0, 1 + i) for i in range(len(cfgs))]
    t = cues[0][0]
    loops = [build_loop(c, plat) for c in cfgs]
    records = BatchLoop(loops).run(t, np.stack([c[1] for c in cues]),
                                   np.stack([c[2] for c in cues]))
    limited = 0
    for c, (_, f, w), lp, brec in zip(cfgs, cues, loops, records):
        alone = build_loop(c, plat)
        rec = alone.run(t, f, w)
        np.testing.assert_allclose(brec.table, rec.table, rtol=0, atol=1e-12)
        assert [(x.t, x.actuator, x.kind) for x in lp.limiter.interventions] == \
            [(x.t, x.actuator, x.kind) for x in alone.limiter.interventions]
        limited += len(alone.limiter.interventions)
    assert limited > 1000


def _stroke_chasing_commands(plat, B, n, dt, rng):
    """Commanded lengths (n, B, 6) that sweep past both ends of the stroke: in the even
    cases every leg, fast (the rate and acceleration limits act); in the odd cases one leg,
    slowly and just past the ends, the others still (only the braking test before an end
    acts, a frame or two per end)."""
    lo, hi = plat.length_limits
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    t = np.arange(n)[:, None, None] * dt
    f = rng.uniform(0.2, 1.2, (1, B, 6))
    amplitude = np.full((1, B, 6), 1.15 * half)
    f[:, 1::2] = rng.uniform(0.05, 0.15, (1, B // 2, 6))
    amplitude[:, 1::2] = 0.0
    amplitude[0, 1::2, 0] = 1.02 * half
    phase = rng.uniform(0, 2 * np.pi, (1, B, 6))
    return mid + amplitude * np.sin(2 * np.pi * f * t + phase)


@pytest.mark.parametrize("shared", [True, False])
def test_batched_limiter_equals_the_per_case_limiters(shared):
    """BatchLimiter against B Limiters fed the same requests, frame by frame: the same
    lengths (to rounding) and limited flags, the same interventions (parameters shared by
    every case, or different per case)."""
    from cueing.motion.batch_blocks import BatchLimiter
    from cueing.motion.limiter import Limiter

    plat, dt, B = Platform.langley(), 1.0 / 60.0, 24
    rng = np.random.default_rng(11)
    params = [(0.64, 8.2, 0.0)] * B if shared else \
        [(rng.uniform(0.3, 0.8), rng.uniform(4.0, 10.0), rng.uniform(0.0, 0.05)) for _ in range(B)]
    cases = [Limiter(plat, dt, *p) for p in params]
    alone = [Limiter(plat, dt, *p) for p in params]
    batch = BatchLimiter(cases)
    req = _stroke_chasing_commands(plat, B, 1200, dt, rng)
    for k in range(req.shape[0]):
        out, limited = batch.step(req[k], k * dt)
        ref = np.array([lim.step(req[k, b], k * dt) for b, lim in enumerate(alone)])
        np.testing.assert_allclose(out, ref, rtol=0, atol=1e-14)
        assert limited.tolist() == [lim.limited for lim in alone]
    kinds = set()
    for c, a in zip(cases, alone):
        assert [(x.t, x.actuator, x.kind) for x in c.interventions] == \
            [(x.t, x.actuator, x.kind) for x in a.interventions]
        kinds |= {x.kind for x in a.interventions}
    assert kinds == {"velocity", "acceleration", "stroke"}


@pytest.mark.parametrize("shared", [True, False])
def test_batched_servo_equals_the_per_case_servos(shared):
    """BatchServo against B MotionBases (cushions, delays and bandwidths shared or
    different), driven past the ends of the stroke, with a case parked half way."""
    from cueing.motion.batch_blocks import BatchServo
    from cueing.motion.servo import MotionBase, ServoParams

    plat, dt, B = Platform.langley(), 1.0 / 60.0, 8
    rng = np.random.default_rng(12)
    if shared:
        params = [ServoParams(cushion=0.05)] * B
    else:
        params = [ServoParams(natural_frequency_hz=rng.uniform(2, 10),
                              delay=rng.uniform(0.0, 0.05), cushion=[0.0, 0.05][b % 2])
                  for b in range(B)]
    cases = [MotionBase(plat, dt, p) for p in params]
    alone = [MotionBase(plat, dt, p) for p in params]
    batch = BatchServo(cases)
    cmd = _stroke_chasing_commands(plat, B, 400, dt, rng)
    L0 = plat.neutral_lengths
    for k in range(cmd.shape[0]):
        if k == 200:
            mask = np.zeros(B, dtype=bool)
            mask[3] = True
            batch.park(mask, L0[None])
            alone[3].reset(L0)
        batch.step(cmd[k])
        ref = np.array([s.step(cmd[k, b]) for b, s in enumerate(alone)])
        np.testing.assert_allclose(batch.length, ref, rtol=0, atol=1e-14)
    lo, hi = plat.length_limits
    assert batch.length.min() >= lo and batch.length.max() <= hi


def test_pending_pose_solves_equal_the_per_case_command_pose():
    """PendingPoses stepped by the batched Newton step, solves added over several frames:
    each finished pose is the per-case command_pose to rounding, reported with its case and
    frame; lengths no pose has fail, with their last iterate."""
    from cueing.motion.batch_poses import PendingPoses

    plat = Platform.langley()
    rng = np.random.default_rng(13)
    upper_h, lower = plat.frame_arrays
    order = pivot_order(upper_h, lower, plat.neutral_pose)
    geom = (upper_h[order], lower[order])
    pending = PendingPoses(order, _max_steps(plat))
    pose = plat.pose_from_excursion(rng.uniform(-1, 1, (9, 6)) * [0.2, 0.2, 0.15, 0.1, 0.1, 0.1])
    L = plat.leg_lengths(pose)
    L[8, 0] *= 2.0                                           # no pose has these
    guess = pose + rng.normal(0, 0.01, pose.shape)
    guess[2] = pose[2] + 5e-14          # converged at the start: only the polish corrects it
    finished, failed = {}, []
    for frame in range(40):
        if frame < 3:                                        # three solves a frame
            idx = np.arange(3 * frame, 3 * frame + 3)
            pending.add(idx, frame, L[idx], guess[idx])
        rows = pending.rows()
        if rows is None:
            break
        new, step, singular, f = newton_step_batch(*geom, *rows, residual=True)
        done, bad = pending.advance(new, step, singular, f)
        for b, k, p in zip(*done):
            finished[int(b)] = (int(k), p)
        failed += [(int(b), int(k)) for b in bad[0] for k in bad[1]]
    assert len(pending) == 0 and failed == [(8, 2)]
    for b in range(8):
        k, p = finished[b]
        assert k == b // 3
        np.testing.assert_allclose(p, command_pose(plat, L[b], guess[b]), rtol=0, atol=2e-15)


def test_cases_are_grouped_by_frame_time_and_frame_count_in_batches_of_at_most_max():
    """Issue 24: simulate_many groups by (structure, dt, frames).  Cases with the same
    number of frames but another dt, or the same dt and another duration, must not share a
    batch (the batch steps one time base); groups are cut at ``max_batch`` without losing
    a case.  Every outcome equals its own simulate()."""
    def cfg(dt, duration, wn):
        return config_from_dict({"dt": dt, "duration": duration,
                                 "aircraft": {"profile": "takeoff"},
                                 "washout": {"params": {"surge": {"wn": wn}}}})
    cfgs = [cfg(0.02, 1.2, 0.5), cfg(0.02, 1.2, 0.9), cfg(0.02, 1.2, 1.3),
            cfg(0.01, 0.6, 0.7),                   # the frames of the 1.2 s cases, half dt
            cfg(0.02, 1.0, 0.8),                   # the dt of the first, other frames
            cfg(0.01, 0.6, 1.1)]                   # a partner for the half-dt case
    frames = [round(c.duration / c.dt) + 1 for c in cfgs]
    assert frames[3] == frames[0] == frames[5] != frames[4]
    outcomes = simulate_many(cfgs, max_batch=2)
    assert all(o is not None and o.result is not None and o.error is None for o in outcomes)
    # groups {0, 1, 2} cut as [0, 1], [2]; {3, 5}; {4}: nobody refused a batch
    assert [o.batched for o in outcomes] == [True, True, False, True, False, True]
    assert [o.fallback for o in outcomes] == [""] * 6
    for c, o in zip(cfgs, outcomes):
        ref = simulate(c)
        assert o.result["cmd"].shape == ref["cmd"].shape
        np.testing.assert_allclose(o.result["cmd"], ref["cmd"], rtol=0, atol=1e-12)
        np.testing.assert_allclose(o.result.metrics.rms_error, ref.metrics.rms_error,
                                   rtol=0, atol=1e-12)
