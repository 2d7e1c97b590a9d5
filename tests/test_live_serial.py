"""The rig outputs over a real serial link: a socat pseudo-terminal pair, cueing writing one
end, a pyserial reader on the other decoding the bytes back per the documented template
spec (tests/template_spec.py) to within one count of the commanded lengths, for every
preset in configs/live/outputs/; a whole live session on the link (start string at the
engage, stop string once parked); and the port vanishing mid-session (socat killed): the
session parks and ends by itself, every command inside the limits, the errors counted."""

import json
import math
import os
import re
import shutil
import signal
import socket
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
import serial

from cueing.live import LiveSession, write_live_dir
from cueing.live.outputs import build_output
from cueing.live.serial_port import wire_time
from cueing.runs.build import build_platform
from cueing.runs.config import config_from_dict, load_config
from template_spec import physical, spec_stream

ROOT = Path(__file__).resolve().parents[1]
PRESETS = sorted((ROOT / "configs" / "live" / "outputs").glob("*.yaml"))

if shutil.which("socat") is None:
    if os.environ.get("CI"):
        raise RuntimeError("socat is missing on CI: .ci/run installs it (apt-get install socat)")
    pytestmark = pytest.mark.skip(reason="socat is not installed (apt-get install socat); "
                                         "CI installs it and runs these tests")


class PtyPair:
    """``socat -d -d pty,raw,echo=0 pty,raw,echo=0``: two linked pseudo-terminals."""

    def __init__(self):
        self.proc = subprocess.Popen(["socat", "-d", "-d", "pty,raw,echo=0",
                                      "pty,raw,echo=0"], stderr=subprocess.PIPE, text=True)
        names, deadline = [], time.monotonic() + 10.0
        while len(names) < 2 and time.monotonic() < deadline:
            line = self.proc.stderr.readline()
            names += re.findall(r"PTY is (/dev/pts/\d+)", line)
        assert len(names) == 2, "socat gave no pty pair"
        self.a, self.b = names
        self.reader = serial.Serial(self.b, 115200, timeout=0.05)

    def read_all(self, quiet=0.3, limit=10.0):
        """Everything on the reader's end until ``quiet`` s pass with nothing (bounded)."""
        data, last, deadline = bytearray(), time.monotonic(), time.monotonic() + limit
        while time.monotonic() - last < quiet and time.monotonic() < deadline:
            chunk = self.reader.read(65536)
            if chunk:
                data += chunk
                last = time.monotonic()
        return bytes(data)

    def kill(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            self.proc.wait(timeout=5)

    def close(self):
        self.reader.close()
        self.kill()


@pytest.fixture
def pty():
    pair = PtyPair()
    yield pair
    pair.close()


def serial_version(path, device, **serial_extra):
    """A preset's config, on ``device`` (a UDP preset moved onto the serial link)."""
    cfg = load_config(path)
    data = cfg.model_dump(mode="python", exclude_none=True)
    out = data["live"]["output"]
    out.update(kind="serial", serial={**out.get("serial", {}), "device": device,
                                      "open_delay": 0.0, **serial_extra})
    for key in ("host", "port"):
        out.pop(key, None)
    return config_from_dict(data)


def leg_spec(cfg, platform, i):
    """(lo, hi, c_lo, c_hi) of leg i, read from the config as the spec says."""
    t = cfg.live.output.template
    axis = getattr(t.axes, f"L{i + 1}")
    lo, hi = axis.range if axis and axis.range else platform.length_limits
    bits = axis.bits if axis and axis.bits else t.bits
    c_lo, c_hi = axis.counts if axis and axis.counts else (0, 2 ** bits - 1)
    return lo, hi, c_lo, c_hi


def match_in_order(frames, commands, cfg, platform):
    """Each decoded frame is a later command than the one before (the writer may supersede,
    never reorder); returns the worst error in counts."""
    specs = [leg_spec(cfg, platform, i) for i in range(6)]
    worst, j = 0.0, 0
    for fr in frames:
        while j < len(commands):
            err = max(abs(physical(fr[f"L{i + 1}"], *specs[i]) - commands[j][i])
                      / abs((specs[i][1] - specs[i][0]) / (specs[i][3] - specs[i][2]))
                      for i in range(6))
            j += 1
            if err <= 0.5 + 1e-6:
                worst = max(worst, err)
                break
        else:
            raise AssertionError(f"frame {fr} matches no later command")
    return worst


@pytest.mark.parametrize("path", PRESETS, ids=[p.stem for p in PRESETS])
def test_every_preset_round_trips_over_a_pty(path, pty):
    cfg = serial_version(path, pty.a)
    platform = build_platform(cfg)
    out = build_output(cfg.live.output, platform, cfg.dt)
    out.open()
    rng = np.random.default_rng(abs(hash(path.stem)) % 2 ** 32)
    lo, hi = platform.length_limits
    commands = np.vstack([rng.uniform(lo, hi, size=(300, 6)), [[lo] * 6, [hi] * 6]])
    for k, L in enumerate(commands):
        out.send(k, k * cfg.dt, 0, L, L - platform.neutral_lengths)
        time.sleep(0.0005)
    out.close()
    t = cfg.live.output.template
    frames, rest = spec_stream(pty.read_all(), t.frame, t.encoding, t.bits, t.byte_order)
    stats = out.stats()
    assert rest == b"" and len(frames) == stats["writes"] > 100
    assert stats["writes"] + stats["superseded"] == len(commands)
    worst = match_in_order(frames, commands, cfg, platform)
    assert worst <= 0.5 + 1e-6                             # rounding: half a count at most
    assert stats["send_errors"] == 0 and stats["fault"] is None
    # the wire time at the preset's baud (what a real UART adds per frame)
    per_frame = wire_time(stats["frame_bytes"], cfg.live.output.serial)
    assert per_frame == pytest.approx(stats["frame_bytes"] * 10 / cfg.live.output.serial.baud)
    print(f"{path.stem}: {len(frames)} frames, worst {worst:.3f} counts, "
          f"{stats['frame_bytes']} B/frame = {per_frame * 1e3:.3f} ms at "
          f"{cfg.live.output.serial.baud} baud; write {stats['write_ms']}")


def source(session, done, seconds=30.0):
    """JSBSim-like lines at 50 Hz until ``done`` (bounded)."""
    out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    deadline = time.monotonic() + seconds
    while session.input is None and time.monotonic() < deadline:
        time.sleep(0.005)
    k = 0
    while time.monotonic() < deadline and not done.is_set():
        t = k * 0.02
        out.sendto(f"{t:.6f},{3 * math.sin(2 * t):.6f},{2 * math.cos(3 * t):.6f},"
                   f"{-32.174:.6f},{0.2 * math.sin(4 * t):.6f},0.0,0.05\n".encode(),
                   ("127.0.0.1", session.input.port))
        k += 1
        time.sleep(0.02)
    out.close()


def live_session(device, **output):
    cfg = serial_version(PRESETS[[p.stem for p in PRESETS].index("simhub_generic_serial")],
                         device)
    data = cfg.model_dump(mode="python", exclude_none=True)
    data["live"]["output"]["template"].update(start="HELLO\\n", stop="BYE\\n")
    data["live"]["output"].update(output)
    data["live"].update(input={"port": 0}, control={"enabled": False},
                        engage={"speed": 0.9, "hold": 0.1, "fade": 0.3,
                                "washout_settle": 0.3, "auto_engage": True,
                                "max_w_spread": 1.0})
    data.update(output={"plots": False}, name="serial")
    return LiveSession(config_from_dict(data))


def run_with(session, action):
    from test_live_session import drive

    drive(session, source, action)


def test_a_session_on_the_serial_link(pty, tmp_path):
    session = live_session(pty.a)

    def stop_after_cueing():
        deadline = time.monotonic() + 30
        while len(session.record.t) < 60 and time.monotonic() < deadline:
            time.sleep(0.01)
        session.stop()

    run_with(session, stop_after_cueing)
    data = pty.read_all()
    assert data.startswith(b"HELLO\n") and data.endswith(b"BYE\n")
    t = session.live.output.template
    frames, rest = spec_stream(data[6:-4], t.frame, t.encoding, t.bits)
    assert rest == b""
    rows = np.array(session.record.sent)[:, 2:]
    ev = session.record.events
    assert [e["to"] for e in ev] == ["engaging", "engaged", "parking", "parked"]
    first, last = (int(round(e["t"] / session.dt)) for e in (ev[0], ev[-1]))
    # commands only between the engage and the park (the start string's promise)
    assert match_in_order(frames, rows[first:last + 1], session.cfg, session.platform) <= 0.5
    assert len(frames) + session.output.stats()["superseded"] == last + 1 - first
    assert session.stats()["output"]["send_errors"] == 0
    _, folder = write_live_dir(session, tmp_path / "run")
    summary = json.loads((folder / "summary.json").read_text())["live"]["output"]
    assert summary["kind"] == "serial" and summary["device"] == pty.a
    assert summary["starts"] == summary["stops"] == 1 and summary["writes"] == len(frames) + 2


def test_the_port_vanishing_mid_session_parks_and_ends(pty):
    session = live_session(pty.a)

    def kill_while_cueing():
        deadline = time.monotonic() + 30
        while len(session.record.t) < 40 and time.monotonic() < deadline:
            time.sleep(0.01)
        pty.kill()

    t0 = time.monotonic()
    run_with(session, kill_while_cueing)
    assert time.monotonic() - t0 < 40                      # ended by itself
    rec, ev = session.record, session.record.events
    lost = [e for e in ev if "rig output lost" in e["reason"]]
    assert lost and lost[0]["from"] == "engaged" and lost[0]["to"] == "parking"
    assert ev[-1]["to"] == "parked" and session.operator.finished
    assert rec.send_errors >= session.live.output.max_errors
    stats = session.stats()["output"]
    assert stats["fault"].startswith("3 writes failed in a row")
    L = np.array(rec.sent)[:, 2:]
    lo, hi = session.platform.length_limits
    assert L.min() >= lo and L.max() <= hi                 # never a wild command
    v = np.abs(np.diff(L, axis=0)) / session.dt
    assert v.max() <= session.vmax * (1 + 1e-9)
