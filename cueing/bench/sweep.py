"""``cueing bench sweep``: batched case-frames per second against cases run one by one.

Measured in one process, one BLAS thread: ``cases`` cases of one washout on the Langley
base, each with its own random parameters (classical, the default: surge, heave and pitch
corners, gains, the tilt-rate limit, so different filter matrices in every case; adaptive:
the channels' damping, stiffness and washout rates, cost weights, adaptation rates and the
recovery, so every case adapts its own gains) and its own cues (a 60 s
sum-of-sines flight at 60 Hz, seeded per case), stepped through the Figure 6 loop as
batches of ``batch`` cases (:class:`cueing.motion.batch.BatchLoop`); and a sample of
``serial`` of the same cases run one after another with their own loops, before and after
the batches (the mean of both, against the machine's drift).  Blocks are built before the
clocks start (the same for both); each batched run includes every case's start.
"""

from __future__ import annotations

import os
import time

import numpy as np

from ..errors import ConfigError
from ..motion.batch import BatchLoop
from ..runs.build import build_loop, build_platform
from ..runs.config import config_from_dict
from .loop import _flight
from .targets import target_mark

__all__ = ["bench_sweep", "format_bench_sweep", "TARGETS", "WASHOUTS"]

#: The target of the sweeps issue: 1000 cases of a 60 s, 60 Hz profile.
TARGETS = {"speedup_vs_serial": (">=", 20.0)}


def _classical(rng):
    return {"surge": {"wn": float(rng.uniform(0.5, 1.5)), "gain": float(rng.uniform(0.4, 0.8))},
            "heave": {"wn": float(rng.uniform(0.7, 2.0))},
            "pitch": {"wn": float(rng.uniform(0.5, 1.5))},
            "tilt": {"rate_limit": float(rng.uniform(0.04, 0.08))}}


def _adaptive(rng):
    u = rng.uniform
    return {"surge": {"d": float(u(2.0, 3.0)), "e": float(u(1.2, 2.0)),
                      "p": {"rate": float(u(5.0, 15.0))}},
            "sway": {"d": float(u(2.0, 3.0)), "W_x": float(u(2.0, 4.0))},
            "heave": {"e": float(u(3.0, 5.0)), "p": {"rate": float(u(5.0, 15.0))}},
            "pitch": {"c": float(u(0.4, 0.6)), "k": {"rate": float(u(0.001, 0.004))}},
            "roll": {"c": float(u(0.4, 0.6)), "W_theta": float(u(5.0, 15.0))},
            "yaw": {"c": float(u(0.2, 0.4))}, "recovery": float(u(0.01, 0.05))}


#: The washouts the bench can sweep: their parameters drawn per case.
WASHOUTS = {"classical": _classical, "adaptive": _adaptive}


def _case_configs(cases, dt, seed, washout="classical"):
    rng = np.random.default_rng(seed)
    draw = WASHOUTS[washout]
    return [config_from_dict({"dt": dt, "washout": {"type": washout, "params": draw(rng)}})
            for _ in range(cases)]


def _serial(loops, cues):
    t0 = time.perf_counter()
    for lp, (t, f, w) in zip(loops, cues):
        lp.run(t, f, w)
    return time.perf_counter() - t0


def bench_sweep(cases: int = 1000, seconds: float = 60.0, dt: float = 1.0 / 60.0,
                batch: int = 1000, serial: int = 20, seed: int = 0,
                washout: str = "classical") -> dict:
    """Case-frames per second of the batched loop and of cases one by one (same run), for
    cases of ``washout`` (a key of :data:`WASHOUTS`; else a ConfigError naming it)."""
    from threadpoolctl import threadpool_limits

    if washout not in WASHOUTS:
        raise ConfigError(f"found {washout!r}; expected one of {', '.join(WASHOUTS)} (the "
                          "washouts the batched loop runs)", key="bench sweep --washout",
                          value=washout)

    with threadpool_limits(1):
        cfgs = _case_configs(cases, dt, seed, washout)
        platform = build_platform(cfgs[0])
        t0 = time.perf_counter()
        loops = [build_loop(c, platform) for c in cfgs]
        build_s = time.perf_counter() - t0
        cues = [_flight(dt, seconds / 60.0, seed + 1 + i) for i in range(cases)]
        n = cues[0][0].size
        k = min(serial, cases)
        serial_s = _serial([build_loop(c, platform) for c in cfgs[:k]], cues[:k])
        wall = 0.0
        for start in range(0, cases, batch):
            idx = range(start, min(start + batch, cases))
            F = np.stack([cues[i][1] for i in idx])
            W = np.stack([cues[i][2] for i in idx])
            t1 = time.perf_counter()
            recs = BatchLoop([loops[i] for i in idx]).run(cues[0][0], F, W)
            wall += time.perf_counter() - t1
            del recs
        serial_s = 0.5 * (serial_s + _serial([build_loop(c, platform) for c in cfgs[:k]],
                                             cues[:k]))
    batched = cases * n / wall
    per_case = k * n / serial_s
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else None
    return {"washout": washout, "cases": cases, "frames_per_case": int(n), "dt": dt,
            "batch": batch, "serial_sample": k, "case_frames_per_s_batched": batched,
            "case_frames_per_s_serial": per_case, "speedup_vs_serial": batched / per_case,
            "batched_wall_s": wall, "serial_frame_us": 1e6 * serial_s / (k * n),
            "batched_case_frame_us": 1e6 * wall / (cases * n), "build_s_per_case": build_s / cases,
            "load_average_1min": load, "cpu_count": os.cpu_count()}


def format_bench_sweep(r: dict) -> str:
    lines = [f"Batched Figure 6 loop: {r['cases']} {r['washout']}-washout cases x "
             f"{r['frames_per_case']} frames at {1 / r['dt']:.0f} Hz, batches of {r['batch']}; "
             f"serial: {r['serial_sample']} of the cases one by one"]
    for key, label in (("case_frames_per_s_batched", "case-frames/s, batched"),
                       ("case_frames_per_s_serial", "case-frames/s, one by one"),
                       ("speedup_vs_serial", "speedup vs one by one"),
                       ("batched_case_frame_us", "us per case-frame, batched"),
                       ("serial_frame_us", "us per frame, one by one"),
                       ("build_s_per_case", "building a case's blocks, s (not timed above)"),
                       ("load_average_1min", "load average (1 min) at the end")):
        mark = target_mark(TARGETS, key, r[key])
        value = r[key]
        lines.append(f"  {label:48s} {value:12.4g}{mark}" if value is not None else
                     f"  {label:48s} {'n/a':>12s}")
    if r.get("load_average_1min") and r["cpu_count"] and \
            r["load_average_1min"] > r["cpu_count"]:
        lines.append(f"  note: the load average {r['load_average_1min']:.1f} exceeds the "
                     f"{r['cpu_count']} cores: CPU contended, figures are noisy")
    return "\n".join(lines)
