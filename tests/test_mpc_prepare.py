"""The MPC's real-time iteration split in two (cueing/washout/mpc.py ``prepare``): what is
prepared between frames is what the step would have computed, bit for bit, and a step that
finds it prepared leaves the linearisation and the factorisation to it."""

from __future__ import annotations

import numpy as np
import pytest

from cueing.platform import Platform
from cueing.washout.mpc import MPCWashout

DT = 0.01


@pytest.fixture(scope="module")
def langley():
    return Platform.langley()


def _steps(wash, t, f, w, prepare, feedback=None):
    """Outputs (N, 18) and frame signals (N, 9) frame by frame, preparing between frames
    or not; ``feedback(k, pose)``: the measured excursion given to frame k."""
    wash.reset(f[0], w[0])
    out, sig, pose = [], [], np.zeros(6)
    for k in range(t.size):
        o = wash.step(f[k], w[k], None if feedback is None else feedback(k, pose))
        pose = o.pose
        out.append(np.concatenate(o))
        sig.append(wash.frame_signals())
        if prepare:
            wash.prepare()
    return np.array(out), np.array(sig)


def test_preparing_between_frames_changes_no_bit_of_the_run(langley):
    """An aggressive takeoff on a tight stroke without the stroke margins (length rows
    active, second iterations about plans whose true lengths leave the stroke): the same
    outputs and frame signals to the last bit."""
    from test_mpc_washout import _aggressive_takeoff, _tight_platform

    t, f, w = _aggressive_takeoff(500)
    wash = MPCWashout(DT, {"stroke_margin": 0.0, "stroke_margin_far": 0.0},
                      platform=_tight_platform(langley))
    lazy = _steps(wash, t, f, w, prepare=False)
    lazy_extra, lazy_fallbacks = wash.iterations_extra, wash.fallbacks
    ahead = _steps(wash, t, f, w, prepare=True)
    assert lazy_extra > 0                                # the test covers second iterations
    assert len(wash.prepare_ms) == t.size
    assert (wash.iterations_extra, wash.fallbacks) == (lazy_extra, lazy_fallbacks)
    assert np.array_equal(lazy[0], ahead[0]) and np.array_equal(lazy[1], ahead[1])


def test_a_prepared_step_leaves_the_linearisation_to_the_preparation(langley):
    """Counted calls of the problem's preparation: once per step without ``prepare``, none
    in the steps after it (one QP per frame on a generous stroke)."""
    import aircraft

    cues = aircraft.profile("pitch_doublet", dt=DT)
    t, f, w = (np.asarray(a)[:80] for a in (cues.t, cues.specific_force,
                                             cues.angular_velocity))
    wash = MPCWashout(DT, platform=langley)
    calls = []
    original = wash.problem.prepare

    def counted(*args):
        calls.append(wash._k)
        return original(*args)

    wash.problem.prepare = counted
    _steps(wash, t, f, w, prepare=False)
    assert len(calls) == t.size and wash.iterations_extra == 0
    calls.clear()
    wash.reset(f[0], w[0])
    in_steps = 0
    for k in range(t.size):
        before = len(calls)
        wash.step(f[k], w[k])
        in_steps += len(calls) - before
        wash.prepare()
    assert in_steps == 1                                 # the first frame, after the reset
    assert len(calls) == t.size + 1


def test_feedback_that_moves_the_state_is_not_served_a_stale_preparation(langley):
    """With ``feedback_gain`` 1 and a measurement 2 cm off the plan, every step starts from
    the measurement: preparing ahead (from the prediction) gives the run without it."""
    import aircraft

    cues = aircraft.profile("pitch_doublet", dt=DT)
    t, f, w = (np.asarray(a)[:100] for a in (cues.t, cues.specific_force,
                                              cues.angular_velocity))
    wash = MPCWashout(DT, {"feedback_gain": 1.0}, platform=langley)
    off = np.array([0.02, 0.0, -0.01, 0.0, 0.003, 0.0])

    def measured(k, pose):
        return pose + off * np.sin(0.1 * k)

    lazy = _steps(wash, t, f, w, prepare=False, feedback=measured)
    ahead = _steps(wash, t, f, w, prepare=True, feedback=measured)
    assert np.array_equal(lazy[0], ahead[0]) and np.array_equal(lazy[1], ahead[1])
    plain = _steps(wash, t, f, w, prepare=False)
    assert np.abs(plain[0][:, :6] - lazy[0][:, :6]).max() > 1e-3   # the feedback acts


def test_the_loop_prepares_after_every_frame_and_changes_no_result(langley):
    """Figure 6 loop (the benchmark's): one preparation per frame, the record of a loop
    whose washout never prepares."""
    from cueing.bench.mpc import profile_cues, run_profile

    t, f, w = (a[:150] for a in profile_cues("landing", DT))
    wash = MPCWashout(DT, platform=langley)
    res, _ = run_profile(langley, wash, (t, f, w), DT)
    assert len(wash.prepare_ms) == t.size
    wash.prepare = lambda: None
    bare, _ = run_profile(langley, wash, (t, f, w), DT)
    for name in ("cmd", "cmd_L", "act_L", "sim"):
        assert np.array_equal(res.signals[name], bare.signals[name]), name


def test_a_live_session_prepares_the_mpc_after_each_command(tmp_path):
    """``cueing live`` with the MPC washout against a scripted source on loopback: every
    engaged loop frame but the last is followed by a preparation (made after its datagram
    was sent), and every datagram stays inside the stroke."""
    from test_live_session import drive, source

    from cueing.live import LiveSession, RigReceiver
    from cueing.runs.config import config_from_dict

    rig = RigReceiver()
    cfg = config_from_dict({
        "name": "scripted_mpc", "output": {"plots": False}, "washout": {"type": "mpc"},
        "live": {"input": {"port": 0, "timeout": 0.25}, "output": {"port": rig.port},
                 "engage": {"speed": 0.9, "hold": 0.1, "fade": 0.3, "washout_settle": 0.2,
                            "auto_engage": True, "max_w_spread": 1.0}}})
    session = LiveSession(cfg)
    frames = []

    def receive():
        while (frame := rig.receive(5.0)) is not None:
            frames.append(frame)
            if "final" in frame.flags:
                return

    drive(session, source, receive, stop_at=80, gap=(0, 0))
    rig.close()
    wash = session.loop.washout
    assert isinstance(wash, MPCWashout) and session.record.error is None
    engaged = len(session.record.t)
    assert engaged >= 80
    assert len(wash.prepare_ms) >= engaged - 1 and len(wash.solve_ms) >= engaged
    lo, hi = session.platform.length_limits
    L = np.array([fr.lengths for fr in frames])
    assert L.size and np.all(L >= lo) and np.all(L <= hi)


def test_the_bench_counts_each_frames_preparation_with_its_step():
    """A frame's work is its step and the preparation made after the step before it (the
    first frame prepared itself); a run with a failed preparation gives none."""
    from types import SimpleNamespace

    from cueing.bench.mpc import _work_ms

    run = SimpleNamespace(solve_ms=[1.0, 2.0, 3.0], prepare_ms=[0.5, 0.25, 0.125])
    assert _work_ms(run) == [1.0, 2.5, 3.25]
    assert _work_ms(SimpleNamespace(solve_ms=[1.0, 2.0], prepare_ms=[0.5])) is None
