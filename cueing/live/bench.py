"""``cueing bench live``: packet-to-command latency against a real JSBSim process, the frame
on arrival beside the fixed frame clock it replaces, measured in the same run.

Each round starts ``examples/live_jsbsim_source.py`` (JSBSim's c172p in real time, its
SOCKET output at ``rate`` Hz) and a :class:`~cueing.live.LiveSession` of the shipped JSBSim
live config (Langley base, classical washout, 60 Hz loop) with ``auto_engage``, cueing for
``seconds`` s; the rig datagrams go to a local sink.  The two frame modes alternate
(``clock``, ``arrival``, ``clock``, ...) so that both see the same machine.  Reported per mode:
latency median, p99, max (ms, from the listener's arrival stamp to the command sent), the
frames per second against ``1 / dt``, and the machine's load average.
"""

from __future__ import annotations

import os
import socket
import subprocess
import sys
from pathlib import Path

import numpy as np
import yaml

from ..runs.config import config_from_dict
from .session import LiveSession

__all__ = ["bench_live", "format_bench_live"]

ROOT = Path(__file__).resolve().parents[2]
CONFIG = ROOT / "configs" / "live" / "jsbsim_c172p.yaml"
SOURCE = ROOT / "examples" / "live_jsbsim_source.py"


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _round(mode: str, seconds: float, rate: float, washout: str = "classical") -> dict:
    """One session in ``mode`` with ``washout`` (a type at its defaults; ``classical``: the
    config's) against a fresh JSBSim process; its figures."""
    data = yaml.safe_load(CONFIG.read_text())
    if washout != data["washout"]["type"]:
        data["washout"] = {"type": washout}
    sink = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sink.bind(("127.0.0.1", 0))
    port = _free_port()
    live = data["live"]
    live["input"]["port"], live["output"]["port"] = port, sink.getsockname()[1]
    live["control"] = {"port": 0}
    live.update(frame=mode, duration=seconds)
    live["engage"].update(auto_engage=True, hold=0.1, fade=0.3, washout_settle=0.2)
    data["output"] = {"plots": False}
    session = LiveSession(config_from_dict(data, source=CONFIG))
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    jsb = subprocess.Popen([sys.executable, str(SOURCE), "--port", str(port), "--rate",
                            f"{rate:g}", "--duration", f"{seconds + 12:g}"], env=env,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        session.run()
    finally:
        jsb.kill()
        jsb.wait()
        sink.close()
    rec = session.record
    lat = np.array([v for v in rec.latency if not np.isnan(v)]) * 1e3
    engaged = sum(1 for row in rec.sent if int(row[1]) & 0xF == 3)
    sent = session.stats()["deadline"]
    return {"mode": mode, "samples": int(lat.size),
            "median_ms": float(np.median(lat)) if lat.size else None,
            "p99_ms": float(np.percentile(lat, 99)) if lat.size else None,
            "max_ms": float(lat.max()) if lat.size else None,
            "engaged_frames": engaged, "frames": sent["frames"],
            "frames_per_s": sent["frames_per_s"], "nominal_per_s": 1.0 / session.dt,
            "wake_us": sent.get("wake_us"), "compute_us": sent.get("compute_us"),
            "load": os.getloadavg()[0]}


def bench_live(seconds: float = 20.0, rounds: int = 2, rate: float = 120.0,
               washout: str = "classical") -> dict:
    """``rounds`` rounds of each mode, alternating; figures per mode and the ratios.
    ``washout``: ``classical`` (the shipped live config's), or a washout type at its
    defaults (``mpc``: its QP prepared after each sent command, docs/live.md)."""
    rows = []
    for _ in range(rounds):
        for mode in ("clock", "arrival"):
            rows.append(_round(mode, seconds, rate, washout))
    out = {"seconds": seconds, "rate_hz": rate, "washout": washout, "rounds": rows}
    for mode in ("clock", "arrival"):
        mine = [r for r in rows if r["mode"] == mode and r["median_ms"] is not None]
        out[mode] = {k: (float(np.median([r[k] for r in mine])) if mine else None)
                     for k in ("median_ms", "p99_ms", "max_ms")}
    c, a = out["clock"], out["arrival"]
    out["median_ratio_clock_to_arrival"] = (c["median_ms"] / a["median_ms"]
                                            if c["median_ms"] and a["median_ms"] else None)
    out["p99_ratio_clock_to_arrival"] = (c["p99_ms"] / a["p99_ms"]
                                         if c["p99_ms"] and a["p99_ms"] else None)
    out["target"] = "arrival: median <= 1 ms, p99 <= 2 ms"
    return out


def format_bench_live(result: dict) -> str:
    lines = [f"packet-to-command latency, JSBSim c172p at {result['rate_hz']:g} Hz, "
             f"{result.get('washout', 'classical')} washout, "
             f"{result['seconds']:g} s of cueing per round:"]
    for r in result["rounds"]:
        fmt = (lambda v: "-" if v is None else f"{v:.3f}")
        lines.append(f"  {r['mode']:8s} median {fmt(r['median_ms'])} ms  p99 {fmt(r['p99_ms'])} "
                     f"ms  max {fmt(r['max_ms'])} ms  ({r['samples']} samples, load "
                     f"{r['load']:.2f}); frames/s {r['frames_per_s']:.4f} for "
                     f"{r['nominal_per_s']:.4f} ({100 * (r['frames_per_s'] / r['nominal_per_s'] - 1):+.3f} %)")
    a, c = result["arrival"], result["clock"]
    if a["median_ms"] is not None and c["median_ms"] is not None:
        lines.append(f"arrival: median {a['median_ms']:.3f} ms, p99 {a['p99_ms']:.3f} ms "
                     f"(target <= 1 / <= 2); the frame clock {c['median_ms']:.3f} / "
                     f"{c['p99_ms']:.3f} ms: {result['median_ratio_clock_to_arrival']:.1f}x / "
                     f"{result['p99_ratio_clock_to_arrival']:.1f}x")
    return "\n".join(lines)
