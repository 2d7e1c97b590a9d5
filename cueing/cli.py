"""The ``cueing`` command line: run, compare, validate, schema, profiles, reproduce, bench,
live, sweep, tune, omct.

The top of the layering: it may import every package; nothing imports it.

Exit codes: 0 success; 1 a run error (a frame failed: ``summary.json`` says which) or an
internal error; 2 a usage or config error (a bad argument, key, value or file; a run that
cannot start); 128 + the signal number for a run stopped by SIGINT (130) or SIGTERM (143),
its completed frames written.  No traceback unless ``--debug`` (or ``CUEING_DEBUG=1``).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import signal
import sys
import time
import traceback
from pathlib import Path

import aircraft

from .budget import set_memory_budget
from .errors import ConfigError, CueingError, bounded
from .bench.kinematics import bench_kinematics, format_bench
from .bench.loop import bench_loop, format_bench_loop
from .studies.montecarlo import run_beyond_paper
from .studies.montecarlo_report import format_beyond_paper
from .omct.report import add_omct_parser
from .studies.reproduce import reproduce_tn_d_7067
from .files import write_atomic
from .platform import Platform
from .report.command import add_report_parser
from .runs.config import config_from_dict, load_config, schema_text
from .runs.comparison import format_table
from .runs.runner import compare_to_dir, run_to_dir
from .runs.simulate import prepare

__all__ = ["main", "build_parser"]


def _platform(arg):
    return Platform.langley() if arg in (None, "langley") else Platform.from_yaml(arg)


def _write_json(path: Path, data):
    write_atomic(path, json.dumps(data, indent=2, sort_keys=False) + "\n")


def cmd_reproduce(args) -> int:
    plat = _platform(args.platform)
    if plat.limits is None:
        raise ConfigError("this platform has no performance limits (Table I); expected a "
                          "'limits' block (position, velocity, acceleration per DOF) as "
                          "configs/platforms/langley.yaml has", file=args.platform, key="limits")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    print(f"Reproducing TN D-7067 (RESULTS) on: {plat.name}", flush=True)
    rep = reproduce_tn_d_7067(plat)
    rep.write_csv(out / "sweeps.csv")
    print(rep.table_ii(), "\n", flush=True)
    print(rep.table_iii(), "\n", flush=True)
    print(f"wrote {out / 'sweeps.csv'} ({time.perf_counter() - t0:.1f} s)", flush=True)
    if args.monte_carlo > 0:
        print(f"\nBeyond the paper: Monte Carlo with n = {args.monte_carlo}, "
              f"seed {args.seed} ...", flush=True)
        result = run_beyond_paper(plat, n=args.monte_carlo, seed=args.seed)
        _write_json(out / "beyond_paper.json", result)
        print(format_beyond_paper(result))
        print(f"wrote {out / 'beyond_paper.json'} ({time.perf_counter() - t0:.1f} s)")
    return 0


def _print_bench(text: str, result: dict, args) -> int:
    """A benchmark's table, then (``--json``) its result as one JSON line; exit code 0."""
    print(text)
    if args.json:
        print(json.dumps(result))
    return 0


def cmd_bench(args) -> int:
    if args.target == "loop":
        result = bench_loop()
        return _print_bench(format_bench_loop(result), result, args)
    result = bench_kinematics(_platform(args.platform), n_batch=args.n)
    return _print_bench(format_bench(result), result, args)


def _exit_code(result) -> int:
    if result.interrupted:
        return 128 + getattr(signal, result.interrupted, signal.SIGINT)
    return 1 if result.error else 0


def cmd_run(args) -> int:
    config = args.config if args.config else config_from_dict({"name": "default"})
    result, out = run_to_dir(config, args.out, quiet=args.quiet)
    _print_run(result, out)
    return _exit_code(result)


def _num(value, fmt: str) -> str:
    """``value`` formatted, or ``n/a`` for a metric that could not be computed."""
    if isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value):
        return format(value, fmt)
    return "n/a"


def _print_run(result, out):
    s = result.summary()
    print(f"{s['frames']} frames, {s['duration']:.2f} s simulated; results in {out}")
    if result.metrics is not None:
        m = result.metrics.to_dict()
        print("perceived cue error (RMS): " + ", ".join(
            f"{ax} {_num(v.get('rms_error'), '.3g')}" for ax, v in m["axes"].items()))
        ps = m.get("perceptual_score") or {}
        print(f"perceptual score (cue error / perception threshold, RMS over the axes): "
              f"{_num(ps.get('combined'), '.3g')}, worst axis {ps.get('worst')}")
        ws = m.get("workspace") or {}
        print(f"smallest stroke margin: {_num(ws.get('min_margin_overall'), '.4f')} m; "
              f"limiter interventions: {result.limiter.get('count', 0)}; servo within spec: "
              f"{result.servo.get('within_spec')}")
    t = result.timing
    if t:
        print(f"frame: median {_num(t.get('frame_us_median'), '.1f')} us, real-time factor "
              f"{_num(t.get('realtime_factor'), '.0f')}")
    for w in result.warnings:
        print(f"warning: {bounded(w, 500)}")
    if result.interrupted:
        print(f"interrupted by {result.interrupted} at frame {s['frames']} of "
              f"{s['frames_planned']}; the completed frames are written", file=sys.stderr)
    if result.error:
        print(f"error: {result.error}", file=sys.stderr)


def cmd_compare(args) -> int:
    rows, out = compare_to_dir(args.configs, args.out, quiet=args.quiet)
    print(format_table(rows))
    print(f"results in {out}")
    if any(r.get("interrupted") for r in rows):
        name = next(r["interrupted"] for r in rows if r.get("interrupted"))
        return 128 + getattr(signal, name, signal.SIGINT)
    return 1 if any(r["error"] for r in rows) else 0


def cmd_validate(args) -> int:
    for path in args.configs:
        cfg, plat, (t, _, _), _, _ = prepare(load_config(path))      # what run builds
        print(f"{path}: ok ({cfg.name}: {plat.name}, {len(t)} frames at dt = {cfg.dt:.6g} s, "
              f"washout {cfg.washout.type})")
    return 0


def cmd_schema(args) -> int:
    text = schema_text()
    if args.out == "-":
        sys.stdout.write(text)
    else:
        write_atomic(Path(args.out), text)
        print(f"wrote the JSON Schema of run configs to {args.out}")
    return 0


def cmd_profiles(args) -> int:
    for item in aircraft.list_profiles():
        name, description, params = item[0], item[1], item[2]
        print(f"{name}: {description}")
        for key, value in params.items():
            print(f"    {key} = {value}")
    return 0


def cmd_live(args) -> int:
    """``cueing live CONFIG``: parked until engaged, cue from the network, park, write."""
    from .live.console import live_command

    return live_command(load_config(args.config), args.config, args.duration, args.out)


def cmd_sweep(args) -> int:
    from .sweeps.sweep import run_sweep

    summary, rows, out = run_sweep(args.sweep, args.out, scheduler=args.scheduler,
                                   workers=args.workers, progress=not args.quiet)
    best = summary["best_case"]
    print(f"{summary['runs']} runs ({summary['cases']} cases x {len(summary['profiles'])} "
          f"profiles) on {summary['executor']} in {summary['wall_s']:.1f} s; "
          f"{summary['failed_runs']} failed, {summary['feasible_cases']} feasible cases")
    print(f"objective.score: {summary['objective']['score']} = {summary['objective_label']}")
    if best is not None:
        print(f"best feasible case {best['case']}: {summary['objective']['score']} "
              f"{best['objective']:.4g}, workspace use {best['stroke_fraction']:.3f}, "
              f"{best['params']}")
    print(f"results in {out} (results.csv, summary.json, pareto.png)")
    return 0


def cmd_tune(args) -> int:
    from .sweeps.tune import run_tune

    report, out = run_tune(args.tune, args.out, scheduler=args.scheduler,
                           workers=args.workers, progress=not args.quiet)
    print(report["text"])
    print(f"results in {out} (best_params.yaml, history.csv, tune_progress.png, "
          f"summary.json)")
    return 0 if report["best"] is not None else 1


def cmd_bench_sweep(args) -> int:
    from .bench.sweep import bench_sweep, format_bench_sweep

    result = bench_sweep(cases=args.cases, seconds=60.0 if args.seconds is None else args.seconds,
                         batch=args.batch, serial=args.serial, washout=args.washout)
    return _print_bench(format_bench_sweep(result), result, args)


def cmd_bench_mpc(args) -> int:
    from .bench.mpc import bench_mpc, format_bench_mpc

    result = bench_mpc(paced=not args.back_to_back)
    return _print_bench(format_bench_mpc(result), result, args)


def cmd_bench_live(args) -> int:
    from .live.bench import bench_live, format_bench_live

    result = bench_live(washout=args.washout,
                        seconds=20.0 if args.seconds is None else args.seconds,
                        rounds=args.rounds)
    return _print_bench(format_bench_live(result), result, args)


def _bench(args) -> int:
    return {"sweep": cmd_bench_sweep, "mpc": cmd_bench_mpc,
            "live": cmd_bench_live}.get(args.target, cmd_bench)(args)


def _add_sweep_parsers(sub):
    for name, arg, text in (("sweep", "sweep", "many runs of a sweep file, one table"),
                            ("tune", "tune", "tune a washout's parameters (Optuna)")):
        p = sub.add_parser(name, help=text)
        p.add_argument(arg, help=f"{name} file YAML (configs/{'sweeps' if name == 'sweep' else 'tune'}/)")
        p.add_argument("--out", default=None,
                       help="output folder (default: the file's output, else out/sweeps/<name>)")
        p.add_argument("--scheduler", default=None,
                       help="Dask scheduler address (tcp://host:8786); default: the file's "
                            "executor.scheduler, else local processes")
        p.add_argument("--workers", type=int, default=None,
                       help="local worker processes (default: the file's, else the cores)")
        p.add_argument("--quiet", action="store_true", help="no progress bar")
        p.set_defaults(func=cmd_sweep if name == "sweep" else cmd_tune)


def cmd_live_ctl(args) -> int:
    """``cueing live-ctl CMD``: exit 0 when accepted, 1 when refused, 3 when no answer."""
    from .live.control import ctl_command

    return ctl_command(" ".join([args.cmd, *args.args]), args.host, args.port, args.timeout)


def _add_live_and_bench_parsers(sub):
    live = sub.add_parser("live", help="cue a running flight simulation to a motion base "
                                        "over UDP, in real time")
    live.add_argument("config", help="run config YAML with a live: section")
    live.add_argument("--out", default=None, help="output folder (default: out/<run name>)")
    live.add_argument("--duration", type=float, default=None, metavar="S",
                      help="seconds of cueing after the engage (default: live.duration; "
                           "none: until Ctrl-C)")
    live.set_defaults(func=cmd_live)

    ctl = sub.add_parser("live-ctl", help="send an operator command to a running cueing live")
    ctl.add_argument("cmd", choices=["engage", "park", "stop", "reset", "status", "quit",
                                     "gain"], help="the command (stop: the E-stop)")
    ctl.add_argument("args", nargs="*", help="gain: AXIS VALUE (fx fy fz p q r master)")
    ctl.add_argument("--host", default="127.0.0.1", help="the session's control address")
    ctl.add_argument("--port", type=int, default=5140, help="its port (live.control.port)")
    ctl.add_argument("--timeout", type=float, default=2.0, help="s to wait for the answer")
    ctl.set_defaults(func=cmd_live_ctl)

    bench = sub.add_parser("bench", help="benchmarks, with ratios to baselines run alongside")
    bench.add_argument("target", choices=["kinematics", "loop", "sweep", "mpc", "live"],
                       help="what to benchmark")
    bench.add_argument("--json", action="store_true",
                       help="print one JSON object as the last line")
    bench.add_argument("--n", type=int, default=100000, help="batch size (default: %(default)s)")
    bench.add_argument("--platform", default=None, help="platform YAML file (default: Langley)")
    bench.add_argument("--cases", type=int, default=1000,
                       help="sweep: cases (default: %(default)s)")
    bench.add_argument("--batch", type=int, default=1000,
                       help="sweep: cases per batch (default: %(default)s)")
    bench.add_argument("--seconds", type=float, default=None,
                       help="sweep: simulated seconds per case at 60 Hz (default: 60); live: "
                            "s of cueing per round (default: 20)")
    bench.add_argument("--rounds", type=int, default=2,
                       help="live: rounds of each frame mode, alternating (default: %(default)s)")
    bench.add_argument("--serial", type=int, default=20,
                       help="sweep: cases run one by one as the baseline (default: %(default)s)")
    bench.add_argument("--washout", choices=["classical", "adaptive", "mpc"],
                       default="classical",
                       help="sweep: the washout of the cases (classical, adaptive); live: "
                            "the session's (default: %(default)s)")
    bench.add_argument("--back-to-back", action="store_true",
                       help="mpc: frames back to back instead of paced at dt (a host's loop)")
    bench.set_defaults(func=_bench)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="cueing", description="Flight-simulator motion cueing (NASA TN D-7067 and after).",
        epilog="exit codes: 0 success, 1 run error, 2 usage or config error, 130/143 "
               "interrupted (SIGINT/SIGTERM)")
    parser.add_argument("--debug", action="store_true",
                        help="show the traceback of an error (also CUEING_DEBUG=1)")
    parser.add_argument("--memory-budget", metavar="SIZE", default=None,
                        help="refuse runs needing more memory than this, e.g. 8G (default: "
                             "CUEING_MEMORY_BUDGET or 4G)")
    sub = parser.add_subparsers(dest="command", required=True)

    rep = sub.add_parser("reproduce", help="reproduce a paper's results")
    rep.add_argument("paper", choices=["tn-d-7067"], help="which paper")
    rep.add_argument("--out", default="out/tn-d-7067", help="output folder (default: %(default)s)")
    rep.add_argument("--platform", default=None,
                     help="platform YAML file (default: the built-in Langley base)")
    rep.add_argument("--monte-carlo", type=int, default=10000, metavar="N",
                     help="Monte Carlo size for the beyond-the-paper study, 0 to skip "
                          "(default: %(default)s)")
    rep.add_argument("--seed", type=int, default=0, help="random seed (default: %(default)s)")
    rep.set_defaults(func=cmd_reproduce)

    run = sub.add_parser("run", help="simulate a run config (Figure 6 loop) into a folder")
    run.add_argument("config", nargs="?", default=None,
                     help="run config YAML (default: the built-in defaults: Langley base, "
                          "classical washout, takeoff profile)")
    run.add_argument("--out", default=None, help="output folder (default: out/<run name>)")
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    run.set_defaults(func=cmd_run)

    cmp_ = sub.add_parser("compare", help="several run configs on one table and plot")
    cmp_.add_argument("configs", nargs="+", help="run config YAML files")
    cmp_.add_argument("--out", default="out/compare", help="output folder (default: %(default)s)")
    cmp_.add_argument("--quiet", action="store_true", help="no progress bar")
    cmp_.set_defaults(func=cmd_compare)

    val = sub.add_parser("validate", help="check run configs without running them")
    val.add_argument("configs", nargs="+", help="run config YAML files")
    val.set_defaults(func=cmd_validate)

    sch = sub.add_parser("schema", help="write the JSON Schema of run configs")
    sch.add_argument("--out", default="-",
                     help="file to write, - for standard output (default: %(default)s; the "
                          "shipped copy is configs/schema/run.schema.json)")
    sch.set_defaults(func=cmd_schema)

    prof = sub.add_parser("profiles", help="list the built-in flight profiles")
    prof.set_defaults(func=cmd_profiles)

    _add_live_and_bench_parsers(sub)
    _add_sweep_parsers(sub)
    add_omct_parser(sub)
    add_report_parser(sub)                  # after run and compare: adds their --report
    return parser


#: Options of every subcommand, given before or after it (moved to the front).
_GLOBAL_FLAGS, _GLOBAL_VALUES = ("--debug",), ("--memory-budget",)


def _hoist_global_options(argv: list) -> list:
    front, rest, k = [], [], 0
    while k < len(argv):
        a = argv[k]
        if a in _GLOBAL_FLAGS or a.split("=", 1)[0] in _GLOBAL_VALUES and "=" in a:
            front.append(a)
        elif a in _GLOBAL_VALUES and k + 1 < len(argv):
            front += argv[k:k + 2]
            k += 1
        else:
            rest.append(a)
        k += 1
    return front + rest


def main(argv=None) -> int:
    argv = _hoist_global_options(list(sys.argv[1:] if argv is None else argv))
    args = build_parser().parse_args(argv)
    debug = args.debug or os.environ.get("CUEING_DEBUG", "") not in ("", "0")
    previous = None
    try:
        if args.memory_budget is not None:
            previous = set_memory_budget(args.memory_budget)
        return args.func(args)
    except KeyboardInterrupt as exc:            # before the first frame or while writing
        signum = getattr(exc, "signum", signal.SIGINT)
        print(f"cueing: interrupted ({signal.Signals(signum).name}); no results written",
              file=sys.stderr)
        return 128 + signum
    except CueingError as exc:
        if debug:
            traceback.print_exc()
        print(f"cueing: error: {exc}", file=sys.stderr)
        return 2
    except Exception as exc:                    # noqa: BLE001 - a bug: say so, briefly
        if debug:
            traceback.print_exc()
        print(f"cueing: internal error: {type(exc).__name__}: {bounded(exc, 500)} (a bug; "
              "--debug shows the traceback)", file=sys.stderr)
        return 1
    finally:
        if args.memory_budget is not None:
            set_memory_budget(previous)


if __name__ == "__main__":
    sys.exit(main())
