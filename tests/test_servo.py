import math

import numpy as np
import pytest

from cueing.motion.limiter import braking_distance
from cueing.motion.servo import MotionBase, Potentiometers, ServoParams

DT = 1 / 60


def step_response(t, wn, zeta):
    """Closed form of wn^2 / (s^2 + 2 zeta wn s + wn^2) to a unit step (zeta < 1)."""
    wd = wn * math.sqrt(1 - zeta**2)
    return 1 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * t))


def free_servo(**kw):
    return ServoParams(**{"velocity_limit": 100.0, "acceleration_limit": 1e4, "delay": 0.0, **kw})


def test_linear_step_matches_closed_form(langley):
    p = free_servo(natural_frequency_hz=30.0 / (2 * math.pi), damping=0.6, feedforward=False)
    base = MotionBase(langley, DT, p)
    L0 = langley.neutral_lengths
    out = base.run(np.tile(L0 + 0.01, (90, 1)))
    t = DT * np.arange(1, 91)
    expected = np.broadcast_to(0.01 * step_response(t, p.omega, 0.6)[:, None], out.shape)
    np.testing.assert_allclose(out - L0, expected, atol=1e-14)


def test_feedforward_servo_matches_python_control(langley):
    import control

    p = free_servo(natural_frequency_hz=40.0 / (2 * math.pi), damping=0.7)
    rng = np.random.default_rng(22)
    t = DT * np.arange(300)
    u = 0.05 * np.sin(2.0 * t) + 0.02 * np.sin(7.0 * t + 1.0) + 0.001 * rng.normal(size=t.size)
    L0 = langley.neutral_lengths
    out = MotionBase(langley, DT, p).run(L0 + u[:, None])
    # forced_response interpolates the input linearly between samples: the first-order hold.
    # The command of frame k is reached at the frame's end, so output k is the response at
    # t_k+1 to the command history shifted by one frame (starting from rest at neutral).
    T = DT * np.arange(301)
    ref = control.forced_response(p.continuous(), T=T, U=np.r_[0.0, u]).outputs
    np.testing.assert_allclose(out[:, 0] - L0[0], ref[1:], atol=1e-12)


def test_feedforward_tracks_a_ramp_without_lag(langley):
    L0 = langley.neutral_lengths
    ramp = L0 + 0.2 * DT * np.arange(1, 121)[:, None]
    with_ff = MotionBase(langley, DT, free_servo()).run(ramp)
    without = MotionBase(langley, DT, free_servo(feedforward=False)).run(ramp)
    assert np.abs(with_ff[-1] - ramp[-1]).max() < 1e-9
    # without feed-forward the steady lag of a type-1 loop, 2 zeta / wn seconds of motion,
    # less the half frame by which a held (zero-order) command leads the ramp
    p = free_servo()
    lag = 2 * p.damping / p.omega
    np.testing.assert_allclose(ramp[-1] - without[-1], 0.2 * (lag - DT / 2), rtol=1e-3)


def test_delay_whole_and_fractional_frames(langley):
    L0 = langley.neutral_lengths
    cmd = L0 + 0.01 * np.sin(np.arange(120) * 0.1)[:, None]
    ref = MotionBase(langley, DT, free_servo()).run(cmd)
    two = MotionBase(langley, DT, free_servo(delay=2 * DT)).run(cmd)
    np.testing.assert_allclose(two[2:], ref[:-2], atol=1e-14)
    half = MotionBase(langley, DT, free_servo(delay=0.5 * DT)).run(cmd)
    # linear system: a command delayed by half a frame (interpolated) is the mean response
    one = MotionBase(langley, DT, free_servo(delay=DT)).run(cmd)
    np.testing.assert_allclose(half, 0.5 * (ref + one), atol=1e-14)


def test_rate_and_acceleration_limits(langley):
    p = ServoParams(velocity_limit=0.5, acceleration_limit=4.0, delay=0.0)
    base = MotionBase(langley, DT, p)
    L0 = langley.neutral_lengths
    target = np.tile(L0 + 0.6, (240, 1))
    out = base.run(target)
    v = np.diff(np.vstack([L0, out]), axis=0) / DT
    assert np.abs(v).max() <= 0.5 + 1e-12
    # the rate rises by at most a*dt per frame, and the actuator cruises at the limit
    assert np.abs(np.diff(v, axis=0)).max() <= 4.0 * DT + 1e-9
    assert np.isclose(v[20:40], 0.5).all()
    np.testing.assert_allclose(out[-1], L0 + 0.6, atol=1e-6)


def _cushion_use(room_end, v_end, a):
    """How much of the room ``room_end`` (m) left at a frame's end the cushion's stop from
    ``v_end`` (m/s, towards the end) needs: braking by ``a dt`` a frame, trapezoidal, covers
    ``braking_distance(v) + v dt / 2`` (= v^2 / (2 a) at the rates ``k a dt``, above it
    between them); <= 1 means the leg can still stop before the end."""
    return (braking_distance(v_end, a, DT) + 0.5 * v_end * DT) / room_end


@pytest.mark.parametrize("end", ["upper", "lower"])
def test_end_stops_and_cushion(langley, end):
    """Driven far past an end, at either end: inside the cushion the leg can stop before
    the end at every frame's end (the frame-exact stop, hence v^2 <= 2 a d too, d measured
    at the frame's end), the bound is reached (its largest use is 1: a bound that is only
    checked would pass a slower leg too, issue 14 gap 5), held there the rate falls by
    exactly a dt a frame, and the leg comes to rest exactly at the end without the hard
    stop ever catching it (issue 21: the earlier v^2 <= 2 a d, with d at the frame's start,
    let the leg reach the end at 0.08 m/s)."""
    lo, hi = langley.length_limits
    p = ServoParams(cushion=0.2, delay=0.0)
    a = p.acceleration_limit
    base = MotionBase(langley, DT, p)
    stop, target = (hi, hi + 0.5) if end == "upper" else (lo, lo - 0.5)
    sign = 1.0 if end == "upper" else -1.0
    room, speed = [], []
    for _ in range(400):
        base.step(np.full(6, target))
        assert base.length.max() <= hi and base.length.min() >= lo
        room.append(np.abs(stop - base.length[0]))
        speed.append(sign * base.velocity[0])
    room, speed = np.array(room), np.array(speed)
    inside = (room < p.cushion) & (room > 0.0) & (speed > 0.0)
    use = _cushion_use(room[inside], speed[inside], a)
    assert use.max() <= 1 + 1e-9 and use.max() == pytest.approx(1.0, abs=1e-9)
    assert (speed[inside] ** 2 / (2 * a * room[inside])).max() <= 1 + 1e-9
    held = np.flatnonzero(inside)[use > 1 - 1e-9]          # the frames at the bound
    braking = np.diff(speed[held])      # the remainders: into the bound, onto the end
    assert braking.size >= 2 and np.all(np.diff(held) == 1)
    np.testing.assert_allclose(braking, -a * DT, rtol=0, atol=1e-9)
    arrived = np.flatnonzero(room == 0.0)
    assert arrived.size and np.all(speed[arrived] == 0.0)
    assert 0.0 < speed[arrived[0] - 1] <= a * DT + 1e-12  # the last braking frame
    np.testing.assert_allclose(base.length, stop, rtol=0, atol=1e-12)   # at rest at the end


def test_hard_end_stop_stops_the_actuator(langley):
    lo, _ = langley.length_limits
    base = MotionBase(langley, DT, ServoParams(delay=0.0))
    hard = base.run(np.tile(np.full(6, lo - 1), (400, 1)))
    assert hard.min() >= lo
    np.testing.assert_array_equal(base.length, lo)         # at the stop, and at rest there
    np.testing.assert_array_equal(base.velocity, 0.0)


def test_langley_defaults_cover_table_i(langley):
    """Each Table I rate and acceleration alone, swept through its whole range, needs actuator
    rates and accelerations within the derived servo limits (checked by finite differences
    of the extension transformation along the motion, not by the Jacobian the limits use)."""
    from cueing.studies.dof_sweeps import single_dof_sweep

    p = ServoParams.for_platform(langley)
    dt = 1 / 240
    worst_v = worst_a = 0.0
    for k in range(6):
        exc = single_dof_sweep(langley.limits, k, dt, acceleration_limited=True)
        L = langley.leg_lengths(langley.pose_from_excursion(exc))
        worst_v = max(worst_v, np.abs(np.diff(L, axis=0)).max() / dt)
        worst_a = max(worst_a, np.abs(np.diff(L, 2, axis=0)).max() / dt**2)
    assert worst_v <= p.velocity_limit and worst_a <= p.acceleration_limit
    assert worst_v > 0.8 * p.velocity_limit                 # and the limits are not loose
    assert p.natural_frequency_hz == 8.0 and p.omega == 2 * math.pi * 8.0     # Hz, rad/s


@pytest.mark.parametrize("kw, pattern", [
    ({"damping": 0.0}, r"servo.damping: found 0.0; expected a positive number"),
    ({"delay": -0.1}, r"servo.delay: found -0.1; expected a number >= 0"),
    ({"velocity_limit": float("nan")}, r"servo.velocity_limit: found nan; expected a positive number"),
])
def test_bad_params(kw, pattern):
    with pytest.raises(ValueError, match=pattern):
        ServoParams(**kw)


def test_potentiometers():
    rng = np.random.default_rng(20)
    pots = Potentiometers(noise_std=1e-3, rng=rng)
    x = np.full((20000, 6), 3.0)
    err = pots.measure(x) - x
    assert err.std() == pytest.approx(1e-3, rel=0.03) and abs(err.mean()) < 5e-5
    q = Potentiometers(quantum=0.5e-3).measure(np.array([3.00026, 3.0001]))
    np.testing.assert_allclose(q, [3.0005, 3.0], atol=1e-12)
    with pytest.raises(ValueError, match="seeded numpy.random.Generator"):
        Potentiometers(noise_std=1e-3)
    with pytest.raises(ValueError, match=r"Generator \(rng\), found module"):
        Potentiometers(noise_std=1e-3, rng=np.random)          # no global state
    with pytest.raises(ValueError, match=r"sensors.quantum: found -1; expected a number >= 0 in m"):
        Potentiometers(quantum=-1)


def _always_limited(base):
    """``base.step`` without its fast path: every frame through ``_limited_step``."""
    def step(command):
        X = base._X
        X[2:-1] = X[3:]
        X[-1] = command
        S_new = base._limited_step(X[:2], base._W @ X)
        X[:2] = S_new
        return S_new[0]
    return step


@pytest.mark.parametrize("cushion, accel", [(0.0, 6.0), (0.1, 1.0)])
def test_the_fast_path_is_the_full_servo(langley, monkeypatch, cushion, accel):
    """Issue 24: commands probing every limit in both directions and both ends (up and
    down at, under and over the rate and acceleration limits; past the ends): the exact
    linear step is taken only when the limited step would give the same answer, with and
    without a cushion (long enough, for the acceleration, to bind: v^2 = 2 a d at 0.3 m/s is
    4.5 cm from the end).  Both paths are taken, every limit is reached and kept."""
    lo, hi = langley.length_limits
    p = ServoParams(velocity_limit=0.5, acceleration_limit=accel, delay=0.0, cushion=cushion)
    fast, full = MotionBase(langley, DT, p), MotionBase(langley, DT, p)
    monkeypatch.setattr(full, "step", _always_limited(full))
    rng = np.random.default_rng(31)
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    n = 1500
    t = np.arange(n) * DT
    amp = np.array([0.5, 0.7, 1.05, 0.3, 0.9, 1.08]) * half        # two legs past the ends
    cmd = mid + amp * np.sin(2 * np.pi * 0.07 * t[:, None] + rng.uniform(0, 6.3, 6))
    for k, start in enumerate((2.0, 6.0, 10.0, 14.0, 18.0)):         # bursts: steps up, down
        burst = (t >= start) & (t < start + 0.5)
        cmd[burst, k % 2] += 0.3 * (-1) ** k
        cmd[burst, 3] -= 0.2 * (-1) ** k
    cmd += 2e-5 * rng.normal(size=cmd.shape)
    lin = 0
    out, v = np.empty((n, 6)), np.empty((n, 6))
    for k in range(n):
        S_lin = fast._W @ np.vstack([fast._X[:2], fast._X[3:], cmd[k]])
        a, b = fast.step(cmd[k]), full.step(cmd[k])
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12, err_msg=f"frame {k}")
        np.testing.assert_allclose(fast.velocity, full.velocity, rtol=0, atol=1e-12)
        lin += np.allclose(a, S_lin[0], rtol=0, atol=1e-13)
        out[k], v[k] = a, fast.velocity
    assert out.min() >= lo and out.max() <= hi
    assert np.isclose(out.min(), lo, atol=1e-3) and np.isclose(out.max(), hi, atol=1e-3)
    assert np.abs(v).max() <= p.velocity_limit + 1e-12
    assert v.max() == pytest.approx(0.5, abs=1e-9) and v.min() == pytest.approx(-0.5, abs=1e-9)
    if cushion == 0.0:
        assert 200 < lin < n - 200                              # both paths were taken
    else:                                                       # the cushion binds, exactly
        room = np.minimum(hi - out, out - lo)
        signed = np.where(hi - out < out - lo, v, -v)[1:]        # towards the nearer end
        inside = (signed > 0) & (room[1:] > 0.0) & (room[:-1] < cushion)   # started inside
        worst = _cushion_use(room[1:][inside], signed[inside], accel).max()
        assert worst <= 1 + 1e-9 and worst == pytest.approx(1.0, abs=1e-9)


def test_one_servo_description(langley):
    """The config's servo section speaks ServoParams' keys, units and defaults; the run's
    servo, the limiter's limits and the MPC's constraints are the one derivation."""
    from cueing.platform import Platform, actuator_limits
    from cueing.runs.build import servo_params
    from cueing.runs.config import ServoConfig, config_from_dict
    from cueing.washout.mpc import _leg_limits

    fields = ServoParams.__dataclass_fields__
    for key, info in ServoConfig.model_fields.items():
        if key == "ideal":
            continue
        assert key in fields, key                       # same key, so the same unit
        if info.default is not None:                    # None: derived for the platform
            assert info.default == fields[key].default, key
    derived = ServoParams.for_platform(langley)
    assert servo_params(config_from_dict({}), langley) == derived
    assert actuator_limits(langley) == _leg_limits(langley) == (
        derived.velocity_limit, derived.acceleration_limit) == (0.638, 8.21)
    bare = Platform(langley.upper_points, langley.lower_points, langley.neutral_pose,
                    langley.length_limits, name="no Table I")
    default = ServoParams()
    assert actuator_limits(bare) == _leg_limits(bare) == (
        default.velocity_limit, default.acceleration_limit) == (0.64, 8.2)
    assert ServoParams.for_platform(bare) == default


def test_the_cushion_stops_every_leg_before_the_end_whatever_the_servo(langley):
    """Random commands about the upper end through random servos (bandwidth, damping, delay,
    acceleration limit; seeded): every leg that starts a frame inside the cushion ends it
    where it can still stop before the end, ``room' >= braking_distance(v') + v' dt / 2``
    (to 1e-12 m), also when the servo's own linear step, not limited, would end too close
    (that step is then integrated as limited: without it a leg needed 1.7x its room)."""
    lo, hi = langley.length_limits
    worst, n = -np.inf, 0
    for seed in range(20):
        rng = np.random.default_rng(seed)
        p = ServoParams(natural_frequency_hz=rng.uniform(1, 10), damping=rng.uniform(0.3, 1.2),
                        delay=rng.uniform(0, 0.02), cushion=0.1, velocity_limit=0.6,
                        acceleration_limit=rng.uniform(2, 10))
        base = MotionBase(langley, DT, p)
        k = np.arange(600)[:, None]
        cmd = (hi - 0.15 + np.cumsum(rng.normal(0, 0.01, (600, 6)), axis=0)
               + 0.15 * np.sin(k * DT * rng.uniform(0.5, 3, 6)))
        for c in cmd:
            start = hi - base.length
            base.step(c)
            room, v = hi - base.length, base.velocity
            m = (start < p.cushion) & (v > 0)
            need = braking_distance(v[m], p.acceleration_limit, DT) + 0.5 * v[m] * DT
            worst = max(worst, (need - room[m]).max(initial=-np.inf))
            n += int(m.sum())
    assert n > 1000 and worst <= 1e-12
    assert base.length.max() <= hi
