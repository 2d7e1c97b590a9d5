"""``cueing bench mpc``: the MPC washout against the classical one and an Opti + ipopt baseline.

In one process, at ``dt`` = 0.01 s on the Langley base, for every benchmark profile
(takeoff, landing, turn, pitch doublet, engine failure, turbulence, the JSBSim c172p
takeoff):

1. the Figure 6 loop of the default run (the servo-rate stage at ``SERVO_SPEC_FRACTION``,
   limiter with a 0.01 m margin, 8 Hz servo with a 5 ms delay, one-iteration inverse,
   feedback) with the MPC washout, paced in real time by
   default: the wall time of every washout step (the feedback phase of the real-time
   iteration: cues in, command out) and of the preparation the loop makes between frames
   (:meth:`~cueing.washout.mpc.MPCWashout.prepare`; ``work_ms_*``: the two per frame),
   fallbacks, predicted or executed lengths outside the stroke, limiter interventions and
   the cueing metrics;
2. the same loop with the classical washout (SIMONA set) for the perceived-motion RMS error;
3. on the first profile, ``baseline_frames`` frames from ``baseline_start`` (the takeoff's
   thrust build-up) of the straightforward formulation of the same problem (CasADi Opti +
   ipopt, exact lengths and cues, warm-started) open loop, and of the real-time iteration
   on the same frames (``solve_ms_median_baseline_frames``, ``speedup_same_frames``).

``score_ratio_vs_classical`` is the MPC's perception-threshold score over the classical
washout's: per profile the combined score (the RMS over the six axes of each axis's RMS cue
error in multiples of its perception threshold, dimensionless; the run's
``metrics.perceptual.combined``, :mod:`cueing.perception.thresholds`), and over all profiles
the sum of those dimensionless scores.  The per-axis perceived RMS errors (``rms_mpc``,
``rms_classical``; m/s^2 and rad/s) are reported per axis and never summed.  See
``docs/mpc.md``.
"""

from __future__ import annotations

import time

import numpy as np

import aircraft

from ..constants import SERVO_SPEC_FRACTION
from ..motion import Figure6Loop, Limiter, MotionBase, ServoParams, ServoRate
from ..platform import InverseTransformation, Platform
from ..runs.plots import compare_figure, lengths_figure
from ..runs.result import build_result
from ..washout import ClassicalWashout
from ..washout.mpc import MPCParams, MPCWashout

__all__ = ["bench_mpc", "format_bench_mpc", "PROFILES", "TARGETS", "run_profile",
           "check_profiles"]

PROFILES = ("takeoff", "landing", "turn", "pitch_doublet", "engine_failure", "turbulence",
            "jsbsim_c172p_takeoff")

#: Targets on the 2-core machine with nothing else running (dt = 0.01 s, horizon >= 2 s):
#: issue 21's step times (the MPC issue's were 5 and 10 ms), the MPC issue's cues and limits.
TARGETS = {"solve_ms_median": ("<=", 2.0), "solve_ms_p99": ("<=", 5.0),
           "score_ratio_vs_classical": ("<", 0.8), "limit_violations": ("==", 0),
           "limiter_interventions": ("==", 0)}


def check_profiles(names) -> list:
    """``names`` (a comma-separated str or a sequence) as a list of benchmark profiles;
    ValueError naming the unknown ones and the allowed :data:`PROFILES`."""
    names = [n.strip() for n in names.split(",")] if isinstance(names, str) else list(names)
    unknown = [n for n in names if n not in PROFILES]
    if unknown or not names:
        raise ValueError(f"profiles: found {unknown or names}; expected some of "
                         f"{', '.join(PROFILES)}")
    return names


def profile_cues(name: str, dt: float):
    """(t, f, w) of a benchmark profile at ``dt``."""
    if name == "jsbsim_c172p_takeoff":
        spec = {"model": "c172p", "maneuver": "takeoff",
                "params": {"hold": 2.0, "climb_pitch_deg": 8.0}, "duration": 40.0}
        cues = aircraft.jsbsim.cues_from_spec(spec, dt)   # optional: loaded on use
    else:
        cues = aircraft.profile(name, dt=dt)
    return (np.asarray(cues.t, float), np.asarray(cues.specific_force, float),
            np.asarray(cues.angular_velocity, float))


def _loop(platform, washout, dt):
    servo = ServoParams.for_platform(platform, natural_frequency_hz=8.0,
                                     damping=0.7, delay=0.005)
    limiter = Limiter(platform, dt, servo.velocity_limit, servo.acceleration_limit,
                      margin=0.01)
    if hasattr(washout, "set_servo"):              # the MPC plans for what it can track
        washout.set_servo(servo)
    inverse = InverseTransformation(platform, iterations=1, predictor="none",
                                    check_stroke=False, frame_time=dt)
    return Figure6Loop(platform, washout, limiter, MotionBase(platform, dt, servo), None,
                       inverse, feedback=True,
                       servo_rate=ServoRate.for_servo(dt, servo, SERVO_SPEC_FRACTION))


class Pacer:
    """A progress callback that holds the loop to real time: after frame k it sleeps until
    ``k * dt`` from the first frame, as a real-time host does between frames (the frame's
    work itself is never delayed).  A frame that overruns is not caught up by skipping."""
    def __init__(self, dt):
        self.dt = dt
        self.t0 = None
    def __call__(self, done, total):
        now = time.perf_counter()
        if self.t0 is None:
            self.t0 = now - self.dt
        wait = self.t0 + done * self.dt - now
        if wait > 0:
            time.sleep(wait)
        else:
            self.t0 -= wait                        # behind: start the next frame now


def run_profile(platform, washout, cues, dt, paced: bool = False):
    """One closed-loop run; returns (RunResult, limiter interventions).

    ``paced``: run in real time (one frame per ``dt``, sleeping between frames) instead of
    back to back.
    """
    t, f, w = cues
    loop = _loop(platform, washout, dt)
    if getattr(getattr(washout, "params", None), "preview", False):
        washout.set_preview(t, f, w)               # the oracle: the whole profile ahead
    record = loop.run(t, f, w, progress=Pacer(dt) if paced else None)
    res = build_result(platform, t, f, w, record, dt=dt, limiter=loop.limiter,
                       servo_rate=loop.servo_rate)
    return res, len(loop.limiter.interventions)


def _baseline(platform, dt, params, cues, frames, start):
    """Median step times (ms) of the Opti + ipopt formulation and of the real-time iteration,
    open loop on the same ``frames`` frames of a profile from frame ``start``."""
    t, f, w = (a[start:start + frames] for a in cues)
    t = t - t[0]
    out = []
    for extra in ({"solver": "ipopt", "deadline_ms": 1e4}, {}):
        wash = MPCWashout(dt, {**params, **extra}, platform=platform, realtime=True)
        wash.run(t, f, w)
        out.append(wash.summary()["solve_ms_median"])
    return out


def _nan_none(values):
    """Per-axis values as a list with NaN (an axis without motion) as None (JSON)."""
    return [None if not np.isfinite(v) else float(v) for v in values]


def _profile_row(platform, mpc, name, dt, paced):
    """MPC and classical in the loop on one profile: the row of the result, and the MPC's
    per-frame step times."""
    t0 = time.perf_counter()
    cues = profile_cues(name, dt)
    res_m, int_m = run_profile(platform, mpc, cues, dt, paced=paced)
    summ = mpc.summary()
    res_c, int_c = run_profile(platform, ClassicalWashout(dt), cues, dt)
    rm, rc = res_m.metrics.rms_error, res_c.metrics.rms_error
    lo, hi = platform.length_limits
    L = res_m.signals["cmd_L"]
    outside = int(np.sum(np.any((L < lo) | (L > hi), axis=1)))
    viol = summ["limit_violations"]["predicted"] + summ["limit_violations"]["executed"] + outside
    return {"profile": name, "frames": int(cues[0].size),
            "rms_mpc": rm.tolist(), "rms_classical": rc.tolist(),
            "score_mpc": float(res_m.metrics.perceptual.combined),
            "score_classical": float(res_c.metrics.perceptual.combined),
            "score_ratio": float(res_m.metrics.perceptual.combined
                                 / res_c.metrics.perceptual.combined),
            "correlation_mpc": _nan_none(res_m.metrics.correlation),
            "correlation_classical": _nan_none(res_c.metrics.correlation),
            "delay_mpc": _nan_none(res_m.metrics.delay),
            "delay_classical": _nan_none(res_c.metrics.delay),
            "solve_ms_median": summ["solve_ms_median"], "solve_ms_p99": summ["solve_ms_p99"],
            "solve_ms_max": summ["solve_ms_max"],
            "prepare_ms_median": summ["prepare_ms_median"], "prepare_ms_p99": summ["prepare_ms_p99"],
            "fallbacks": summ["fallbacks"],
            "fallback_causes": summ["fallback_causes"],
            "fallback_actions": summ["fallback_actions"], "limit_violations": viol,
            "limiter_interventions_mpc": int_m, "limiter_interventions_classical": int_c,
            "min_stroke_margin_mpc": float(min(L.min() - lo, hi - L.max())),
            "wall_s": time.perf_counter() - t0}, (list(mpc.solve_ms), _work_ms(mpc))


def _work_ms(mpc):
    """Per frame the step and the preparation made for it (ms), when every step of the run
    but the last was followed by one (the loop's pattern); else None."""
    s, p = mpc.solve_ms, mpc.prepare_ms
    if len(p) != len(s):
        return None
    return [a + b for a, b in zip(s, [0.0] + p[:-1])]


def bench_mpc(dt: float = 0.01, params=None, profiles=PROFILES, baseline_frames: int = 300,
              baseline_start: int = 200, paced: bool = True, progress=None) -> dict:
    """Run the benchmark (see the module docstring); returns the JSON-ready result.

    ``paced`` (default) runs the MPC loop in real time, one frame per ``dt`` with the host
    sleeping between frames (:class:`Pacer`), as it runs on a simulator; ``paced=False``
    runs the frames back to back (a CPU-bound process, which a loaded machine preempts
    more often).  The step times are the washout's own in both cases (the preparation
    between frames apart: ``prepare_ms_*``, ``work_ms_*``).
    ``progress(row)`` is called after each profile with its row of ``result["profiles"]``.
    """
    platform = Platform.langley()
    params = MPCParams.model_validate(params or {}).model_dump()
    mpc = MPCWashout(dt, params, platform=platform, realtime=True)   # the deadline counts
    rows, ms, work = [], [], []
    for name in profiles:
        row, (times, frame_work) = _profile_row(platform, mpc, name, dt, paced)
        rows.append(row)
        ms.extend(times)
        work = None if work is None or frame_work is None else work + frame_work
        if progress is not None:
            progress(row)
    base_ms, same_ms = _baseline(platform, dt, params, profile_cues(profiles[0], dt),
                                 baseline_frames, baseline_start)
    ms = np.asarray(ms)
    med = float(np.median(ms))
    work = None if work is None else np.asarray(work)        # None: a preparation failed
    med_work = med if work is None else float(np.median(work))
    causes: dict = {}
    for r in rows:
        for k, c in r["fallback_causes"].items():
            causes[k] = causes.get(k, 0) + c
    total = {k: sum(r[f"score_{k}"] for r in rows) for k in ("mpc", "classical")}
    return {"dt": dt, "horizon_s": round(float(mpc.grid.tau[-1]), 9), "knots": mpc.grid.n,
            "solver": params["solver"], "preview": params["preview"], "paced": paced,
            "frames": int(ms.size), "solve_ms_median": med,
            "solve_ms_p99": float(np.percentile(ms, 99)), "solve_ms_max": float(ms.max()),
            "work_ms_median": None if work is None else med_work,
            "work_ms_p99": None if work is None else float(np.percentile(work, 99)),
            "work_ms_max": None if work is None else float(work.max()),
            "fallbacks": sum(r["fallbacks"] for r in rows), "fallback_causes": causes,
            "limit_violations": sum(r["limit_violations"] for r in rows),
            "limiter_interventions": sum(r["limiter_interventions_mpc"] for r in rows),
            "baseline_solve_ms_median": base_ms, "baseline_frames": baseline_frames,
            "baseline_profile": profiles[0], "baseline_start_frame": baseline_start,
            "solve_ms_median_baseline_frames": same_ms,
            "speedup_vs_baseline": base_ms / med_work, "speedup_same_frames": base_ms / same_ms,
            "score_ratio_vs_classical": total["mpc"] / total["classical"],
            "profiles": rows, "targets": {k: list(v) for k, v in TARGETS.items()}}


def format_bench_mpc(result) -> str:
    """A readable table of :func:`bench_mpc`'s result."""
    head = (f"MPC washout, dt = {result['dt']:g} s, horizon {result['horizon_s']:.2f} s, "
            f"{result['knots']} knots, solver {result['solver']}, "
            f"preview {'on' if result['preview'] else 'off'}, "
            f"{'paced in real time' if result.get('paced') else 'frames back to back'}")
    cols = (f"{'profile':22s} {'frames':>6s} {'ratio':>6s} {'med ms':>7s} {'p99 ms':>7s} "
            f"{'max ms':>7s} {'fallb':>5s} {'viol':>4s} {'lim':>4s}")
    lines = [head, cols]
    for r in result["profiles"]:
        lines.append(f"{r['profile']:22s} {r['frames']:6d} {r['score_ratio']:6.3f} "
                     f"{r['solve_ms_median']:7.2f} {r['solve_ms_p99']:7.2f} "
                     f"{r['solve_ms_max']:7.2f} {r['fallbacks']:5d} {r['limit_violations']:4d} "
                     f"{r['limiter_interventions_mpc']:4d}")
    lines.append(f"all: median {result['solve_ms_median']:.2f} ms, p99 "
                 f"{result['solve_ms_p99']:.2f} ms, max {result['solve_ms_max']:.2f} ms "
                 f"(the step, cues to command); {_work_text(result)}; "
                 f"baseline (Opti + ipopt) {result['baseline_solve_ms_median']:.1f} ms, "
                 f"speedup {result['speedup_vs_baseline']:.1f}x; "
                 f"score ratio vs classical {result['score_ratio_vs_classical']:.3f}; "
                 f"fallbacks {result['fallbacks']}, violations {result['limit_violations']}")
    return "\n".join(lines)


def _work_text(result) -> str:
    if result.get("work_ms_median") is None:
        return "the frame's whole work not measured (a preparation failed)"
    return (f"with the preparation between frames median {result['work_ms_median']:.2f} ms, "
            f"p99 {result['work_ms_p99']:.2f} ms")


def save_plots(out_dir, dt: float = 0.01, params=None, profiles=("takeoff", "turn")) -> list:
    """Figures for ``docs/mpc.md``: per profile the perceived cues of the aircraft, the MPC
    and the classical washout (closed loop), and the MPC's actuator lengths with the
    stroke; returns the paths written."""
    from pathlib import Path
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    platform = Platform.langley()
    paths = []
    for name in profiles:
        cues = profile_cues(name, dt)
        res_m, _ = run_profile(platform, MPCWashout(dt, params, platform=platform), cues, dt)
        res_c, _ = run_profile(platform, ClassicalWashout(dt), cues, dt)
        for fname, fig in ((f"mpc_{name}_cues.png",
                            compare_figure([res_m, res_c], ["MPC", "classical"], dt,
                                           f"{name}: perceived cues, MPC vs classical")),
                           (f"mpc_{name}_lengths.png",
                            lengths_figure(res_m, platform, f"{name}: MPC actuator lengths"))):
            fig.savefig(out / fname, dpi=80)
            plt.close(fig)
            paths.append(out / fname)
    return paths
