"""The MPC washout: exact kinematics in CasADi, the linear maps, limits, fallback, tracking."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError

import aircraft
from cueing.perception import cueing_metrics
from cueing.perception import VestibularModel
from cueing.constants import G
from cueing.perception import pilot_cues
from cueing.platform import Platform
from cueing.rotation import euler_matrix
from cueing.washout.base import Washout
from cueing.washout.mpc import MPCParams, MPCWashout
from cueing.washout.mpc_model import (
    GridMaps,
    KinematicFunctions,
    PerceptionMaps,
    casadi_euler_matrix,
    prediction_grid,
)
from cueing.washout.mpc_solver import QPSolution

DT = 0.01


@pytest.fixture(scope="module")
def langley():
    return Platform.langley()


@pytest.fixture(scope="module")
def mpc(langley):
    return MPCWashout(DT, platform=langley)


def _random_excursions(rng, n):
    scale = np.array([0.5, 0.5, 0.4, 0.3, 0.25, 0.25])
    return rng.uniform(-1, 1, (n, 6)) * scale


# -- the symbolic kinematics against the numpy ones -----------------------------------------
def test_casadi_euler_matrix_equals_rotation():
    import casadi as ca

    rng = np.random.default_rng(1)
    for psi, th, ph in rng.uniform(-1.2, 1.2, (20, 3)):
        T = np.asarray(ca.DM(casadi_euler_matrix(psi, th, ph)))
        np.testing.assert_allclose(T, euler_matrix(psi, th, ph), atol=1e-15, rtol=0)


def test_casadi_lengths_equal_platform_leg_lengths(langley):
    rng = np.random.default_rng(2)
    kin = KinematicFunctions(langley, 8, G)
    poses = langley.pose_from_excursion(_random_excursions(rng, 200))
    ref = langley.leg_lengths(poses)
    got = np.array([np.asarray(kin.lengths(p)).ravel() for p in poses])
    np.testing.assert_allclose(got, ref, atol=1e-12, rtol=0)
    L, J = kin.length_jacobians(poses[:8])
    np.testing.assert_allclose(L, ref[:8], atol=1e-12, rtol=0)
    np.testing.assert_allclose(J, langley.leg_jacobian(poses[:8]), atol=1e-10, rtol=0)


def test_casadi_cues_equal_pilot_cues(langley):
    rng = np.random.default_rng(3)
    kin = KinematicFunctions(langley, 5, G)
    exc, rate, acc = (rng.uniform(-0.4, 0.4, (5, 6)) for _ in range(3))
    c, *_ = kin.cue_jacobians(acc, exc, rate)
    ref = pilot_cues(exc, rate, acc, (0.0, 0.0, 0.0))
    np.testing.assert_allclose(c[:, :3], ref.f, atol=1e-12)
    np.testing.assert_allclose(c[:, 3:], ref.w, atol=1e-12)


def test_actuator_limits_are_those_of_the_servo(langley):
    from cueing.motion import ServoParams
    from cueing.washout.mpc import _leg_limits

    servo = ServoParams.for_platform(langley)
    assert _leg_limits(langley) == (servo.velocity_limit, servo.acceleration_limit)


def test_single_pose_lengths_equal_platform(mpc, langley):
    rng = np.random.default_rng(6)
    for exc in _random_excursions(rng, 20):
        np.testing.assert_allclose(mpc.length1(exc),
                                   langley.leg_lengths(langley.pose_from_excursion(exc)),
                                   atol=1e-12, rtol=0)


# -- the linear maps ----------------------------------------------------------------------
def test_grid_starts_with_one_frame_and_fills_the_horizon():
    h = prediction_grid(DT, 2.4, 16)
    assert h[0] == pytest.approx(DT)
    assert h.sum() == pytest.approx(2.4, abs=1e-9)
    assert np.all(np.diff(h) >= -1e-12) and h[-1] > 10 * DT


def test_grid_maps_equal_direct_integration():
    rng = np.random.default_rng(4)
    h = prediction_grid(DT, 2.0, 10)
    maps = GridMaps(h)
    p0, v0, U = rng.normal(size=6), rng.normal(size=6), rng.normal(size=(10, 6))
    P, V, Pm, Vm = maps.trajectory(p0, v0, U)
    p, v = p0.copy(), v0.copy()
    for i in range(10):
        np.testing.assert_allclose(Pm[i], p + 0.5 * h[i] * v + 0.125 * h[i] ** 2 * U[i])
        np.testing.assert_allclose(Vm[i], v + 0.5 * h[i] * U[i])
        p, v = p + h[i] * v + 0.5 * h[i] ** 2 * U[i], v + h[i] * U[i]
        np.testing.assert_allclose(P[i], p, atol=1e-12)
        np.testing.assert_allclose(V[i], v, atol=1e-12)


def test_perception_maps_equal_vestibular_model():
    """On a uniform grid the condensed maps reproduce cueing.perception's stepped models."""
    rng = np.random.default_rng(5)
    n = 40
    maps = PerceptionMaps(DT, np.full(n, DT))
    assert np.all(maps.D == 0.0)                 # the default sets are strictly proper
    c = rng.normal(size=(n, 6))
    Y = (maps.Ox @ maps.steady(c[0]) + maps.Oc @ c.ravel()).reshape(n, 6)
    vm = VestibularModel(DT)
    vm.otolith_block.reset(u0=c[0, :3])
    vm.canal_block.reset(u0=c[0, 3:])
    held = np.vstack([c, c[-1:]])                # y_k = C x_k: row k+1 follows input k
    np.testing.assert_allclose(Y[:, :3], vm.otolith_block.run(held[:, :3])[1:], atol=1e-9)
    np.testing.assert_allclose(Y[:, 3:], vm.canal_block.run(held[:, 3:])[1:], atol=1e-9)


# -- parameters and protocol --------------------------------------------------------------
@pytest.mark.parametrize("bad", [{"horizon": -1.0}, {"knots": 1}, {"solver": "cplex"},
                                 {"weight_f": (1.0, -1.0, 1.0)}, {"stroke_margin": 0.5},
                                 {"deadline_ms": 0.0}, {"unknown": 1}])
def test_params_reject_bad_values(bad):
    with pytest.raises(ValidationError):
        MPCParams.model_validate(bad)
    with pytest.raises(ValidationError):
        MPCWashout(DT, bad)


def test_params_are_documented_with_defaults():
    for name, field in MPCParams.model_fields.items():
        assert field.description, name
        assert field.default is not None, name


def test_default_washout_at_rest_stays_at_neutral(mpc):
    assert isinstance(mpc, Washout)
    out = mpc.reset()
    np.testing.assert_array_equal(out.pose, np.zeros(6))
    for _ in range(20):
        out = mpc.step([0.0, 0.0, -G], [0.0, 0.0, 0.0])
    np.testing.assert_allclose(out.pose, 0.0, atol=1e-9)
    sig = mpc.frame_signals()
    assert len(sig) == sum(len(v) for v in MPCWashout.signals.values())
    s = mpc.summary()
    assert set(s["fallback_causes"]) <= {"late"}        # only a loaded machine may cause one
    assert s["frames"] == 20 and s["horizon_s"] >= 2.0


def test_run_equals_steps(langley):
    cues = aircraft.profile("pitch_doublet", dt=DT)
    t, f, w = (np.asarray(a)[:150] for a in (cues.t, cues.specific_force,
                                              cues.angular_velocity))
    wash = MPCWashout(DT, {"deadline_ms": 1e4}, platform=langley)   # no timing in the test
    res = wash.run(t, f, w)
    wash.reset(f[0], w[0])
    poses = np.array([wash.step(f[k], w[k]).pose for k in range(t.size)])
    # the same frames; the QP solver's own tolerance (1e-9 m here) is the only difference
    np.testing.assert_allclose(res.pose, poses, atol=1e-7)
    assert set(res.signals) == set(MPCWashout.signals)


def test_feedback_at_the_prediction_changes_nothing_and_is_checked(langley):
    cues = aircraft.profile("pitch_doublet", dt=DT)
    t, f, w = (np.asarray(a)[:120] for a in (cues.t, cues.specific_force,
                                              cues.angular_velocity))
    params = {"feedback_gain": 1.0, "deadline_ms": 1e4}
    ref = MPCWashout(DT, params, platform=langley).run(t, f, w).pose
    wash = MPCWashout(DT, params, platform=langley)
    pose = wash.reset(f[0], w[0]).pose
    for k in range(t.size):
        pose = wash.step(f[k], w[k], feedback=pose).pose     # an ideal base, measured exactly
        np.testing.assert_allclose(pose, ref[k], atol=1e-7)
    shifted = MPCWashout(DT, params, platform=langley)
    shifted.reset()
    out = shifted.step([0.0, 0.0, -G], [0.0, 0.0, 0.0], feedback=[0.05, 0, 0, 0, 0, 0])
    assert out.pose[0] == pytest.approx(0.05, abs=1e-3)   # the plan starts at the measurement
    with pytest.raises(ValueError, match="feedback"):
        shifted.step([0.0, 0.0, -G], [0.0, 0.0, 0.0], feedback=[0.0] * 5)


def test_oracle_preview_anticipates_a_coming_step(langley):
    t = np.arange(0, 3.0, DT)
    f = np.tile([0.0, 0.0, -G], (t.size, 1))
    f[t >= 1.5, 0] = 1.0                                  # surge step at 1.5 s
    w = np.zeros((t.size, 3))
    held = MPCWashout(DT, {"deadline_ms": 1e4}, platform=langley).run(t, f, w)
    seen = MPCWashout(DT, {"preview": True, "deadline_ms": 1e4}, platform=langley).run(t, f, w)
    before = t < 1.5
    np.testing.assert_allclose(held.pose[before], 0.0, atol=1e-9)   # nothing to see yet
    assert np.abs(seen.acceleration[before]).max() > 0.05          # moves ahead of the step


# -- the QP -------------------------------------------------------------------------------
@pytest.mark.parametrize("frames", [400, 800])
def test_warm_start_equals_cold_start(langley, frames):
    """Mid-manoeuvre on a tight stroke (constraints active): same QP, same answer."""
    wash = MPCWashout(DT, platform=_tight_platform(langley))
    t, f, w = _aggressive_takeoff(frames)
    wash.run(t, f, w)
    args = (wash._p, wash._v, wash._u, wash._shifted_plan(), (wash._xs, wash._xa),
            wash._reference(wash._ac_cue(f[-1], w[-1])))
    warm = wash.problem.solve(*args, warm=True)
    cold = wash.problem.solve(*args, warm=False)
    assert warm.success and cold.success
    np.testing.assert_allclose(warm.U, cold.U, atol=1e-6)
    assert np.abs(warm.U).max() > 1e-2                 # a problem with something to do


def test_real_time_iteration_agrees_with_ipopt(langley):
    """Open loop, a few frames of a takeoff: the RTI's plan and the converged NLP's agree."""
    cues = aircraft.profile("takeoff", dt=DT)
    t, f, w = (np.asarray(a)[300:330] for a in (cues.t, cues.specific_force,
                                                 cues.angular_velocity))
    t = t - t[0]
    rti = MPCWashout(DT, {"deadline_ms": 1e4}, platform=langley).run(t, f, w)
    nlp = MPCWashout(DT, {"solver": "ipopt", "deadline_ms": 1e4}, platform=langley).run(t, f, w)
    a_rti, a_nlp = rti.acceleration, nlp.acceleration
    assert np.abs(a_nlp).max() > 0.05
    assert np.linalg.norm(a_rti - a_nlp) < 0.05 * np.linalg.norm(a_nlp)
    np.testing.assert_allclose(rti.pose, nlp.pose, atol=1e-4)


# -- limits and fallback ------------------------------------------------------------------
def _tight_platform(langley, shrink=0.6):
    """The Langley geometry with the stroke shrunk about the neutral lengths (active limits)."""
    L0 = langley.neutral_lengths.mean()
    lo, hi = langley.length_limits
    limits = (L0 - shrink * (L0 - lo) * 0.5, L0 + shrink * (hi - L0) * 0.5)
    return Platform(langley.upper_points, langley.lower_points, langley.neutral_pose, limits,
                    name="tight", limits=langley.limits)


def _aggressive_takeoff(n):
    cues = aircraft.profile("takeoff", dt=DT, accel=4.0, rotation_time=2.0, pitch_deg=18)
    return (np.asarray(a)[:n] for a in (cues.t, cues.specific_force, cues.angular_velocity))


@pytest.fixture(scope="module")
def tight_run(langley):
    """An aggressive takeoff on a tight stroke, open loop: (platform, cues, washout, result)."""
    plat = _tight_platform(langley)
    wash = MPCWashout(DT, platform=plat)
    t, f, w = _aggressive_takeoff(1200)
    return plat, (t, f, w), wash, wash.run(t, f, w)


def test_lengths_stay_inside_a_tight_stroke_on_an_aggressive_takeoff(tight_run):
    plat, _, wash, res = tight_run
    L = plat.leg_lengths(plat.pose_from_excursion(res.pose))
    lo, hi = plat.length_limits
    assert np.all(L >= lo) and np.all(L <= hi)
    m = wash.params.stroke_margin
    assert min(L.min() - lo, hi - L.max()) < 1.5 * m      # the limits were reached
    assert wash.summary()["limit_violations"] == {"predicted": 0, "executed": 0}


def _failing_after(wash, k_fail, error=None):
    real = wash.problem.solve
    calls = {"n": 0}

    def failing(*args, **kw):
        calls["n"] += 1
        if calls["n"] > k_fail:
            if error is not None:
                raise error
            return QPSolution(np.full((wash.grid.n, 6), np.nan), False, "forced")
        return real(*args, **kw)

    wash.problem.solve = failing


def test_forced_solver_failure_falls_back_inside_the_stroke(tight_run):
    plat, (t, f, w), _, ref = tight_run
    k = int(np.argmax(np.abs(ref.velocity).max(1)))       # fail while moving fastest
    n_fail = t.size - k
    wash = MPCWashout(DT, platform=plat)
    _failing_after(wash, k)
    res = wash.run(t, f, w)
    s = wash.summary()
    assert s["fallback_causes"]["solver: forced"] == n_fail    # every forced failure
    assert s["fallbacks"] == sum(s["fallback_causes"].values())
    assert sum(s["fallback_actions"].values()) == s["fallbacks"]
    L = plat.leg_lengths(plat.pose_from_excursion(res.pose))
    lo, hi = plat.length_limits
    assert np.all(L >= lo) and np.all(L <= hi)
    assert np.abs(res.velocity[k]).max() > 0.05            # moving when the solver died
    if n_fail * DT > wash.grid.tau[-1] + 0.1:               # the last plan has ended: at rest
        np.testing.assert_allclose(res.velocity[-1], 0.0, atol=1e-9)
    assert np.all(res.signals["fallback"][k:] == 1.0)


def test_braking_path_when_the_shifted_plan_is_not_feasible(tight_run):
    plat, (t, f, w), _, ref = tight_run
    k = int(np.argmax(np.abs(ref.velocity).max(1)))
    wash = MPCWashout(DT, platform=plat)
    _failing_after(wash, k, RuntimeError("forced"))
    wash._fallback._shifted = lambda *a: None             # the old plan is declared unsafe
    res = wash.run(t, f, w)
    s = wash.summary()
    assert s["fallback_causes"]["solver: RuntimeError"] == t.size - k
    assert s["fallback_actions"] == {"brake": s["fallbacks"]}
    L = plat.leg_lengths(plat.pose_from_excursion(res.pose))
    lo, hi = plat.length_limits
    assert np.all(L >= lo) and np.all(L <= hi)
    assert np.all(np.abs(res.acceleration[k:]) <= wash.problem.a_tab + 1e-12)
    assert np.all(np.abs(res.velocity[k:]) <= wash.problem.v_tab + 1e-9)
    v_k = np.abs(res.velocity[k]).max()
    assert v_k > 0.05 and np.abs(res.velocity[k + 100]).max() < v_k     # braking
    d = np.abs(res.pose[k + 50:]).max(1)
    assert d[-1] < d[0]                                   # on its way to neutral


# -- cues ---------------------------------------------------------------------------------
def test_tracks_a_small_sine_with_a_generous_stroke(langley):
    """No preview; the platform's perceived surge follows the aircraft's closely."""
    plat = Platform(langley.upper_points, langley.lower_points, langley.neutral_pose,
                    (2.0, 5.0), name="generous", limits=langley.limits)
    t = np.arange(0, 8.0, DT)
    f = np.zeros((t.size, 3))
    f[:, 0] = 0.5 * np.sin(2 * np.pi * 0.5 * t)
    f[:, 2] = -G
    w = np.zeros((t.size, 3))
    res = MPCWashout(DT, platform=plat).run(t, f, w)
    vel = np.gradient(res.pose, DT, axis=0)
    sim = pilot_cues(res.pose, vel, np.gradient(vel, DT, axis=0), (0.0, 0.0, 0.0))
    m = cueing_metrics(DT, f, w, sim.f, sim.w)
    perceived = VestibularModel(DT).specific_force(f - [0, 0, -G])
    assert m.rms_error[0] < 0.15 * np.sqrt(np.mean(perceived[:, 0] ** 2))
    assert m.correlation[0] > 0.98


@pytest.mark.slow
@pytest.mark.parametrize("name, params", [
    ("rest", {}), ("takeoff", {}), ("landing", {}), ("turn", {}), ("pitch_doublet", {}),
    ("engine_failure", {}), ("turbulence", {}),
    ("takeoff", {"accel": 4.0, "rotation_time": 2.0, "pitch_deg": 18}),
    ("turbulence", {"sigma_w": 2.3, "duration": 40.0, "seed": 3}),
    ("jsbsim_c172p_takeoff", None)])
def test_every_shipped_profile_stays_inside_the_stroke_closed_loop(langley, name, params):
    """The profiles and the aggressive run configs' variants, through the default loop."""
    from cueing.bench.mpc import profile_cues, run_profile

    if params is None:
        pytest.importorskip("jsbsim")
        cues = profile_cues(name, DT)
    else:
        cues = aircraft.profile(name, dt=DT, **params)
        cues = tuple(np.asarray(a) for a in (cues.t, cues.specific_force,
                                             cues.angular_velocity))
    wash = MPCWashout(DT, platform=langley)
    res, interventions = run_profile(langley, wash, cues, DT)
    lo, hi = langley.length_limits
    for key in ("cmd_L", "act_L"):
        L = res.signals[key]
        assert np.all(L >= lo) and np.all(L <= hi), key
    req = langley.leg_lengths(langley.pose_from_excursion(res.signals["req"]))
    assert np.all(req >= lo) and np.all(req <= hi)
    assert interventions == 0
    assert wash.summary()["limit_violations"] == {"predicted": 0, "executed": 0}


def test_offline_steps_do_not_look_at_the_clock(langley, monkeypatch):
    """An offline MPC run is a function of its inputs: with a clock that says every step took
    a second (a machine under any load), the record is bit-identical and nothing is late;
    the same clock in real time makes every solved step late (the deadline does count)."""
    import cueing.washout.mpc as mpc_module

    cues = aircraft.profile("takeoff", dt=DT)
    t, f, w = cues.t[:120], cues.specific_force[:120], cues.angular_velocity[:120]
    quiet = MPCWashout(DT, platform=langley).run(t, f, w)

    class SlowClock:
        now = 0.0

        def perf_counter(self):
            self.now += 1.0                            # every reading one second later
            return self.now

    monkeypatch.setattr(mpc_module, "time", SlowClock())
    slow_offline = MPCWashout(DT, platform=langley)
    loaded = slow_offline.run(t, f, w)
    assert np.array_equal(loaded.pose, quiet.pose)
    assert slow_offline.fallbacks == 0 and "late" not in slow_offline.fallback_causes
    slow_live = MPCWashout(DT, platform=langley, realtime=True)
    slow_live.run(t, f, w)
    assert slow_live.fallback_causes.get("late", 0) == slow_live.fallbacks == len(t)


# -- issue 24: the trim's signs, the shifted plan -------------------------------------------
@pytest.mark.parametrize("fx, fy", [(0.0, 1.5), (0.0, -1.5), (2.0, 0.0), (-2.0, 0.0),
                                    (1.2, -0.9), (-0.7, 1.1)])
def test_trim_tilt_borrows_the_sustained_specific_force_from_gravity(mpc, fx, fy):
    """The trim attitude's gravity is the held specific force: ``T(0, theta, phi) (0, 0, -g)``
    equals ``f0`` (a force to the right needs the right wing *up*, phi < 0)."""
    fz = -np.sqrt(G * G - fx * fx - fy * fy)
    f0 = np.array([fx, fy, fz])
    pose = mpc.reset(f0, np.zeros(3)).pose
    np.testing.assert_array_equal(pose[:4], 0.0)
    felt = euler_matrix(0.0, pose[4], pose[5]) @ np.array([0.0, 0.0, -G])
    np.testing.assert_allclose(felt, f0, rtol=0, atol=1e-12)
    assert np.sign(pose[5]) == -np.sign(fy) and np.sign(pose[4]) == np.sign(fx)
    mpc.reset()


def _plan_per_frame(U, h, dt):
    """A move-blocked plan (N, 6) sampled once per frame: block i repeated h_i / dt times."""
    reps = np.rint(np.asarray(h) / dt).astype(int)
    assert np.allclose(reps * dt, h, atol=1e-9)           # the grid is in whole frames
    return np.repeat(U, reps, axis=0)


def test_the_previous_plan_is_shifted_by_one_frame_before_it_warm_starts(langley):
    """The warm start of frame k+1 is the plan of frame k one frame on: block j of the new
    plan starts at frame ``s_j`` of the new grid, i.e. frame ``s_j + 1`` of the old plan
    (sampled frame by frame here; zero past the old horizon).  Checked on the plan the
    solver is actually handed in the next step."""
    wash = MPCWashout(DT, {"deadline_ms": 1e4}, platform=langley)
    grid = wash.grid
    t = np.arange(40) * DT
    f = np.tile([0.0, 0.0, -G], (t.size, 1))
    f[:, 0] += 1.0 * np.minimum(t / 0.2, 1.0)
    f[:, 1] -= 0.8 * np.minimum(t / 0.3, 1.0)
    wash.reset()
    for k in range(30):
        wash.step(f[k], np.zeros(3))
    old = wash._plan.copy()
    assert np.abs(np.diff(old, axis=0)).max() > 1e-3     # the blocks differ: a shift shows
    frames = _plan_per_frame(old, grid.h, DT)
    starts = np.rint((grid.tau - grid.h) / DT).astype(int)
    want = np.zeros_like(old)
    inside = starts + 1 < len(frames)
    want[inside] = frames[starts[inside] + 1]
    seen = {}
    solve = wash.problem.solve

    def spy(p0, v0, u_prev, U_bar, *args, **kw):
        seen.setdefault("U_bar", np.array(U_bar, copy=True))
        return solve(p0, v0, u_prev, U_bar, *args, **kw)

    wash.problem.solve = spy
    try:
        wash.step(f[30], np.zeros(3))
    finally:
        wash.problem.solve = solve
    np.testing.assert_array_equal(seen["U_bar"], want)
    assert not np.array_equal(want, old)


def test_every_frame_executes_the_acceleration_it_reports_also_in_a_fallback(langley):
    """Issue 24: the output of each frame is one exact double-integrator step,
    ``v_k = v_k-1 + dt a_k``, ``p_k = p_k-1 + dt v_k-1 + dt^2 a_k / 2``, with ``a_k`` the
    reported acceleration; also while the solver fails and the shifted previous plan is
    executed frame by frame (its reported block must be the one executed)."""
    cues = aircraft.profile("takeoff", dt=DT)
    t, f, w = (np.asarray(a)[280:480] for a in (cues.t, cues.specific_force,
                                                 cues.angular_velocity))
    t = t - t[0]
    wash = MPCWashout(DT, {"deadline_ms": 1e4}, platform=langley)
    _failing_after(wash, 60)
    res = wash.run(t, f, w)
    assert wash.summary()["fallback_actions"].get("shifted plan", 0) == t.size - 60
    p, v, a = res.pose, res.velocity, res.acceleration
    trim = wash.reset(f[0], w[0]).pose
    p_prev = np.vstack([trim, p[:-1]])
    v_prev = np.vstack([np.zeros(6), v[:-1]])
    np.testing.assert_allclose(v, v_prev + DT * a, rtol=0, atol=1e-12)
    np.testing.assert_allclose(p, p_prev + DT * v_prev + 0.5 * DT * DT * a, rtol=0, atol=1e-12)
    assert np.abs(a[60:]).max() > 1e-2                  # the old plan still moves
