"""Figure 6 feedback put to work: the optimal washout on the measured platform states."""

import aircraft
import numpy as np
import pytest

from cueing import Platform
from cueing.platform import InverseTransformation
from cueing.motion import Limiter
from cueing.motion import Figure6Loop
from cueing.runs.result import build_result
from cueing.motion import MotionBase, ServoParams
from cueing.washout.adaptive import AdaptiveWashout
from cueing.washout.optimal import OptimalWashout

DT = 1.0 / 60.0


@pytest.fixture(scope="module")
def plat():
    return Platform.langley()


def _run(plat, washout, cues, feedback, hz=None, feedforward=False):
    t, f, w = cues.t, cues.specific_force, cues.angular_velocity
    sp = ServoParams.for_platform(plat, natural_frequency_hz=hz or 8.0,
                                  feedforward=feedforward)
    lim = Limiter(plat, DT, sp.velocity_limit, sp.acceleration_limit)
    servo = None if hz is None else MotionBase(plat, DT, sp)
    loop = Figure6Loop(plat, washout, lim, servo, None,
                       InverseTransformation(plat, frame_time=DT, check_stroke=False),
                       feedback=feedback)
    rec = loop.run(t, f, w)
    return rec, build_result(plat, t, f, w, rec, dt=DT)


def test_with_an_ideal_base_feedback_changes_nothing(plat):
    """The discrepancy is measured against the previous frame's command: zero when ideal."""
    cues = aircraft.profile("pitch_doublet", dt=DT)
    rec_open, _ = _run(plat, OptimalWashout(DT), cues, feedback=False)
    rec_fb, _ = _run(plat, OptimalWashout(DT), cues, feedback=True)
    # what remains is the one-iteration inverse's estimation error (about 1e-5 m, rad)
    np.testing.assert_allclose(rec_fb["req"], rec_open["req"], atol=5e-5)


@pytest.mark.parametrize("profile", ["pitch_doublet", "engine_failure"])
def test_a_slow_servo_is_corrected_with_feedback(plat, profile):
    """2 Hz position servo (no velocity feed-forward): perceived error lower with feedback."""
    cues = aircraft.profile(profile, dt=DT)
    _, open_ = _run(plat, OptimalWashout(DT), cues, feedback=False, hz=2.0)
    _, fb = _run(plat, OptimalWashout(DT), cues, feedback=True, hz=2.0)
    assert open_.error is None and fb.error is None
    e_open, e_fb = open_.metrics.rms_error, fb.metrics.rms_error
    active = e_open > 1e-3                                   # axes the profile excites
    assert np.all(e_fb[active] <= e_open[active] * (1 + 1e-3)), (e_open, e_fb)
    assert np.sum(e_fb[active] / e_open[active]) < np.sum(active) - 0.01   # lower overall


def test_adaptive_washout_ignores_feedback(plat):
    cues = aircraft.profile("pitch_doublet", dt=DT)
    rec_open, _ = _run(plat, AdaptiveWashout(DT), cues, feedback=False, hz=2.0)
    rec_fb, _ = _run(plat, AdaptiveWashout(DT), cues, feedback=True, hz=2.0)
    np.testing.assert_array_equal(rec_fb["req"], rec_open["req"])
