"""cueing.live.LiveSession against a scripted JSBSim-format source on loopback: engage from
the settled base, telemetry loss and return, stop, park; the folder it writes; and the
replay of its recorded cues through ``cueing run``: the same commanded lengths to 1e-9."""

import json
import math
import socket
import threading
import time

import numpy as np
import pytest

from cueing.live import LiveSession, RigReceiver, write_live_dir
from cueing.live.engage import F_REST
from cueing.live.rig_protocol import FLAGS
from cueing.runs import simulate
from cueing.runs.config import config_from_dict

FT = 0.3048


def source(session, done, stop_at=150, gap=(60, 110), gain=None):
    """JSBSim-like lines at 50 Hz until ``done``: a gap while the engaged frame count is
    inside ``gap``; stops the session (as Ctrl-C would) at ``stop_at`` engaged frames.
    Bounded: 30 s."""
    out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    deadline = time.monotonic() + 30.0
    while session.input is None and time.monotonic() < deadline:
        time.sleep(0.005)
    addr = ("127.0.0.1", session.input.port)
    k, gained = 0, False
    while time.monotonic() < deadline and not done.is_set():
        engaged = len(session.record.t)
        if engaged >= stop_at:
            session.stop()
        if engaged >= 120 and not gained and gain is not None:
            session.command(gain)
            gained = True
        if not gap[0] <= engaged < gap[1]:
            t = k * 0.02
            out.sendto(f"{t:.6f},{4 * math.sin(2 * t):.6f},{2 * math.cos(3 * t):.6f},"
                       f"{-32.174 - 3 * math.sin(t):.6f},{0.2 * math.sin(4 * t):.6f},"
                       f"{0.1 * math.sin(2 * t):.6f},0.05\n".encode(), addr)
        k += 1
        time.sleep(0.02)
    out.close()


def drive(session, feed, *others, **feed_kwargs):
    """Run ``session`` with ``feed(session, done, **feed_kwargs)`` (a source that sends
    until ``done``) and the callables ``others`` on threads beside it; each bounded."""
    done = threading.Event()
    threads = [threading.Thread(target=feed, args=(session, done), kwargs=feed_kwargs)]
    threads += [threading.Thread(target=f) for f in others]
    for th in threads:
        th.start()
    session.run()
    done.set()
    for th in threads:
        th.join(timeout=30)


@pytest.fixture(scope="module")
def session_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("live")
    rig = RigReceiver()
    cfg = config_from_dict({
        "name": "scripted", "output": {"plots": False}, "servo": {"delay": 0.012},
        "live": {"input": {"port": 0, "timeout": 0.25}, "output": {"port": rig.port},
                 "control": {"port": 0},
                 "engage": {"speed": 0.9, "hold": 0.1, "fade": 0.3,
                            "washout_settle": 0.3, "auto_engage": True,
                            "max_w_spread": 1.0},
                 "intensity": {"fx": 0.5, "q": 0.0, "master": 0.8, "ramp": 0.2}}})
    session = LiveSession(cfg)
    frames = []

    def receive():
        while True:
            frame = rig.receive(5.0)
            if frame is None:
                return
            frames.append(frame)
            if "final" in frame.flags:
                return

    drive(session, source, receive, gain="gain fy 0")
    rig.close()
    result, folder = write_live_dir(session, out)
    return session, frames, result, folder


def test_every_frame_reaches_the_rig_inside_the_stroke(session_run):
    session, frames, _, _ = session_run
    assert len(frames) == len(session.record.sent) > 300
    assert [f.seq for f in frames] == list(range(len(frames)))
    L = np.array([f.lengths for f in frames])
    lo, hi = session.platform.length_limits
    assert L.min() >= lo and L.max() <= hi
    v = np.diff(L, axis=0) / session.dt
    assert np.abs(v).max() <= session.vmax * (1 + 1e-9)      # the rate limit, every frame
    phases = [f.phase for f in frames]
    order = [p for i, p in enumerate(phases) if i == 0 or phases[i - 1] != p]
    assert order == ["settled", "rising", "neutral", "engaged", "returning", "settling",
                     "settled"]
    assert frames[-1].flags == {"final"}
    np.testing.assert_allclose(L[0], lo, atol=0)
    np.testing.assert_allclose(L[-1], lo, atol=1e-4)          # parked on the settled base


def test_telemetry_loss_fades_to_rest_and_resumes(session_run):
    session, _, result, _ = session_run
    rec = session.record
    lost = np.array([bool(s & FLAGS["telemetry_lost"]) for s in rec.status])
    weight = np.asarray(rec.weight)
    fed = np.asarray(rec.fed)
    assert rec.telemetry_losses == 1
    runs = np.flatnonzero(np.diff(lost.astype(int)))          # start and end of the loss
    start, end = runs[0] + 1, runs[1] + 1
    assert (end - start) * session.dt > 0.3
    at_rest = np.flatnonzero(weight[start:end] == 0.0) + start
    assert at_rest.size > 5                                   # faded out within the loss
    np.testing.assert_array_equal(fed[at_rest, :3], np.tile(F_REST, (at_rest.size, 1)))
    np.testing.assert_array_equal(fed[at_rest, 3:], 0.0)
    assert weight[end:].max() == 1.0                          # back in after the loss
    assert np.all(np.abs(np.diff(weight)) <= session.dt / 0.3 * math.pi / 2 + 1e-12)
    # the flag is the age of the held sample against input.timeout, frame by frame, and the
    # summary counts exactly the flagged frames
    age = np.asarray(rec.age)
    np.testing.assert_array_equal(lost, age >= 0.25)
    stats = session.stats()["telemetry"]
    assert stats["lost_s"] == pytest.approx(lost.sum() * session.dt, abs=1e-12)
    assert stats["losses"] == 1 and stats["park_after_s"] == 1.0


def test_the_park_settles_the_washout_for_its_stated_time(session_run):
    """engage.washout_settle = 0.3 s: after the fade-out, ceil(0.3 / dt) loop frames fed
    the cues of rest (weight 0, flag stopping: 18 frames of 1/60 s), then the return ramp."""
    session, frames, _, _ = session_run
    rec = session.record
    stopping = np.array([bool(s & FLAGS["stopping"]) for s in rec.status])
    weight = np.asarray(rec.weight)
    rest = stopping & (weight == 0.0)
    assert rest[-1] and np.all(rest[np.argmax(rest):])        # one run, to the loop's end
    assert rest.sum() == math.ceil(0.3 / session.dt - 1e-9)
    np.testing.assert_array_equal(np.asarray(rec.fed)[rest, :3], np.tile(F_REST, (rest.sum(), 1)))
    first_return = next(i for i, f in enumerate(frames) if f.phase == "returning")
    assert frames[first_return - 1].phase == "engaged"


def test_folder_and_summary(session_run):
    session, _, result, folder = session_run
    for name in ("timeseries.csv", "summary.json", "config.yaml", "recorded_cues.csv",
                 "replay.yaml", "sent.csv"):
        assert (folder / name).exists(), name
    summary = json.loads((folder / "summary.json").read_text())
    live = summary["live"]
    assert live["frames"]["sent"] == len(session.record.sent)
    assert live["input"]["accepted"] > 50 and live["input"]["dropped_total"] == 0
    for key in ("median", "p99", "max"):
        assert 0 < live["latency_ms"][key] < 1000
    assert live["deadline"]["frames"] == live["frames"]["sent"]
    header = (folder / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert {"rx_fx", "live_weight", "live_latency", "cmd_L1", "est_theta"} <= set(header)
    assert summary["frames"] == len(session.record.t)


def test_replay_gives_the_same_commanded_lengths(session_run):
    session, _, result, folder = session_run
    replay = simulate(folder / "replay.yaml")
    assert replay.error is None
    assert replay.t.size == result.t.size
    diff = np.abs(replay["cmd_L"] - result["cmd_L"]).max()
    assert diff <= 1e-9, diff
    # and what the rig was sent (sent.csv, 17 digits) is that command
    sent = np.loadtxt(folder / "sent.csv", delimiter=",", skiprows=1)
    engaged = sent[sent[:, 1] == 3]
    assert np.abs(engaged[:, 3:] - replay["cmd_L"]).max() <= 1e-9


def test_cli_live_needs_a_live_section(tmp_path, capsys):
    from cueing.cli import main

    path = tmp_path / "plain.yaml"
    path.write_text("name: plain\n")
    assert main(["live", str(path)]) == 2
    assert "plain.yaml: live: expected a 'live:' section" in capsys.readouterr().err
    live = tmp_path / "live.yaml"
    live.write_text("live: {input: {port: 0}}\n")
    assert main(["live", str(live), "--duration", "-1"]) == 2
    assert "--duration: found -1.0; expected a positive number" in capsys.readouterr().err


def test_a_busy_port_is_a_config_error(tmp_path):
    from cueing.errors import ConfigError
    from cueing.live.inputs import CueInput, JSBSimDecoder, PacketChecks

    with CueInput(JSBSimDecoder(), PacketChecks()) as first:
        with pytest.raises(ConfigError, match=f"live.input: cannot listen on 127.0.0.1:"
                                              f"{first.port}"):
            CueInput(JSBSimDecoder(), PacketChecks(), port=first.port)


def test_ctrl_c_parks_and_a_second_is_the_e_stop(tmp_path):
    """Two SIGINTs while engaged: the E-stop (braking at the acceleration limit), held until
    reset; then the park the first asked for, and the session ends."""
    import os
    import signal

    rig = RigReceiver()
    cfg = config_from_dict({
        "name": "estop", "output": {"plots": False},
        "live": {"input": {"port": 0}, "output": {"port": rig.port}, "control": {"port": 0},
                 "engage": {"speed": 0.9, "hold": 0.1, "fade": 0.2, "auto_engage": True,
                            "max_w_spread": 1.0}}})
    session = LiveSession(cfg)
    done = threading.Event()
    answers = []

    def operator():
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and session.operator.state != "engaged":
            time.sleep(0.01)
        time.sleep(0.3)
        os.kill(os.getpid(), signal.SIGINT)                   # (two at once would be one)
        while time.monotonic() < deadline and session.operator.state != "parking":
            time.sleep(0.01)
        os.kill(os.getpid(), signal.SIGINT)
        while time.monotonic() < deadline and session.operator.state != "stopping":
            time.sleep(0.01)
        time.sleep(0.5)                                       # braked to rest by now
        session.command("reset", reply=answers.append)

    threads = [threading.Thread(target=source, args=(session, done),
                                kwargs={"stop_at": 10 ** 6, "gap": (0, 0)}),
               threading.Thread(target=operator)]
    for th in threads:
        th.start()
    try:
        session.run()
    finally:
        done.set()
        for th in threads:
            th.join(timeout=30)
        rig.close()
    events = [(e["from"], e["to"], e["by"]) for e in session.record.events]
    assert ("engaged", "parking", "safety") in events
    assert ("parking", "stopping", "operator") in events
    assert ("stopping", "parking", "operator") in events and answers == ["ok parking"]
    assert session.operator.state == "parked" and session.operator.finished
    sent = np.array(session.record.sent)
    phases = sent[:, 1].astype(int) & 0xF
    estop = np.flatnonzero(phases == 7)
    L = sent[:, 2:]
    v = np.diff(L[estop[0] - 2:estop[-1] + 1], axis=0) / session.dt
    assert np.abs(np.diff(v, axis=0)).max() <= session.amax * session.dt * (1 + 1e-9)
    assert np.abs(v[-10:]).max() == 0.0                       # at rest before the reset
    after = set((phases[estop[-1] + 1:]).tolist())            # the park after the reset runs
    assert after <= {4, 5, 0} and 4 in after                  # from where the stop left it:
    #                                         returning, settling, settled; never the old loop


def test_the_per_axis_gains_scale_the_cues_before_the_washout(session_run):
    """fed = fade(intensity(rx)): at full weight, f = f_rest + master g_f (rx_f - f_rest) and
    w = master g_w rx_w (fx 0.5, q 0, master 0.8); the live 'gain fy 0' fades g_fy from 1
    to 0 over the 0.2 s ramp, never by more than dt / ramp a frame."""
    session, _, _, _ = session_run
    rec = session.record
    rx, fed, weight = np.asarray(rec.rx), np.asarray(rec.fed), np.asarray(rec.weight)
    full = weight == 1.0
    assert full.sum() > 30
    rest = np.concatenate([F_REST, np.zeros(3)])
    gains = np.array([0.5, np.nan, 1.0, 1.0, 0.0, 1.0]) * 0.8
    for axis in (0, 2, 3, 4, 5):
        np.testing.assert_allclose(fed[full, axis] - rest[axis],
                                   gains[axis] * (rx[full, axis] - rest[axis]), atol=1e-12)
    seen = full & (np.abs(rx[:, 1]) > 0.2)
    g_fy = fed[seen, 1] / (0.8 * rx[seen, 1])
    assert g_fy[0] == pytest.approx(1.0, abs=1e-12) and g_fy[-1] == pytest.approx(0.0, abs=1e-12)
    steps = np.diff(np.flatnonzero(seen))
    assert np.all(np.diff(g_fy) <= 1e-12)                            # only down, to 0
    assert np.all(-np.diff(g_fy) <= steps * session.dt / 0.2 + 1e-9)  # a fade, not a step


def test_a_paused_source_fades_the_cues_out_before_its_samples_grow_old(tmp_path):
    """pause_after 0.1 s < timeout 0.5 s: a source repeating its time (paused, still
    sending) pauses the session at 0.1 s, and the cues are at rest one fade (0.3 s) later,
    while the held sample is still fresh; time moving again fades them back in."""
    rig = RigReceiver()
    cfg = config_from_dict({
        "name": "pause", "output": {"plots": False},
        "live": {"input": {"port": 0, "timeout": 0.5, "pause_after": 0.1},
                 "output": {"port": rig.port}, "control": {"port": 0},
                 "engage": {"speed": 0.9, "hold": 0.1, "fade": 0.3, "auto_engage": True,
                            "max_w_spread": 1.0, "washout_settle": 0.1}}})
    session = LiveSession(cfg)
    done = threading.Event()

    def paused_source():
        out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        deadline = time.monotonic() + 40.0
        while session.input is None and time.monotonic() < deadline:
            time.sleep(0.005)
        addr, k, t = ("127.0.0.1", session.input.port), 0, 0.0
        while time.monotonic() < deadline and not done.is_set():
            engaged = len(session.record.t)
            if engaged >= 260:
                session.stop()
            if not 60 <= engaged < 150:                      # frozen in between
                t = k * 0.02
            out.sendto(f"{t:.6f},{4 * math.sin(2 * t):.6f},0,-32.174,0.1,0,0\n".encode(), addr)
            k += 1
            time.sleep(0.02)
        out.close()

    th = threading.Thread(target=paused_source)
    th.start()
    try:
        session.run()
    finally:
        done.set()
        th.join(timeout=30)
        rig.close()
    rec = session.record
    phase = np.array(rec.status) & 0xF
    paused = np.flatnonzero(phase == 6)
    assert paused.size > 40 and np.all(np.diff(paused) == 1)   # one pause
    weight = np.asarray(rec.weight)
    n_fade = math.ceil(0.3 / session.dt) + 1
    assert weight[paused[0] + n_fade:paused[-1] + 1].max() == 0.0   # at rest within a fade
    age = np.asarray(rec.age)[paused[0] + n_fade]
    assert age < 0.5                                          # ... before the sample went stale
    assert not any(s & FLAGS["telemetry_lost"] for s in np.array(rec.status)[paused])
    assert weight[paused[-1] + 1:].max() == 1.0               # faded back in
    assert [e["to"] for e in rec.events][:4] == ["engaging", "engaged", "paused", "engaged"]
