"""Issue 21, the MPC's part: the tilt rate as a constraint, the servo's bandwidth in the plan,
offline runs that do not depend on the machine's load, preview on the run path."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest
import yaml

from cueing.cli import main
from cueing.constants import G, SERVO_SPEC
from cueing.motion import MotionBase, ServoParams
from cueing.perception.rotation_cues import added_rotation
from cueing.platform import Platform
from cueing.washout.mpc import MPCWashout
from cueing.washout.mpc_servo import servo_error_coefficients

DT = 0.01


@pytest.fixture(scope="module")
def langley():
    return Platform.langley()


def test_added_rotation_is_the_distance_outside_the_aircrafts_interval():
    ws = np.array([[0.3, -0.1, 0.05], [0.1, 0.2, -0.2], [-0.4, 0.0, 0.0]])
    wa = np.array([[0.2, 0.1, 0.0], [0.2, 0.2, -0.3], [-0.1, 0.1, 0.0]])
    want = np.array([[0.1, -0.1, 0.05], [0.0, 0.0, 0.0], [-0.3, 0.0, 0.0]])
    np.testing.assert_allclose(added_rotation(ws, wa), want, atol=1e-15)


def test_servo_error_series_matches_the_servo_model(langley):
    """``c1 v + c2 a + c3 j`` of a smooth 1 Hz command is the tracking error of
    ``MotionBase`` (actual minus the command due), within 5 % of its peak; the coefficients
    are the closed forms of the module docstring."""
    servo = ServoParams.for_platform(langley)
    c1, c2, c3 = servo_error_coefficients(servo)
    wn = 2 * math.pi * servo.natural_frequency_hz                       # rad/s
    z, tau = servo.damping, servo.delay
    assert (c1, c2) == pytest.approx((-tau, tau ** 2 / 2 - 1 / wn ** 2), rel=1e-12)
    assert c3 == pytest.approx(-tau ** 3 / 6 + tau / wn ** 2 + 2 * z / wn ** 3, rel=1e-12)
    t = np.arange(600) * DT
    om, amp = 2 * math.pi * 1.0, 0.02
    x, v = amp * np.sin(om * t), amp * om * np.cos(om * t)
    a, j = -amp * om ** 2 * np.sin(om * t), -amp * om ** 3 * np.cos(om * t)
    cmd = langley.neutral_lengths + x[:, None]
    act = MotionBase(langley, DT, servo).run(cmd)      # act[k]: after the command of frame k
    err = (act - cmd)[200:, 0]
    pred = (c1 * v + c2 * a + c3 * j)[200:]
    assert np.abs(err - pred).max() <= 0.05 * np.abs(err).max()


def _surge_step(n=500):
    t = np.arange(n) * DT
    f = np.tile([0.0, 0.0, -G], (n, 1))
    f[t > 0.2, 0] = 2.0                                  # a sustained 2 m/s^2 surge
    return t, f, np.zeros((n, 3))


def test_tilt_rate_stays_below_its_limit_and_the_limit_binds(langley):
    t, f, w = _surge_step()
    limited = MPCWashout(DT, platform=langley).run(t, f, w)
    unlimited = MPCWashout(DT, {"tilt_rate_limit": 1.0}, platform=langley).run(t, f, w)
    free = MPCWashout(DT, {"tilt_rate_limit": 1.0, "false_rotation_fraction": 10.0},
                      platform=langley).run(t, f, w)
    lim = MPCWashout(DT).params.tilt_rate_limit
    theta_dot = np.abs(limited.velocity[:, 4])
    assert theta_dot.max() <= lim * (1 + 1e-6)           # the commanded pitch rate
    assert np.abs(limited.signals["tilt_rate"]).max() <= lim * (1 + 1e-6)
    # without it the MPC tilts faster (3.7 deg/s against 3): up to where its perceived
    # pitch rate would be a false cue (the perceived-rotation rows), without those faster
    assert np.abs(unlimited.velocity[:, 4]).max() > 1.15 * lim
    assert np.abs(free.velocity[:, 4]).max() > 2 * lim
    np.testing.assert_allclose(limited.signals["tilt_rate"][:, 1], limited.velocity[:, 4],
                               atol=1e-12)               # no aircraft rotation: all added


def test_servo_rows_keep_the_predicted_error_inside_the_spec(langley):
    """The MPC's plan on a sharp heave pulse: the predicted error of every executed frame
    within the bound; with a generous bound the same weights predict 2.6x the spec."""
    n = 300
    t = np.arange(n) * DT
    f = np.tile([0.0, 0.0, -G], (n, 1))
    f[(t > 0.2) & (t < 0.6), 2] -= 4.0
    servo = ServoParams.for_platform(langley)
    c1, c2, c3 = servo_error_coefficients(servo)

    def worst(params):
        res = MPCWashout(DT, params, platform=langley).run(t, f, np.zeros((n, 3)))
        acc = res.acceleration[:, 2]
        jerk = np.diff(np.concatenate([[0.0], acc])) / DT
        return np.abs(c1 * res.velocity[:, 2] + c2 * acc + c3 * jerk).max()

    sharp = {"weight_cue_f": (0.0, 0.0, 0.0), "weight_cue_w": (0.0, 0.0, 0.0),
             "weight_w": (100.0, 100.0, 100.0),        # the weights before issue 21,
             "reference_decay": (0.0,) * 6}            # and the cue held over the horizon
    assert worst(sharp) <= 0.9 * SERVO_SPEC[0] * (1 + 1e-6)
    assert worst({**sharp, "servo_spec_fraction": 10.0}) > 2 * SERVO_SPEC[0]
    assert worst({}) <= 0.9 * SERVO_SPEC[0] * (1 + 1e-6)


def _config(tmp_path, preview=False):
    cfg = {"name": "det", "dt": DT, "duration": 4.0, "aircraft": {"profile": "takeoff"},
           "washout": {"type": "mpc", "params": {"knots": 8, "preview": preview}}}
    path = tmp_path / f"det_{preview}.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path


def test_offline_run_is_byte_identical_beside_a_cpu_burning_process(tmp_path):
    cfg = _config(tmp_path)
    assert main(["run", str(cfg), "--out", str(tmp_path / "quiet"), "--quiet"]) == 0
    burner = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    try:
        assert main(["run", str(cfg), "--out", str(tmp_path / "loaded"), "--quiet"]) == 0
    finally:
        burner.kill()
        burner.wait()
    quiet = (tmp_path / "quiet" / "timeseries.csv").read_bytes()
    assert quiet == (tmp_path / "loaded" / "timeseries.csv").read_bytes()
    header = quiet.split(b"\n", 1)[0].decode().split(",")
    assert "iterations_count" in header and "tilt_rate_q" in header
    assert not [c for c in header if "solve_ms" in c]


def test_preview_on_the_run_path_changes_the_run(tmp_path):
    held, seen = _config(tmp_path), _config(tmp_path, preview=True)
    assert main(["run", str(held), "--out", str(tmp_path / "held"), "--quiet"]) == 0
    assert main(["run", str(seen), "--out", str(tmp_path / "seen"), "--quiet"]) == 0
    a = np.genfromtxt(tmp_path / "held" / "timeseries.csv", delimiter=",", names=True)
    b = np.genfromtxt(tmp_path / "seen" / "timeseries.csv", delimiter=",", names=True)
    assert np.abs(a["cmd_x"] - b["cmd_x"]).max() > 1e-3


def test_an_mpc_built_without_a_servo_respects_the_default_servo_params(langley):
    """The one servo description: without ``set_servo`` the QP's rows are those of
    ``ServoParams()``, and handing it ``ServoParams()`` changes nothing."""
    from cueing.washout.mpc_servo import ServoRows

    mpc = MPCWashout(DT, platform=langley)
    rows, qp = mpc.problem.servo_rows, mpc.problem
    want = ServoRows(qp.grid, ServoParams(), qp.params.servo_spec_fraction, rows.n)
    np.testing.assert_array_equal(rows.M, want.M)
    assert rows.coef == servo_error_coefficients(ServoParams())
    mpc.set_servo(ServoParams())
    np.testing.assert_array_equal(mpc.problem.servo_rows.M, want.M)
    mpc.set_servo(ServoParams(natural_frequency_hz=4.0))
    assert np.abs(mpc.problem.servo_rows.M - want.M).max() > 1e-6


def test_a_live_session_refuses_preview():
    from cueing.errors import ConfigError
    from cueing.live.session import LiveSession
    from cueing.runs import config_from_dict

    cfg = config_from_dict({"name": "live_preview", "dt": DT,
                            "washout": {"type": "mpc", "params": {"preview": True}}})
    with pytest.raises(ConfigError, match="preview"):
        LiveSession(cfg)
