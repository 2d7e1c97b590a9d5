"""The MPC's rotational weights against issue 21's two score targets, per profile.

``python -m cueing.bench.axis_tradeoff [--profiles a,b] [--axes q] [--scales 1,10,100]``

Issue 21 asks the MPC for two things on every shipped profile: no axis scored worse than the
tuned classical set (:data:`cueing.bench.washout_table.TUNED`), and a combined score at most
0.8x that set's.  The MPC buys its surge cue with tilt, and tilt is a rotation error (the
pitch-rate axis ``q`` of the score; :mod:`cueing.perception.thresholds`).  This sweep
multiplies the MPC's weights on the rotational error of ``axes`` (both the perceived
``weight_w`` and the unfiltered ``weight_cue_w``; ``docs/mpc.md``, "The problem solved each
frame") by each scale and runs every profile in the loop of ``cueing bench mpc``, offline
(no wall clock: the rows are a function of the code and the arguments).  Per row: the six
per-axis scores (multiples of the perception thresholds, never summed), the combined score
over the tuned set's, the axes worse than the tuned set's, and whether both targets hold.
"""

from __future__ import annotations

import argparse

from ..constants import CUE_AXES
from ..platform import Platform
from ..washout import washout_params
from .mpc import check_profiles, profile_cues
from .washout_table import WASHOUT_SETS, washout_row

__all__ = ["COMBINED_TARGET", "ROTATION_AXES", "TOLERANCE", "scaled_weights", "worse_axes", "tradeoff_rows",
           "format_row", "main"]

COMBINED_TARGET = 0.8
"""Issue 21: the MPC's combined score at most this times the tuned classical set's."""

ROTATION_AXES = ("p", "q", "r")

TOLERANCE = 0.005
"""An axis is worse than the reference when its score exceeds the reference's by more than
this (thresholds): the table prints two decimals."""


def scaled_weights(axes, scale: float, params=None) -> dict:
    """MPC parameters with ``weight_w`` and ``weight_cue_w`` multiplied by ``scale`` on the
    rotational ``axes`` (a subset of ``p, q, r``), over ``params`` (a dict of other keys)."""
    unknown = [a for a in axes if a not in ROTATION_AXES]
    if unknown:
        raise ValueError(f"axes: found {unknown}; expected a subset of {list(ROTATION_AXES)}")
    if not scale > 0:
        raise ValueError(f"scale: found {scale!r}; expected a number > 0")
    base = washout_params("mpc", dict(params or {}))
    k = [scale if a in axes else 1.0 for a in ROTATION_AXES]
    return {**dict(params or {}),
            "weight_w": [w * f for w, f in zip(base.weight_w, k)],
            "weight_cue_w": [w * f for w, f in zip(base.weight_cue_w, k)]}


def worse_axes(score, reference, tol: float = TOLERANCE) -> list:
    """The axes (names of :data:`CUE_AXES`) where ``score`` (6,) exceeds ``reference`` (6,)
    by more than ``tol`` thresholds."""
    return [a for a, s, r in zip(CUE_AXES, score, reference) if s > r + tol]


def tradeoff_rows(profiles, axes=("q",), scales=(1.0, 10.0, 100.0), dt: float = 0.01,
                  progress=None) -> list:
    """Per profile the tuned classical row, then one MPC row per scale, each with
    ``ratio`` (combined over the tuned set's), ``worse`` (:func:`worse_axes`) and
    ``meets`` (no worse axis and ``ratio <= COMBINED_TARGET``)."""
    platform = Platform.langley()
    kind, tuned = WASHOUT_SETS["classical_tuned"]
    rows = []
    for prof in profiles:
        cues = profile_cues(prof, dt)
        ref = washout_row(platform, "classical_tuned", kind, tuned, prof, dt, cues)
        ref.update(scale=None, ratio=1.0, worse=[], meets=None)
        rows.append(ref)
        for s in scales:
            r = washout_row(platform, "mpc", "mpc", scaled_weights(axes, s), prof, dt, cues)
            r["scale"] = float(s)
            r["ratio"] = r["combined"] / ref["combined"]
            r["worse"] = worse_axes(r["score"], ref["score"])
            r["meets"] = not r["worse"] and r["ratio"] <= COMBINED_TARGET
            rows.append(r)
        if progress is not None:
            for r in rows[-len(scales) - 1:]:
                progress(r)
    return rows


def format_row(r) -> str:
    """One line: profile, washout and scale, the six scores, combined (ratio), worse axes,
    peak tilt rate (deg/s), fallbacks, false rotational frames, verdict."""
    scale = "-" if r["scale"] is None else f"{r['scale']:g}"
    axes = " ".join(f"{v:5.2f}" for v in r["score"])
    verdict = "" if r["meets"] is None else ("meets" if r["meets"] else "misses")
    return (f"{r['profile']:20s} {r['washout']:15s} {scale:>6s} {axes} "
            f"{r['combined']:6.2f} ({r['ratio']:4.2f}) {','.join(r['worse']) or '-':14s} "
            f"{r['tilt_deg_s']:5.2f} {r['fallbacks']:3d} {r['false_rot_frames']:5d} {verdict}")


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m cueing.bench.axis_tradeoff")
    ap.add_argument("--profiles", default="landing,jsbsim_c172p_takeoff")
    ap.add_argument("--axes", default="q", help="rotational axes whose weights are scaled")
    ap.add_argument("--scales", default="1,10,30,100,300")
    a = ap.parse_args(argv)
    print(f"MPC rotational weights x scale on {a.axes}; scores in perception thresholds; "
          f"(ratio) = combined / tuned classical, target <= {COMBINED_TARGET}; worse: axes "
          "above the tuned classical set's; tilt deg/s; fb: fallbacks; false: false "
          "rotational frames")
    print(f"{'profile':20s} {'washout':15s} {'scale':>6s} "
          + " ".join(f"{x:>5s}" for x in CUE_AXES)
          + f" {'comb':>6s} {'ratio':6s} {'worse':14s} {'tilt':>5s} {'fb':>3s} {'false':>5s}")
    try:
        profiles = check_profiles(a.profiles)
        axes, scales = tuple(a.axes.split(",")), [float(s) for s in a.scales.split(",")]
        for s in scales:
            scaled_weights(axes, s)                 # checks all three before any run
    except ValueError as e:
        ap.error(f"--profiles {a.profiles!r} --axes {a.axes!r} --scales {a.scales!r}: {e}")
    tradeoff_rows(profiles, axes, scales,
                  progress=lambda r: print(format_row(r), flush=True))


if __name__ == "__main__":
    main()
