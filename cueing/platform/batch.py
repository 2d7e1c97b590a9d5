"""Eq. (3) and the Newton-Raphson step of eq. (10) for B poses at once, laid out for speed.

The same arithmetic as :func:`~cueing.platform.kinematics.newton_step_single` (the
homogeneous-coordinates form: one product ``[A_i,m | 1] @ M`` gives every ``A_i + R`` and
``dA_i/dangle``), with the B poses along the last axis so that the product is one matrix
product for all B and every other operation one pass over B values, and the B 6x6 systems
of eq. (9) solved together by elimination (with LAPACK's pivoting solve for any system
whose pivots are weak).  For the batched Figure 6 loop (:mod:`cueing.motion.batch`);
agrees with the per-pose functions to rounding (tested).

Shapes: poses and lengths (B, 6); ``upper_h`` (6, 4) from
:func:`~cueing.platform.kinematics.homogeneous_upper`, ``lower`` (6, 3).  The legs may come
in any order (rows of ``upper_h`` and ``lower``, columns of the lengths, permuted alike):
the Newton step does not depend on the order of the equations, only the elimination's
pivots do, which is what :func:`pivot_order` is for.
"""

from __future__ import annotations


import numpy as np
from scipy.linalg.lapack import dgetrf

from ..rotation import euler_entries

__all__ = ["leg_lengths_batch", "newton_step_batch", "converge_batch", "pivot_order"]

_FEW = 32                     # up to this many systems, one batched LAPACK solve


def _euler_block(pose, derivatives):
    """``M`` (4, 3 or 12, B) of :func:`newton_step_single`, per pose:
    ``[[T | dT/dpsi | dT/dtheta | dT/dphi], [R | 0]]`` (T of eq. 2, R the translation)."""
    P = pose.T                                                # (6, B)
    B = P.shape[1]
    c, s = np.cos(P[3:6]), np.sin(P[3:6])                     # (psi, theta, phi)
    T = euler_entries(c[0], s[0], c[1], s[1], c[2], s[2])    # nine (B,)
    M = np.empty((4, 12 if derivatives else 3, B))
    M[:3, :3] = np.reshape(T, (3, 3, B))
    M[3, :3] = P[:3]
    if not derivatives:
        return M
    Tr = M[:3, :3]                                            # rows of T
    M[:3, 3] = -Tr[:, 1]                                      # dT/dpsi: (-T_i2, T_i1, 0)
    M[:3, 4] = Tr[:, 0]
    M[:3, 5] = 0.0
    M[0, 6], M[0, 7], M[0, 8] = -c[0] * s[1], -s[0] * s[1], -c[1]          # dT/dtheta
    np.multiply(s[2], Tr[0], out=M[1, 6:9])                   # rows 2, 3: sphi, cphi x row 1
    np.multiply(c[2], Tr[0], out=M[2, 6:9])
    M[0, 9:12] = 0.0                                          # dT/dphi: (0, T_3j, -T_2j)
    M[1, 9:12] = Tr[2]
    np.negative(Tr[1], out=M[2, 9:12])
    M[3, 3:] = 0.0
    return M


def _legs(upper_h, lower, pose, derivatives):
    """``K`` (6, 4 or 1, 3, B): per leg l_i (eq. 3, ``K[:, 0]``) and dA_i/d(psi, theta, phi)."""
    M = _euler_block(pose, derivatives)
    K = (upper_h @ M.reshape(4, -1)).reshape(6, -1, 3, pose.shape[0])
    K[:, 0] -= lower[:, :, None]                              # eq. (3): l_i = A_i + R - B_i
    return K


def leg_lengths_batch(upper_h, lower, pose):
    """|l_i| for B poses: pose (B, 6) -> (B, 6), m (eq. 3)."""
    l = _legs(upper_h, lower, pose, False)[:, 0]              # (6, 3, B)
    return np.sqrt(l[:, 0] * l[:, 0] + l[:, 1] * l[:, 1] + l[:, 2] * l[:, 2]).T


def pivot_order(upper_h, lower, pose):
    """A leg order (6,) for which elimination without row exchanges takes LAPACK's partial
    pivots of the Jacobian of eq. (9) at ``pose`` (6,): near that pose the batched solve's
    pivots are then strong, and its pivoting fallback is rarely needed."""
    K = _legs(upper_h, lower, np.asarray(pose, dtype=float)[None], True)[..., 0]
    l = K[:, 0]                                               # (6, 3)
    J = np.concatenate((l, np.einsum("iac,ic->ia", K[:, 1:], l)), axis=1)
    ipiv = dgetrf(J)[1]
    order = np.arange(6)
    for k, p in enumerate(ipiv):                              # LAPACK's row interchanges
        order[[k, p]] = order[[p, k]]
    return order


def _lu_solve(J, f):
    """Gaussian elimination without row exchanges, B systems at once: J (n, n, B),
    f (n, B) -> x (n, B) and a flag ``weak`` (B,).

    ``weak`` marks the systems where a multiplier exceeded 100 in magnitude (a pivot below
    1e-2 of an entry under it) or the result is not finite: those need the pivoting solve.
    J and f are left as they are (the elimination works on an augmented copy ``[J | f]``).
    """
    n, B = f.shape
    A = np.empty((n, n + 1, B))
    A[:, :n] = J
    A[:, n] = f
    worst = np.zeros(B)                                      # largest |multiplier| so far
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for k in range(n - 1):
            m = A[k + 1:, k] / A[k, k]                        # multipliers (n-k-1, B)
            np.maximum(worst, np.abs(m).max(axis=0), out=worst)
            A[k + 1:, k + 1:] -= m[:, None] * A[k, k + 1:]
        x = np.empty((n, B))
        x[n - 1] = A[n - 1, n] / A[n - 1, n - 1]              # back substitution
        for k in range(n - 2, -1, -1):
            x[k] = (A[k, n] - (A[k, k + 1:n] * x[k + 1:]).sum(axis=0)) / A[k, k]
    weak = ~(worst <= 100.0) | ~np.isfinite(x).all(axis=0)   # NaN multipliers count as weak
    return x, weak


def _solve(J, f):
    """Solve the B systems ``J_b x_b = f_b``; J (6, 6, B), f (6, B) -> x (B, 6), singular (B,).

    Elimination over the batch (:func:`_lu_solve`); the few systems with a weak pivot are
    solved with LAPACK's pivoting ``gesv``, one by one, so that a singular one flags only
    itself.  Up to ``_FEW`` systems (a few limited-pose solves, :func:`converge_batch`),
    LAPACK's ``gesv`` for all at once is the cheaper (one call against the elimination's
    fifty).
    """
    B = f.shape[1]
    if B <= _FEW:                                   # few systems: one LAPACK call for all
        try:
            return np.linalg.solve(J.transpose(2, 0, 1), f.T[:, :, None])[:, :, 0], \
                np.zeros(B, dtype=bool)
        except np.linalg.LinAlgError:
            weak, x = np.ones(B, dtype=bool), np.zeros((B, f.shape[0]))
    else:
        x, weak = _lu_solve(J, f)
        x = np.ascontiguousarray(x.T)
    singular = np.zeros(x.shape[0], dtype=bool)
    for b in np.flatnonzero(weak):
        try:
            x[b] = np.linalg.solve(J[:, :, b], f[:, b])
        except np.linalg.LinAlgError:
            singular[b] = True
    return x, singular


def newton_step_batch(upper_h, lower, pose, lengths_sq, residual=False):
    """Eq. (10) for B poses: ``(new_pose, step, singular)``, each over the B cases.

    ``new_pose = pose - step`` (B, 6), ``step = J^-1 f`` with f of eq. (6) and J of eq. (9)
    (the angular columns as ``2 l_i . dA_i/dangle``, see
    :func:`~cueing.platform.kinematics.newton_step_single`); ``singular`` (B,) flags an
    exactly singular Jacobian.  With ``residual``, f of eq. (6) at ``pose`` (6, B), m^2, is
    returned as a fourth item.
    """
    new, step, singular, f = _newton(upper_h, lower, pose, lengths_sq)
    return (new, step, singular, f) if residual else (new, step, singular)


def _newton(upper_h, lower, pose, lengths_sq):
    """:func:`newton_step_batch`, also returning f of eq. (6) (6, B) at ``pose``."""
    K = _legs(upper_h, lower, pose, True)                     # (6, 4, 3, B)
    l = K[:, 0]                                               # (6, 3, B)
    G = K[:, :, 0] * l[:, None, 0]                            # l.l and l.dA/dangle (6, 4, B)
    G += K[:, :, 1] * l[:, None, 1]
    G += K[:, :, 2] * l[:, None, 2]
    f = G[:, 0] - lengths_sq.T                                # eq. (6), (6, B)
    J = np.concatenate((l, G[:, 1:]), axis=1)                 # eq. (9) / 2, (leg, dof, B)
    delta, singular = _solve(J, f)
    step = 0.5 * delta                                        # J = 2 J_half
    return pose - step, step, singular, f


def converge_batch(upper_h, lower, pose, lengths, tol, bounds, max_iterations=50):
    """The pose of each of B length sets (B, 6), m, converged from ``pose`` (B, 6) and then
    polished: what :func:`cueing.motion.loop.command_pose` gives case by case, to rounding.

    All cases iterate eq. (10) together.  A case has converged when ``|f_i| <= tol min_j L_j``
    (which bounds ``| |l_i| - L_i |`` below ``tol``); the Newton step computed with that f
    is its polish, so that its pose is the pose of its lengths to rounding whatever the
    path to it.  A case stops without converging on a singular Jacobian, on a step beyond
    ``bounds`` = (m, rad) (divergence: the last estimate is kept) or after
    ``max_iterations``.

    Returns ``(pose (B, 6), residual (B,) m, converged (B,) bool)``; the residual
    ``max_i | |l_i| - L_i |`` is computed for the cases that did not converge (0 for the
    others).
    """
    pose = np.array(pose, dtype=float)
    B = pose.shape[0]
    L2 = lengths * lengths
    bound = tol * lengths.min(axis=1)
    step_bound = np.repeat(np.asarray(bounds, dtype=float), 3)       # m, m, m, rad, rad, rad
    out = pose.copy()
    live = np.ones(B, dtype=bool)
    converged = np.zeros(B, dtype=bool)
    for _ in range(max_iterations + 1):
        new, step, singular, f = _newton(upper_h, lower, pose, L2)
        ok = ~singular & (np.abs(step) <= step_bound).all(axis=1)   # NaN: not ok
        done = live & (np.abs(f).max(axis=0) <= bound)              # converged at `pose`
        converged |= done
        polish = done & ok
        out[polish] = new[polish]                                   # its last step
        stopped = live & ~ok                                        # singular or diverging
        out[stopped] = pose[stopped]
        live &= ~done & ok
        if not live.any():
            break
        pose[live] = new[live]
    out[live] = pose[live]                                          # out of iterations
    residual = np.zeros(B)
    if not converged.all():
        bad = ~converged
        residual[bad] = np.abs(leg_lengths_batch(upper_h, lower, out[bad])
                               - lengths[bad]).max(axis=1)
    return out, residual, converged
