"""The LQ design of the optimal washout, one coupled channel at a time (python-control).

Used by :mod:`cueing.washout.optimal`; the derivation is in ``docs/washout.md``.

A channel is described by its platform kinematics (states ``x_p``, controls ``u``), the
simulator cues those give (``c_s = M_x x_p + M_u u``, one per vestibular model), the
vestibular models (otolith on specific force, canal on angular rate) and the bandwidths of the
first-order noise filters that model the aircraft cues ``d`` (``d' = -b d + white noise``).
With the vestibular models driven by the cue *difference* ``c_s - d`` (the models are linear
and the same for aircraft and simulator, so their difference is the perceived error), the
augmented state is ``x = [x_v, x_p, d]`` and

.. math::

    \\dot x = A x + B u, \\qquad e = C_e x + D_e u,

    J = E[e' Q_e e + x_p' R_p x_p + u' R u]
      = E[x' (C_e' Q_e C_e + R_p) x + 2 x' (C_e' Q_e D_e) u + u' (R + D_e' Q_e D_e) u],

an LQ problem with the cross term ``N = C_e' Q_e D_e`` (nonzero when a vestibular model has a
direct feed-through, e.g. a canal with ``T_S = 0``), solved by :func:`control.lqr`.  The
optimal control ``u = -K x`` splits into ``-K_f x_f - K_d d`` with ``x_f = [x_v, x_p]``; the
washout filter is then the linear system with input ``d`` (the aircraft cues) and state
``x_f``::

    x_f' = (A_ff - B_f K_f) x_f + (A_fd - B_f K_d) d + E_delta delta

where ``delta`` is the feedback input (measured minus modelled platform states, zero open
loop; see :func:`closed_loop`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..lti import state_space_matrices

__all__ = ["ChannelModel", "ChannelDesign", "vestibular_matrices", "coupled_model",
           "heave_model", "yaw_model", "solve", "riccati_residual", "closed_loop",
           "STABILITY_MARGIN"]


def vestibular_matrices(tf):
    """(A, B, C, D) of a SISO vestibular transfer function (python-control tf)."""
    return state_space_matrices(tf)


@dataclass
class ChannelModel:
    """One channel's augmented LQ model (all matrices float arrays).

    Attributes
    ----------
    A (n, n), B (n, m) : dynamics of ``x = [x_v, x_p, d]``.
    C_e (q, n), D_e (q, m) : perceived-error output.
    Q_e (q, q), R_p (n_p, n_p), R (m, m) : weights.
    n_v, n_p, n_d : sizes of the vestibular, platform and noise-filter parts.
    state_names : names of the n states.
    measured : indices (into x_p) of the platform states the feedback measures.
    """

    A: np.ndarray
    B: np.ndarray
    C_e: np.ndarray
    D_e: np.ndarray
    Q_e: np.ndarray
    R_p: np.ndarray
    R: np.ndarray
    n_v: int
    n_p: int
    n_d: int
    state_names: tuple
    measured: tuple

    @property
    def Q(self) -> np.ndarray:
        """State weight ``C_e' Q_e C_e + R_p`` (R_p on the platform block), (n, n)."""
        Q = self.C_e.T @ self.Q_e @ self.C_e
        p = slice(self.n_v, self.n_v + self.n_p)
        Q[p, p] += self.R_p
        return Q

    @property
    def N(self) -> np.ndarray:
        """Cross weight ``C_e' Q_e D_e``, (n, m)."""
        return self.C_e.T @ self.Q_e @ self.D_e

    @property
    def R_total(self) -> np.ndarray:
        """Control weight ``R + D_e' Q_e D_e``, (m, m)."""
        return self.R + self.D_e.T @ self.Q_e @ self.D_e


def _assemble(A_p, B_p, M_x, M_u, vest, bandwidths, Q_e, R_p, R, names, measured):
    """Build a :class:`ChannelModel` from platform kinematics and vestibular blocks.

    ``vest`` is a list of (A, B, C, D) per cue ``i``, driven by ``c_s,i - d_i`` with
    ``c_s = M_x x_p + M_u u``.
    """
    n_v = sum(v[0].shape[0] for v in vest)
    n_p, m = B_p.shape
    n_d = len(vest)
    n = n_v + n_p + n_d
    A, B = np.zeros((n, n)), np.zeros((n, m))
    C_e, D_e = np.zeros((n_d, n)), np.zeros((n_d, m))
    p = slice(n_v, n_v + n_p)
    k = 0
    for i, (a, b, c, d) in enumerate(vest):
        s = slice(k, k + a.shape[0])
        col_d = n_v + n_p + i
        A[s, s] = a                                   # x_v' = A_v x_v + B_v (c_s - d)
        A[s, p] = b @ M_x[i:i + 1]
        A[s, col_d] = -b[:, 0]
        B[s] = b @ M_u[i:i + 1]
        C_e[i, s] = c[0]                              # e = C_v x_v + D_v (c_s - d)
        C_e[i, p] = d[0, 0] * M_x[i]
        C_e[i, col_d] = -d[0, 0]
        D_e[i] = d[0, 0] * M_u[i]
        k += a.shape[0]
    A[p, p] = A_p                                     # platform kinematics
    B[p] = B_p
    A[n_v + n_p:, n_v + n_p:] = -np.diag(bandwidths)  # d' = -b d + white noise
    vnames = tuple(f"v{j}" for j in range(n_v))
    dnames = tuple(f"d{j}" for j in range(n_d))
    return ChannelModel(A, B, C_e, D_e, np.diag(Q_e), np.diag(R_p), np.diag(R), n_v, n_p,
                        n_d, vnames + tuple(names) + dnames, tuple(measured))


def _integrator_chain():
    """States [int x, x, x'] with x'' = u: A (3, 3), B (3, 1)."""
    A = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]])
    return A, np.array([[0.0], [0.0], [1.0]])


def coupled_model(otolith, canal, g_sign_g, w_f, w_w, w_int, w_x, w_v, w_tilt, r_a, r_w,
                  b_f, b_w):
    """Surge-pitch (``g_sign_g = +g``) or sway-roll (``-g``) channel.

    Platform states ``[int x, x, x', theta]``, controls ``u = [x'', theta']``; simulator cues
    ``f_s = x'' + g_sign_g theta`` (small-angle gravity component, m/s^2) and
    ``w_s = theta'`` (rad/s).  ``otolith``, ``canal`` are (A, B, C, D) of the models.
    """
    A3, B3 = _integrator_chain()
    A_p = np.zeros((4, 4))
    A_p[:3, :3] = A3
    B_p = np.zeros((4, 2))
    B_p[:3, :1] = B3
    B_p[3, 1] = 1.0                                    # theta' = u_2
    M_x = np.array([[0.0, 0.0, 0.0, g_sign_g], [0.0, 0.0, 0.0, 0.0]])
    M_u = np.array([[1.0, 0.0], [0.0, 1.0]])
    return _assemble(A_p, B_p, M_x, M_u, [otolith, canal], [b_f, b_w], [w_f, w_w],
                     [w_int, w_x, w_v, w_tilt], [r_a, r_w],
                     ("int_x", "x", "x_dot", "theta"), (1, 2, 3))


def heave_model(otolith, w_f, w_int, w_x, w_v, r_a, b_f):
    """Heave: platform states ``[int z, z, z']``, ``u = z''``, ``f_s = z''`` (deviation)."""
    A_p, B_p = _integrator_chain()
    return _assemble(A_p, B_p, np.zeros((1, 3)), np.ones((1, 1)), [otolith], [b_f], [w_f],
                     [w_int, w_x, w_v], [r_a], ("int_z", "z", "z_dot"), (1, 2))


def yaw_model(canal, w_w, w_int, w_psi, w_r, r_alpha, b_w):
    """Yaw: platform states ``[int psi, psi, psi']``, ``u = psi''``, ``w_s = psi'``."""
    A_p, B_p = _integrator_chain()
    return _assemble(A_p, B_p, np.array([[0.0, 0.0, 1.0]]), np.zeros((1, 1)), [canal], [b_w],
                     [w_w], [w_int, w_psi, w_r], [r_alpha], ("int_psi", "psi", "psi_dot"),
                     (1, 2))


@dataclass
class ChannelDesign:
    """The LQ solution of one channel: ``K`` (m, n), ``P`` (n, n), closed-loop poles."""

    model: ChannelModel
    K: np.ndarray
    P: np.ndarray
    poles: np.ndarray


STABILITY_MARGIN = 1e-4
"""rad/s: the slowest closed-loop pole a washout may have (a time constant of 2.8 h).  A
slower one is a platform integrator the weights leave free."""


def solve(model: ChannelModel) -> ChannelDesign:
    """Solve the channel's LQ problem with :func:`control.lqr` (cross term ``N``).

    Raises ValueError where there is no stabilising solution: whether the Riccati solver
    itself fails or returns a closed loop with a pole at ``Re s >= -STABILITY_MARGIN``
    (weights that leave an integrator free put a pole at 0, which the solver's rounding
    puts a little to one side or the other, or reports as a failure, machine by machine).
    """
    import control

    K, P, E = control.lqr(model.A, model.B, model.Q, model.R_total, model.N)
    E = np.asarray(E)
    if not np.all(np.isfinite(E)) or E.real.max() >= -STABILITY_MARGIN:
        raise ValueError(f"closed-loop pole at Re s = {E.real.max():.3g} rad/s, expected "
                         f"< -{STABILITY_MARGIN:g}")
    return ChannelDesign(model, np.asarray(K, float), np.asarray(P, float), E)


def riccati_residual(design: ChannelDesign) -> float:
    """Largest entry of ``A'P + PA - (PB + N) R^-1 (B'P + N') + Q``, relative to ``max|Q|``."""
    m, P = design.model, design.P
    S = P @ m.B + m.N
    res = m.A.T @ P + P @ m.A - S @ np.linalg.solve(m.R_total, S.T) + m.Q
    return float(np.abs(res).max() / max(np.abs(m.Q).max(), np.abs(P).max()))


def closed_loop(design: ChannelDesign):
    """The washout filter of one channel as continuous matrices.

    Returns ``(A_c, B_c, K_f, K_d, E_delta)``: ``x_f' = A_c x_f + B_c d + E_delta delta``,
    ``u = -K_f x_f - K_d d - K_m delta`` (``K_m`` the columns of ``K_f`` of the measured
    states, folded into ``E_delta``).  ``delta`` (len(measured),) is the measured minus the
    modelled value of the measured platform states: it replaces the model's values in the
    control law and in the simulator cues the vestibular models see, but not in the model's
    own kinematics (which integrate the command the servo follows).
    """
    m = design.model
    nf = m.n_v + m.n_p
    A, B, K = m.A, m.B, design.K
    A_ff, A_fd, B_f = A[:nf, :nf], A[:nf, nf:], B[:nf]
    K_f, K_d = K[:, :nf], K[:, nf:]
    idx = [m.n_v + i for i in m.measured]
    E_delta = np.zeros((nf, len(idx)))
    E_delta[:m.n_v] = A[:m.n_v][:, idx]              # simulator cues from the measured states
    E_delta -= B_f @ K_f[:, idx]                      # control law on the measured states
    return A_ff - B_f @ K_f, A_fd - B_f @ K_d, K_f, K_d, E_delta
