"""A floor under the heave score: what no washout can cue with a level platform.

``python -m cueing.bench.score_floor [--profiles a,b]``

A platform at level attitude gives the specific force ``f_z = a_z - g`` (``z`` down,
:mod:`cueing.perception.pilot_cues`); against the aircraft's ``f_z = -g + d`` its error is
``e = a_z - d``.  Over any window of ``n`` frames (duration ``W``) the mean of ``a_z`` is
the change of the heave velocity over ``W``, so with the Table I heave rate ``v_max``
``|mean a_z| <= 2 v_max / W``, and by Cauchy-Schwarz

    sum_window e^2 >= n (mean e)^2 >= n max(0, |mean d| - 2 v_max / W)^2.

Summed over disjoint windows this bounds the RMS heave error of *every* motion of a level
platform from below (the heave score of :func:`cueing.perception.thresholds.threshold_score`,
in multiples of the 0.154 m/s^2 threshold); every window length and offset gives a bound,
and :func:`heave_score_floor` returns the largest of a grid.  The combined score (the RMS
over six axes) is then at least the heave floor over sqrt(6).  A tilted platform adds
``(cos theta cos phi - 1)(a_z - g)`` and the surge and sway accelerations through the tilt;
the washouts of this project tilt by at most about 12 deg for surge and sway, which moves
``f_z`` towards ``-g cos(12 deg)`` (less negative), and the bound does not cover that.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from ..constants import G
from ..perception.thresholds import PERCEPTION_THRESHOLDS
from ..platform import Platform
from .mpc import PROFILES, check_profiles, profile_cues

__all__ = ["WINDOWS", "heave_score_floor", "main"]

WINDOWS = (0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 10.0, 15.0, 20.0, 30.0)
"""Window lengths tried, s (each with ten offsets)."""


def heave_score_floor(fz, dt: float, v_max: float, windows=WINDOWS) -> tuple[float, float]:
    """The largest window bound on the RMS heave error of a level platform, in multiples
    of the heave perception threshold, and its window length (s).

    ``fz`` (N,): the aircraft's specific force along z, m/s^2 (``-g`` at rest);
    ``dt``: frame period, s; ``v_max``: the platform's heave rate limit, m/s.
    """
    d = np.asarray(fz, float) + G
    n = d.size
    best, best_w = 0.0, float("nan")
    for w in windows:
        k = int(round(w / dt))
        if k < 1 or k > n:
            continue
        slack = 2.0 * v_max / (k * dt)
        for off in range(0, k, max(1, k // 10)):
            m = (n - off) // k
            means = d[off:off + m * k].reshape(m, k).mean(axis=1)
            total = k * np.sum(np.maximum(0.0, np.abs(means) - slack) ** 2)
            bound = math.sqrt(total / n) / PERCEPTION_THRESHOLDS[2]
            if bound > best:
                best, best_w = bound, k * dt
    return best, best_w


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m cueing.bench.score_floor")
    ap.add_argument("--profiles", default=",".join(PROFILES))
    a = ap.parse_args(argv)
    try:
        profiles = check_profiles(a.profiles)
    except ValueError as e:
        ap.error(f"--profiles {a.profiles!r}: {e}")
    v_max = float(Platform.langley().limits.velocity[2])
    print(f"heave score floor of a level Langley platform (heave rate {v_max} m/s); "
          "combined floor = heave floor / sqrt(6)")
    print(f"{'profile':22s} {'heave floor':>11s} {'window s':>8s} {'at rest':>7s} "
          f"{'combined floor':>14s}")
    for name in profiles:
        _, f, _ = profile_cues(name, 0.01)
        floor, window = heave_score_floor(f[:, 2], 0.01, v_max)
        rest = math.sqrt(np.mean((f[:, 2] + G) ** 2)) / PERCEPTION_THRESHOLDS[2]
        print(f"{name:22s} {floor:11.2f} {window:8.1f} {rest:7.2f} {floor / math.sqrt(6):14.2f}")


if __name__ == "__main__":
    main()
