"""A floor under the heave score: what no washout can cue with a level platform.

``python -m cueing.bench.score_floor [--profiles a,b]``

Two floors, both for a level platform.  The first, :func:`heave_score_floor`, is a closed
form in the heave rate alone:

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

The second, :func:`heave_score_optimum`, is the least heave score itself, a converged convex
solve over the whole profile (it knows every cue ahead, so no causal washout reaches it):

    min_z  sum_k (a_k - d_k)^2   over the frame positions z_k (heave, m),
    a = D (D z),  D the central-difference operator of :func:`numpy.gradient`,
    z_0 = 0,  z_lo <= z_k <= z_hi,  |(D z)_k| <= v_max,  |a_k| <= a_max,

``a`` being exactly the heave acceleration the run's metrics take from the platform's pose
(:func:`cueing.runs.result.build_result`: ``numpy.gradient`` twice).  For every continuous
motion from neutral inside the heave box, rate and acceleration limits (Table I's), the
frame positions meet these constraints (a central difference is an average of the rate,
``D (D z)`` an average of the acceleration), so its heave score is at least the optimum.
The optimum accounts for the stroke the closed form leaves out; it is solved by IPOPT
(the problem is a convex QP: IPOPT's local optimum is the global one).
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from ..constants import G
from ..perception.thresholds import PERCEPTION_THRESHOLDS
from ..platform import Platform
from .mpc import PROFILES, check_profiles, profile_cues

__all__ = ["WINDOWS", "heave_score_floor", "gradient_operator", "heave_score_optimum",
           "main"]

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


def gradient_operator(n: int, dt: float):
    """The (n, n) sparse matrix of :func:`numpy.gradient` (``edge_order=1``) on n samples
    spaced ``dt``: central differences inside, one-sided at the two ends (n >= 2)."""
    import scipy.sparse as sp

    if n < 2:
        raise ValueError(f"gradient_operator: expected n >= 2 samples, found {n}")
    k = np.arange(1, n - 1)
    rows = np.concatenate([[0, 0], k, k, [n - 1, n - 1]])
    cols = np.concatenate([[0, 1], k - 1, k + 1, [n - 2, n - 1]])
    vals = np.concatenate([[-1.0, 1.0], np.full(n - 2, -0.5), np.full(n - 2, 0.5), [-1.0, 1.0]])
    return sp.csc_matrix((vals / dt, (rows, cols)), shape=(n, n))


def _casadi_sparse(M):
    """A scipy sparse matrix as a CasADi DM (CasADi needs sorted column storage)."""
    import casadi as ca

    M = M.tocsc().sorted_indices()
    sparsity = ca.Sparsity(M.shape[0], M.shape[1], M.indptr.tolist(), M.indices.tolist())
    return ca.DM(sparsity, M.data.tolist())


def heave_score_optimum(fz, dt: float, position, v_max: float, a_max: float):
    """The least RMS heave error of a level platform over the whole profile, in multiples
    of the heave perception threshold, and the heave path (n,) that gives it (m, z down).

    ``fz`` (n,): the aircraft's specific force along z, m/s^2 (``-g`` at rest); ``dt``:
    frame period, s; ``position``: the heave box (lo, hi), m, relative to neutral (lo < 0
    < hi); ``v_max``, ``a_max``: heave rate (m/s) and acceleration (m/s^2) limits.  The QP
    of the module, solved by IPOPT to a tolerance of 1e-10.
    """
    import casadi as ca

    d = np.asarray(fz, float) + G
    lo, hi = (float(x) for x in position)
    if d.ndim != 1 or d.size < 3:
        raise ValueError(f"fz: expected a 1-D array of at least 3 frames, found shape {d.shape}")
    if not (lo < 0.0 < hi and v_max > 0 and a_max > 0):
        raise ValueError(f"expected position lo < 0 < hi and v_max, a_max > 0, found "
                         f"position ({lo}, {hi}), v_max {v_max}, a_max {a_max}")
    D = gradient_operator(d.size, dt)
    z = ca.MX.sym("z", d.size)
    v = ca.mtimes(_casadi_sparse(D), z)                  # the metrics' rate, m/s
    a = ca.mtimes(_casadi_sparse(D @ D), z)              # ... and acceleration, m/s^2
    nlp = {"x": z, "f": ca.sumsqr(a - d), "g": ca.vertcat(v, a)}
    opts = {"print_time": False, "ipopt": {"print_level": 0, "sb": "yes", "tol": 1e-10}}
    solver = ca.nlpsol("heave_floor", "ipopt", nlp, opts)
    lbx, ubx = np.full(d.size, lo), np.full(d.size, hi)
    lbx[0] = ubx[0] = 0.0                                # from neutral
    lim = np.concatenate([np.full(d.size, v_max), np.full(d.size, a_max)])
    sol = solver(x0=0.0, lbx=lbx, ubx=ubx, lbg=-lim, ubg=lim)
    if not solver.stats()["success"]:
        raise RuntimeError(f"heave_score_optimum: IPOPT did not converge "
                           f"({solver.stats()['return_status']})")
    path = np.asarray(sol["x"]).ravel()
    e = D @ (D @ path) - d
    return math.sqrt(float(np.mean(e * e))) / PERCEPTION_THRESHOLDS[2], path


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m cueing.bench.score_floor")
    ap.add_argument("--profiles", default=",".join(PROFILES))
    a = ap.parse_args(argv)
    try:
        profiles = check_profiles(a.profiles)
    except ValueError as e:
        ap.error(f"--profiles {a.profiles!r}: {e}")
    lim = Platform.langley().limits
    box, v_max, a_max = lim.position[2], float(lim.velocity[2]), float(lim.acceleration[2])
    print(f"heave score floors of a level Langley platform (Table I heave: {box[0]} .. {box[1]} m, "
          f"{v_max} m/s, {a_max} m/s^2): the closed form (rate only) and the optimum over the "
          "whole profile; combined floor = optimum / sqrt(6)")
    print(f"{'profile':22s} {'heave floor':>11s} {'window s':>8s} {'optimum':>7s} {'at rest':>7s} "
          f"{'combined floor':>14s}")
    for name in profiles:
        _, f, _ = profile_cues(name, 0.01)
        floor, window = heave_score_floor(f[:, 2], 0.01, v_max)
        best, _ = heave_score_optimum(f[:, 2], 0.01, box, v_max, a_max)
        rest = math.sqrt(np.mean((f[:, 2] + G) ** 2)) / PERCEPTION_THRESHOLDS[2]
        print(f"{name:22s} {floor:11.2f} {window:8.1f} {best:7.2f} {rest:7.2f} "
              f"{best / math.sqrt(6):14.2f}")

if __name__ == "__main__":
    main()
