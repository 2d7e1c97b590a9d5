"""Per profile and washout, the figures issue 21 asks for: one table, one command.

``python -m cueing.bench.washout_table [--profiles a,b] [--washouts a,b] [--json F]``

Every washout runs in the loop of ``cueing bench mpc`` (:func:`cueing.bench.mpc.run_profile`: the
limiter with a 0.01 m margin, the 8 Hz servo with a 5 ms delay, the one-iteration inverse,
feedback) on the seven shipped profiles (:data:`cueing.bench.mpc.PROFILES`), offline (the MPC with
``realtime=False``: no wall clock).  Per row:

* ``tilt``: the peak rotation added beyond the aircraft's (deg/s,
  :func:`cueing.perception.rotation_cues.added_rotation` of the commanded attitude rates
  against the aircraft's body rates; roll and pitch);
* ``score``: the per-axis RMS error in multiples of the perception thresholds
  (:func:`cueing.perception.thresholds.threshold_score`, the run's ``metrics.perceptual``)
  and ``combined`` (RMS over the axes);
* ``servo``: the worst tracking error over the six pose axes as a fraction of the paper's
  specification (``RunResult.servo``: 1 = at the spec), and the axis;
* ``fallbacks`` (the MPC's), ``false_rot``: frames of false rotational cues summed over
  p, q, r (:func:`false_rotation_frames`: perceived above the perception threshold with the
  opposite sign, or where the aircraft's is below it), with their duration in s;
* ``limiter``: the limiter's interventions; ``servo_rate``: the servo-rate stage's
  (:mod:`cueing.motion.servo_rate`, at the default ``limiter.servo_spec_fraction``), in
  axis-frames.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from ..constants import CUE_AXES, G, POSE_AXES
from ..perception import VestibularModel
from ..perception.metrics import false_cues
from ..perception.rotation_cues import added_rotation
from ..perception.thresholds import PERCEPTION_THRESHOLDS
from ..platform import Platform
from ..washout import build_washout, washout_params
from ..yamlio import load_yaml
from .mpc import PROFILES, check_profiles, profile_cues, run_profile

__all__ = ["WASHOUT_SETS", "TUNED", "false_rotation_frames", "washout_row", "washout_table", "format_table", "main"]

_TUNE = Path(__file__).resolve().parents[2] / "configs" / "tune"
#: The tuned sets (``cueing tune``'s best, ``docs/sweeps.md``, ``docs/washout.md``) per type.
TUNED = {"classical": _TUNE / "classical_langley_best.yaml",
         "optimal": _TUNE / "optimal_langley_best.yaml"}

#: The washouts of the table: name -> (type, params or "tuned": the type's TUNED file).
#: ``mpc_preview`` is the shipped MPC with ``preview: true``, what an offline run may use.
WASHOUT_SETS = {
    "classical": ("classical", None),
    "classical_tuned": ("classical", "tuned"),
    "optimal": ("optimal", None),
    "optimal_tuned": ("optimal", "tuned"),
    "adaptive": ("adaptive", None),
    "mpc": ("mpc", None),
    "mpc_preview": ("mpc", {"preview": True}),   # offline only: the profile ahead (the oracle)
}


def _params(kind, params):
    if params == "tuned":
        params = load_yaml(TUNED[kind])["washout"]["params"]
    return washout_params(kind, params)


def false_rotation_frames(ac, sim, dt) -> np.ndarray:
    """Frames (3,) per p, q, r where the perceived rate on the platform exceeds the
    perception threshold (:data:`PERCEPTION_THRESHOLDS`, 2.04, 2.07, 1.5 deg/s) with the
    opposite sign of the aircraft's perceived rate, or while the aircraft's is below it
    (:func:`cueing.perception.metrics.false_cues` on the canal model's outputs).
    ``ac``, ``sim``: cues ``[f, w]`` (N, 6), m/s^2 and rad/s."""
    model, rest = VestibularModel(dt), np.array([0.0, 0.0, -G])
    pa = model.perceive(ac[:, :3] - rest, ac[:, 3:]).w
    ps = model.perceive(sim[:, :3] - rest, sim[:, 3:]).w
    fc = false_cues(pa, ps, PERCEPTION_THRESHOLDS[3:], dt)
    return np.asarray(fc["samples"]) + np.asarray(fc["spurious_samples"])


def washout_row(platform, name, kind, params, profile, dt=0.01, cues=None) -> dict:
    """One washout on one profile in the benchmark loop: the row of the table (a dict)."""
    cues = profile_cues(profile, dt) if cues is None else cues
    wo = build_washout(kind, dt, _params(kind, params), platform)
    res, interventions = run_profile(platform, wo, cues, dt)
    cmd = res.signals["cmd"]
    euler = np.gradient(cmd[:, 3:6], dt, axis=0)[:, ::-1]         # phi', theta', psi'
    tilt = added_rotation(euler, res.signals["ac"][:, 3:6])[:, :2]
    m = res.metrics
    false = false_rotation_frames(res.signals["ac"], res.signals["sim"], dt)
    s = res.servo
    ratio = np.asarray(s["pose_error_max"]) / np.asarray(s["spec"])
    summ = getattr(wo, "summary", lambda: {})()
    return {"profile": profile, "washout": name,
            "tilt_deg_s": math.degrees(float(np.abs(tilt).max())),
            "score": m.perceptual.rms.tolist(), "combined": m.perceptual.combined,
            "servo_ratio": float(ratio.max()), "servo_axis": POSE_AXES[int(ratio.argmax())],
            "servo_error_max": np.asarray(s["pose_error_max"]).tolist(),
            "fallbacks": int(summ.get("fallbacks", 0)),
            "false_rot_frames": int(false.sum()), "false_rot_s": float(false.sum() * dt),
            "limiter": int(interventions),
            "servo_rate": int(res.limiter.get("servo_rate", {}).get("count", 0))}


def washout_table(profiles=PROFILES, washouts=tuple(WASHOUT_SETS), dt=0.01,
                  progress=None) -> list:
    """Rows of :func:`washout_row` for every profile and washout."""
    platform = Platform.langley()
    rows = []
    for prof in profiles:
        cues = profile_cues(prof, dt)
        for name in washouts:
            kind, params = WASHOUT_SETS[name]
            rows.append(washout_row(platform, name, kind, params, prof, dt, cues))
            if progress is not None:
                progress(rows[-1])
    return rows


def format_row(r) -> str:
    """One line of the table."""
    axes = " ".join(f"{v:5.2f}" for v in r["score"])
    return (f"{r['profile']:20s} {r['washout']:15s} {r['tilt_deg_s']:6.2f} {axes} "
            f"{r['combined']:6.2f} {r['servo_ratio']:5.2f} {r['servo_axis']:>5s} "
            f"{r['fallbacks']:4d} {r['false_rot_frames']:5d} {r['false_rot_s']:6.2f} "
            f"{r['limiter']:3d} {r['servo_rate']:5d}")


def format_table(rows) -> str:
    """The table, with a header, and per washout its score relative to the tuned set."""
    head = (f"{'profile':20s} {'washout':15s} {'tilt':>6s} "
            + " ".join(f"{a:>5s}" for a in CUE_AXES)
            + f" {'comb':>6s} {'servo':>5s} {'axis':>5s} {'fb':>4s} {'false':>5s} "
              f"{'s':>6s} {'lim':>3s} {'rate':>5s}")
    lines = ["tilt: peak added roll/pitch rate, deg/s; score: RMS error / perception "
             "threshold per axis; servo: worst tracking error / spec; fb: fallbacks; "
             "false: false rotational-cue frames (p+q+r) and s; lim: limiter interventions; "
             "rate: servo-rate stage interventions (axis-frames)",
             head] + [format_row(r) for r in rows]
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m cueing.bench.washout_table")
    ap.add_argument("--profiles", default=",".join(PROFILES))
    ap.add_argument("--washouts", default=",".join(WASHOUT_SETS))
    ap.add_argument("--json", default=None, help="also write the rows to this JSON file")
    a = ap.parse_args(argv)
    washouts = a.washouts.split(",")
    unknown = [w for w in washouts if w not in WASHOUT_SETS]
    try:
        profiles = check_profiles(a.profiles)
    except ValueError as e:
        ap.error(f"--profiles {a.profiles!r}: {e}")
    if unknown:
        ap.error(f"--washouts {a.washouts!r}: found {unknown}; expected some of "
                 f"{', '.join(WASHOUT_SETS)}")
    rows = washout_table(profiles, washouts,
                         progress=lambda r: print(format_row(r), flush=True))
    print(format_table(rows))
    if a.json:
        Path(a.json).write_text(json.dumps(rows, indent=1) + "\n")


if __name__ == "__main__":
    main()
