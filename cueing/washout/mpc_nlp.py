"""The straightforward formulation of the MPC washout's problem: CasADi Opti + ipopt.

The same horizon, grid, cost and limits as :class:`~cueing.washout.mpc_solver.RTIProblem`,
but nothing linearised: the exact actuator lengths (eq. 3), their exact rates
``J(P_i) V_i`` and accelerations ``J(P_i) u_i`` through the leg Jacobian, and the exact cues
``T(beta)(a - g_I)``, ``E(beta)^-1 beta_dot``, solved to convergence by ipopt, warm-started
(primal and dual) from the shifted previous solution.  It is the baseline the benchmark
compares the real-time iteration with (``solver: ipopt``); it is not real time.
"""

from __future__ import annotations

import numpy as np

from .mpc_model import casadi_leg_lengths
from .mpc_solver import N_SLACK, PENALTY, QPSolution, RTIProblem, perceived_rotation_bounds

__all__ = ["NLPProblem", "IPOPT_OPTIONS"]

IPOPT_OPTIONS = {"print_time": False, "expand": True,
                 "ipopt": {"print_level": 0, "sb": "yes", "tol": 1e-6, "max_iter": 200,
                           "warm_start_init_point": "yes", "mu_init": 1e-3}}


class NLPProblem(RTIProblem):
    """The nonlinear program in CasADi Opti (same constructor as :class:`RTIProblem`)."""

    def _build_solver(self):
        import casadi as ca

        n = self.n
        opti = ca.Opti()
        U, S = opti.variable(6 * n), opti.variable(N_SLACK)   # S: PENALTY x the slacks
        p0, v0, u_prev = opti.parameter(6), opti.parameter(6), opti.parameter(6)
        xs, xa = opti.parameter(self.perc.nx), opti.parameter(self.perc.nx)
        c_ac, rot_lo, rot_hi = opti.parameter(6 * n), opti.parameter(3 * n), opti.parameter(3 * n)
        g = self.grid
        tau, tau_m = (ca.DM(np.kron(x, np.ones(6))) for x in (g.tau, g.tau_mid))
        rep = lambda x: ca.repmat(x, n, 1)
        P = rep(p0) + tau * rep(v0) + ca.DM(self.SpF) @ U
        V = rep(v0) + ca.DM(self.SvF) @ U
        Pm = rep(p0) + tau_m * rep(v0) + ca.DM(np.kron(g.Sm, np.eye(6))) @ U
        Vm = rep(v0) + ca.DM(np.kron(g.Svm, np.eye(6))) @ U
        as6 = lambda x: ca.reshape(x, 6, n)
        c = ca.reshape(self.kin.cues_sym.map(n)(as6(U), as6(Pm), as6(Vm)), 6 * n, 1)
        c = c - rep(ca.DM(np.concatenate([self.f_ref, np.zeros(3)])))
        y_sim = ca.DM(self.perc.Ox) @ xs + ca.DM(self.perc.Oc) @ c
        e = y_sim - ca.DM(self.perc.Ox) @ xa - ca.DM(self.perc.Oc) @ c_ac
        jerk = ca.DM(self.DF) @ U - ca.vertcat(u_prev, ca.DM.zeros(6 * n - 6))
        wa = np.diag(self.H_const - (self.SpF.T * self.wp) @ self.SpF
                     - (self.SvF.T * self.wv) @ self.SvF - (self.DF.T * self.wj) @ self.DF)
        opti.minimize(ca.sumsqr(ca.DM(self.w_track) * e)
                      + ca.sumsqr(ca.DM(self.w_cue) * (c - c_ac)) + ca.dot(ca.DM(self.wp), P * P)
                      + ca.dot(ca.DM(self.wv), V * V) + ca.dot(ca.DM(wa), U * U)
                      + ca.dot(ca.DM(self.wj), jerk * jerk)
                      + ca.sum1(S) + ca.sumsqr(S / PENALTY))
        self._soft(opti, U, S, (V, rep), (v0, u_prev, c_ac))
        y_rot = ca.DM(np.eye(6 * n)[self._rot]) @ y_sim      # perceived p, q, r
        Sp = ca.repmat(S[6:] / PENALTY, n, 1)
        opti.subject_to(y_rot - Sp <= rot_hi)
        opti.subject_to(y_rot + Sp >= rot_lo)
        q, r = ca.MX.sym("q", 6), ca.MX.sym("r", 6)
        L = casadi_leg_lengths(self.kin_upper, self.kin_lower, q + ca.DM(self.neutral))
        legs = ca.Function("legs", [q, r], [L, ca.jacobian(L, q) @ r]).map(n)
        L_all, Lv = legs(as6(P), as6(V))
        _, La = legs(as6(P), as6(U))
        opti.subject_to(opti.bounded(self.L_lo, ca.vec(L_all), self.L_hi))
        opti.subject_to(opti.bounded(-self.v_leg, ca.vec(Lv), self.v_leg))
        opti.subject_to(opti.bounded(-self.a_leg, ca.vec(La), self.a_leg))
        vt = np.tile(self.v_tab, n - 1)
        opti.subject_to(opti.bounded(-vt, V[:-6], vt))
        opti.subject_to(V[-6:] == 0)
        opti.subject_to(opti.bounded(self.lbx, U, self.ubx))
        opti.solver("ipopt", IPOPT_OPTIONS)
        self.opti, self._U, self._S = opti, U, S
        self._par = (p0, v0, u_prev, xs, xa, c_ac, rot_lo, rot_hi)
        self._lam = None

    def _soft(self, opti, U, S, traj, par):
        """The tilt-rate bounds of :meth:`RTIProblem.rate_bounds` and the servo rows of
        :meth:`RTIProblem.soft_rows`, on parameters."""
        import casadi as ca

        n = self.n
        V, rep = traj
        v0, u_prev, c_ac = par
        att = (np.arange(n)[:, None] * 6 + np.array([5, 4, 3])).ravel()
        sel = ca.DM(np.eye(6 * n)[att])
        wa = ca.DM(np.eye(6 * n)[(np.arange(n)[:, None] * 6 + np.array([3, 4, 5])).ravel()]) @ c_ac
        wt = self.params.tilt_rate_limit
        reach = np.repeat(self.grid.tau, 3) * 0.9 * np.tile(self.a_tab[[5, 4, 3]], n)
        w0 = sel @ rep(v0)
        vt = np.tile(self.v_tab[[5, 4, 3]], n)
        up = ca.fmax(ca.fmax(wa, 0), wt + ca.fmin(wa, 0))
        dn = ca.fmin(ca.fmin(wa, 0), ca.fmax(wa, 0) - wt)
        opti.subject_to(sel @ V <= ca.fmin(vt, ca.fmax(up, w0 - reach)))
        opti.subject_to(sel @ V >= ca.fmax(-vt, ca.fmin(dn, w0 + reach)))
        sr = self.servo_rows
        m = sr.c1 * rep(v0)[:6 * sr.n] - ca.vertcat(sr.jerk0 * u_prev,
                                                     ca.DM.zeros(6 * sr.n - 6))
        E, Ss = ca.DM(sr.M) @ U + m, ca.repmat(S[:6] / PENALTY, sr.n, 1)
        opti.subject_to(E - Ss <= sr.bound)
        opti.subject_to(E + Ss >= -sr.bound)
        opti.subject_to(S >= 0)

    def set_servo(self, servo):
        """As :meth:`RTIProblem.set_servo`; the program is rebuilt with the new rows."""
        super().set_servo(servo)
        if hasattr(self, "opti"):
            self._build_solver()

    def solve(self, p0, v0, u_prev, U_bar, vest, c_ac, warm: bool = True) -> QPSolution:
        """Solve the nonlinear program from (p0, v0), warm-started at ``U_bar``; ``vest``
        the simulator's and the aircraft's vestibular states."""
        opti = self.opti
        y_ac = self.perc.Ox @ vest[1] + self.perc.Oc @ np.ravel(c_ac)
        lo, hi = perceived_rotation_bounds(y_ac[self._rot].reshape(self.n, 3),
                                           self.params.false_rotation_fraction)
        big = 1e3                                         # rad/s: no bound (ipopt: finite)
        values = (p0, v0, u_prev, vest[0], vest[1], np.ravel(c_ac),
                  np.clip(lo.ravel(), -big, big), np.clip(hi.ravel(), -big, big))
        for par, val in zip(self._par, values):
            opti.set_value(par, val)
        opti.set_initial(self._U, U_bar.ravel() if warm else np.zeros(6 * self.n))
        if warm and self._lam is not None:
            opti.set_initial(opti.lam_g, self._lam)
        try:
            sol = opti.solve()
        except RuntimeError:
            return QPSolution(np.asarray(opti.debug.value(self._U)).reshape(self.n, 6), False,
                              str(opti.stats().get("return_status", "failed")))
        self._lam = sol.value(opti.lam_g)
        return QPSolution(np.asarray(sol.value(self._U)).reshape(self.n, 6), True, "")

    def reset_duals(self):
        self._lam = None
