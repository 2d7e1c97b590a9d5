"""The Figure 6 loop's wiring, block by block: each recorded signal is what the next block
received, checked by replaying that block alone on the record (issue 14, gap 2)."""

import numpy as np
import pytest

from cueing import ClassicalWashout, G, Platform
from cueing.motion import Figure6Loop, Limiter, MotionBase, Potentiometers, ServoParams
from cueing.platform import InverseTransformation

DT = 1 / 60
NOISE = 2e-4


class Recording:
    """A washout that notes the feedback each step receives, then defers to ``inner``."""

    def __init__(self, inner):
        self.inner, self.dt, self.signals = inner, inner.dt, inner.signals
        self.seen = []

    def reset(self, f0=None, w0=None):
        return self.inner.reset(f0, w0)

    def step(self, f, w, feedback=None):
        self.seen.append(None if feedback is None else np.array(feedback, dtype=float))
        return self.inner.step(f, w, feedback)

    def frame_signals(self):
        return self.inner.frame_signals()


@pytest.fixture(scope="module")
def plat():
    return Platform.langley()


def _cues(n=300):
    """Sustained surge at the start (a tilted trim), then steps hard enough to be limited."""
    t = np.arange(n) * DT
    f = np.tile([0.8, 0.0, -G], (n, 1))
    w = np.zeros((n, 3))
    f[30:150, 0] += 6.0
    f[60:200, 1] -= 4.0
    w[80:120, 0] = 0.3
    w[100:160, 2] = 0.25
    return t, f, w


def _run(plat, servo=True, feedback=True):
    sp = ServoParams.for_platform(plat)
    washout = Recording(ClassicalWashout(DT))
    loop = Figure6Loop(plat, washout, Limiter(plat, DT, sp.velocity_limit, sp.acceleration_limit),
                       MotionBase(plat, DT, sp) if servo else None,
                       Potentiometers(noise_std=NOISE, rng=np.random.default_rng(3)),
                       InverseTransformation(plat, frame_time=DT, check_stroke=False),
                       feedback=feedback)
    rec = loop.run(*_cues())
    assert rec.error is None and rec.completed == rec.t.size
    return rec, washout, loop, sp


def test_the_feedback_is_the_recorded_estimate_every_frame(plat):
    rec, washout, _, _ = _run(plat)
    est = rec["est"]
    assert len(washout.seen) == est.shape[0]
    for k, seen in enumerate(washout.seen):
        assert seen is not None, k
        np.testing.assert_array_equal(seen, est[k], err_msg=f"frame {k}")
    assert np.abs(est).max() > 0.1                        # a motion, not the neutral pose
    _, open_loop, _, _ = _run(plat, feedback=False)
    assert all(seen is None for seen in open_loop.seen)


def test_the_estimate_is_the_inverse_of_the_measured_lengths(plat):
    rec, _, loop, _ = _run(plat)
    meas, act = rec["meas_L"], rec["act_L"]
    err = meas - act                                      # the sensors did measure
    assert err.std() == pytest.approx(NOISE, rel=0.1) and abs(err.mean()) < 0.1 * NOISE
    neutral = plat.neutral_pose
    trim = neutral + ClassicalWashout(DT).reset(*(c[0] for c in _cues()[1:])).pose
    assert trim[4] > 0.05                                 # a tilted start
    inv = InverseTransformation(plat, frame_time=DT, check_stroke=False).reset(trim)
    np.testing.assert_allclose(rec["est"] + neutral, inv.run(meas), atol=1e-12)


def test_the_servo_follows_the_limited_command(plat):
    rec, _, _, sp = _run(plat)
    cmd = rec["cmd_L"]
    req = plat.leg_lengths(plat.pose_from_excursion(rec["req"]))
    assert np.abs(cmd - req).max() > 0.01                 # the limiter did act
    servo = MotionBase(plat, DT, sp).reset(rec["act_L"][0])
    np.testing.assert_allclose(rec["act_L"][1:], servo.run(cmd)[:-1], atol=1e-12)
    # the recorded command pose is the pose of the limited lengths, not the request
    np.testing.assert_allclose(plat.leg_lengths(plat.pose_from_excursion(rec["cmd"])), cmd,
                               atol=1e-9)


def test_an_ideal_base_is_at_the_limited_command_one_frame_later(plat):
    rec, _, _, _ = _run(plat, servo=False)
    cmd = rec["cmd_L"]
    req = plat.leg_lengths(plat.pose_from_excursion(rec["req"]))
    assert np.abs(cmd - req).max() > 0.01
    np.testing.assert_array_equal(rec["act_L"][1:], cmd[:-1])
