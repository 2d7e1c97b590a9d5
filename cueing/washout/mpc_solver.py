"""The real-time iteration of the MPC washout: one condensed QP per frame (CasADi ``conic``).

Decision variable: the move-blocked pose acceleration ``U`` (N*6,).  The poses and
velocities are exactly affine in ``U`` (:class:`~cueing.washout.mpc_model.GridMaps`); two
things are not, and both are linearised about the *linearisation plan* ``U_bar`` (the
previous plan shifted by one frame) from the same initial state:

- the actuator lengths of eq. (3): ``L(P_i) ~ L(P_bar_i) + J(P_bar_i) (P_i - P_bar_i)`` with
  ``J`` the leg Jacobian of CasADi's ``jacobian`` of the symbolic lengths;
- the platform's cues ``c = [T(beta)(a - g_I), E(beta)^-1 beta_dot]`` at the block midpoints.

Cost (each term a sum over blocks weighted by the block duration ``h_i``): perceived
simulator minus perceived aircraft cues at the block ends (the linear vestibular models),
the cue error itself at the block midpoints (``weight_cue_f``, ``weight_cue_w``: what the
perception-threshold score of :mod:`cueing.perception.thresholds` measures),
excursion and pose rate at the block ends (washout towards neutral), acceleration (effort)
and its change between blocks (effort rate).  Constraints on every block end ``i``:

- ``L_min + m_i <= L(P_i) <= L_max - m_i`` (linearised exact lengths), with the margin
  ``m_i = stroke_margin + stroke_margin_far * tau_i / T`` growing along the horizon, where
  the plan may differ most from the one it is linearised about;
- ``|J(P_bar_i) V_i| <= v_leg``, ``|J(P_bar_i) u_i| <= a_leg`` (actuator rate and
  acceleration through the leg Jacobian, the ``J_dot V`` term neglected, covered by
  ``rate_margin``);
- ``|V_i| <= `` Table I rates, ``|u_i| <= `` Table I accelerations;
- ``V_N = 0``: the plan ends at rest inside the stroke, so the platform can always stop
  (the strictest form of the stoppability constraint ``v^2 + 2 (q_max - q) a_min <= 0``).

Three constraints of issue 21:

- the *added rotation* (tilt rate): the attitude rates at every block end
  (``phi', theta', psi'``, against the aircraft's ``p, q, r`` of that block) lie in
  ``[min(w_ac, 0, w_ac^+ - w_t), max(w_ac, 0, w_ac^- + w_t)]`` (``w_ac^+ = max(w_ac, 0)``,
  ``w_ac^- = min(w_ac, 0)``), ``w_t`` the ``tilt_rate_limit``: the platform rotates below
  the tilt-coordination threshold or, the aircraft's way, no faster than the aircraft; so
  it never adds more than ``w_t`` to the aircraft's rotation, never rotates faster than
  both, and rotates against the aircraft only by what the aircraft's rate leaves of the
  threshold (not at all while the aircraft turns faster than it: no wrong-way cue).  These are the Table I rate rows with tighter bounds (no
  new rows, nothing linearised); where the current rate cannot reach the interval by a
  block end at 90 % of the Table I acceleration (the aircraft's rate just fell), that
  block's bound is what it can reach;
- what the servo can track (:mod:`cueing.washout.mpc_servo`): the predicted tracking error
  ``c1 V_i + c2 u_i + c3 (u_i - u_{i-1}) / hm_i`` per pose axis within
  ``servo_spec_fraction`` x the paper's position specification at the first
  :data:`SERVO_BLOCKS` block ends, an exact-penalty soft constraint: one slack ``s >= 0``
  per pose axis, priced ``PENALTY s + s^2`` (zero whenever the rows are feasible).  Further
  ahead the Table I rate alone keeps ``|c1 V|`` inside the bound and the blocks are long;
- no false rotational cue: the platform's perceived ``p, q, r`` at every block end (the
  canal rows of ``Ox x_sim + Oc c(U)``, the map of the cost) inside the interval of
  :func:`perceived_rotation_bounds` of the aircraft's perceived rotation
  (``false_rotation_fraction``), an exact-penalty soft constraint with one slack per axis.

The QP has a fixed dense structure and is built once as a CasADi ``conic``; each frame only
its numbers change and the previous primal and dual solutions warm-start it.  With daqp it
is handed over as a least-distance problem, the rows that rarely bind checked at the answer
instead of posed (:mod:`cueing.washout.mpc_qp`, :meth:`RTIProblem.optional_rows`).
"""

from __future__ import annotations

import numpy as np

from ..perception.thresholds import PERCEPTION_THRESHOLDS
from .mpc_model import GridMaps, KinematicFunctions, PerceptionMaps, prediction_grid
from ..platform.actuators import ServoParams
from .mpc_qp import DirectQP, LDPQP, small_matmul, solver_options
from .mpc_servo import ServoRows

__all__ = ["RTIProblem", "Prepared", "QPSolution", "solver_options", "perceived_rotation_bounds",
           "PENALTY", "N_SLACK", "SERVO_BLOCKS"]

PENALTY = 1e6
"""Linear price of the soft rows' slacks: per m or rad of servo error (translations,
rotations), per rad/s of perceived rotation."""

N_SLACK = 9
"""Slacks: the servo error of the six pose axes, then the perceived rotation (p, q, r)."""

SERVO_BLOCKS = 6
"""Block ends with servo-error rows (0.2 s of horizon at the defaults)."""


class QPSolution:
    """One frame's QP result: ``U`` (N, 6), ``success``, ``status`` (str), ``slack`` (9,)."""

    __slots__ = ("U", "success", "status", "slack")

    def __init__(self, U, success, status, slack=None):
        self.U, self.success, self.status = U, success, status
        self.slack = np.zeros(N_SLACK) if slack is None else slack


class Prepared:
    """What :meth:`RTIProblem.prepare` keeps for :meth:`RTIProblem.complete`: ``H``
    (nv, nv), ``A`` (nc, nv), the gradient's state part ``g_const`` and maps ``Mt``,
    ``Mc`` (6N, 6N), the affine cues ``c`` and perceived cues ``y_sim`` with zero input
    (6N,), the length rows' offset ``off`` and leg rates ``Jv0`` (6N,), the initial rate
    ``v0`` (6,) and the servo rows' bounds ``lb_soft``, ``ub_soft``."""

    __slots__ = ("H", "A", "g_const", "Mt", "Mc", "c", "y_sim", "off", "Jv0", "v0",
                 "lb_soft", "ub_soft")

    def __init__(self, *values):
        for name, value in zip(self.__slots__, values, strict=True):
            setattr(self, name, value)


def perceived_rotation_bounds(y_ac, fraction: float):
    """Bounds (lo, hi) on the platform's perceived rotation where it is no false cue.

    ``y_ac`` (..., 3): the aircraft's perceived p, q, r (rad/s, the canal model).  The
    platform's perceived rate is a false rotational cue
    (:func:`cueing.perception.metrics.false_cues`) above the perception threshold ``th``
    (:data:`PERCEPTION_THRESHOLDS`) where the aircraft's is below it, or beyond ``-th``
    against the aircraft's sign; the rest is the interval ``lo <= y <= hi`` with
    ``lo = -fraction th`` (``-inf`` where ``y_ac <= -th_free``) and ``hi = fraction th``
    (``inf`` where ``y_ac >= th_free``).  ``th_free = th / min(fraction, 1)``: the
    aircraft's rotation frees the platform's only clearly above the threshold, a margin
    for the frame or two by which the prediction may miss the aircraft's crossing.
    """
    th = np.asarray(PERCEPTION_THRESHOLDS[3:])
    free = th / min(fraction, 1.0)
    y_ac = np.asarray(y_ac, float)
    lo = np.where(y_ac <= -free, -np.inf, -fraction * th)
    hi = np.where(y_ac >= free, np.inf, fraction * th)
    return lo, hi


def _kron6(S):
    return np.kron(S, np.eye(6))


class RTIProblem:
    """The condensed QP of the MPC washout, built once.

    Parameters
    ----------
    platform : cueing.Platform
    dt : float
        Frame period, s.
    params : MPCParams
    g : float
        Gravity, m/s^2.
    leg_limits : (float, float)
        Actuator rate (m/s) and acceleration (m/s^2) limits.
    """

    def __init__(self, platform, dt, params, g, leg_limits):
        self.params = params
        self.grid = GridMaps(prediction_grid(dt, params.horizon, params.knots))
        n = self.n = self.grid.n
        self.kin = KinematicFunctions(platform, n, g)
        self.perc = PerceptionMaps(dt, self.grid.h, params.canal, params.otolith)
        self.neutral = platform.neutral_pose.copy()
        self.kin_upper, self.kin_lower = platform.upper_points, platform.lower_points
        self.f_ref = np.array([0.0, 0.0, -g])
        self._c_ref = np.concatenate([self.f_ref, np.zeros(3)])
        self._limits(platform, params, leg_limits)
        self._weights(params)
        self.set_servo(None)
        self._build_solver()

    def set_servo(self, servo):
        """The servo whose tracking the plan respects (a ``ServoParams``; None: the default
        ``ServoParams()``, 8 Hz, 0.7, 5 ms, feed-forward)."""
        sr = ServoRows(self.grid, ServoParams() if servo is None else servo,
                       self.params.servo_spec_fraction, SERVO_BLOCKS)
        Ss = np.tile(np.eye(6, N_SLACK), (sr.n, 1))
        self.servo_rows, self._A_soft = sr, np.block([[sr.M, -Ss], [sr.M, Ss]])

    def _build_solver(self):
        nu, nc = 6 * self.n, self._n_rows()
        nv = nu + N_SLACK
        self._A_all = np.zeros((nc, nv))
        n3, top = 3 * self.n, nc - 6 * self.n                # the perceived-rotation rows
        Sp = np.tile(np.eye(3), (self.n, 1))
        self._A_all[top:top + n3, nu + 6:] = -Sp
        self._A_all[top + n3:, nu + 6:] = Sp
        opts = solver_options(self.params.solver)
        if self.params.solver == "daqp":
            self.qp = LDPQP(nu, N_SLACK, nc, self.optional_rows(), opts)
        else:
            self.qp = DirectQP(self.params.solver, nv, nc, opts)

    def optional_rows(self):
        """Rows the daqp QP leaves out until they bind (:class:`~cueing.washout.mpc_qp.LDPQP`),
        of ``A``'s rows followed by the input box: the actuator rates and accelerations
        ``|J V|``, ``|J u|``, the servo and perceived-rotation rows and the box
        ``|u| <=`` Table I.  Measured on the
        takeoff and landing (9,302 QPs): the leg rows never bind, the servo rows on 73 QPs
        in four runs of consecutive frames, the box on 25; the length and pose-rate rows
        (with the tilt bounds and the terminal rest) bind on most frames and are always posed.
        The perceived-rotation rows bind in runs of frames (the default run: every row posed
        on 1275 of 5351 takeoff and 900 of 3951 landing frames); posing them always instead
        gave the same median step time on the takeoff."""
        n = self.n
        return np.concatenate([np.arange(6 * n, 18 * n), np.arange(24 * n, self._n_rows()),
                               self._n_rows() + np.arange(6 * n)])

    # -- built once ----------------------------------------------------------------
    def _limits(self, platform, params, leg_limits):
        keep = 1.0 - params.rate_margin
        lim = platform.limits
        self.v_tab = keep * (lim.velocity if lim is not None else np.full(6, 1.0))
        self.a_tab = keep * (lim.acceleration if lim is not None else np.full(6, 5.0))
        self.v_leg, self.a_leg = keep * leg_limits[0], keep * leg_limits[1]
        lo, hi = platform.length_limits
        g = self.grid
        far = params.stroke_margin_far * (g.tau / g.tau[-1])      # grows along the horizon
        margin = np.repeat(params.stroke_margin + far, 6)          # (N*6,) per length row
        self.L_lo, self.L_hi = lo + margin, hi - margin
        self.SpF, self.SvF = _kron6(g.Sp), _kron6(g.Sv)
        self.lbx = -np.tile(self.a_tab, self.n)
        self.ubx = -self.lbx
        self.lbx_all = np.concatenate([self.lbx, np.zeros(N_SLACK)])
        self.ubx_all = np.concatenate([self.ubx, np.full(N_SLACK, np.inf)])
        self.g_slack = np.full(N_SLACK, PENALTY)
        n = self.n                                        # the rate bounds' constant parts
        self._v_hi = np.tile(self.v_tab, n)
        self._att = (np.arange(n)[:, None] * 6 + np.array([5, 4, 3])).ravel()  # phi', theta', psi'
        self._reach = np.repeat(g.tau, 3) * 0.9 * np.tile(self.a_tab[[5, 4, 3]], n)
        self._rot = (np.arange(n)[:, None] * 6 + np.array([3, 4, 5])).ravel()  # p, q, r

    def _n_rows(self):
        return 30 * self.n + 12 * min(SERVO_BLOCKS, self.n)

    def _weights(self, p):
        g, n = self.grid, self.n
        h = g.h
        self.w_track = np.sqrt(np.outer(h, np.concatenate([p.weight_f, p.weight_w])).ravel())
        self.w_cue = np.sqrt(np.outer(h, np.concatenate([p.weight_cue_f, p.weight_cue_w])).ravel())
        wp = np.outer(h, p.weight_pose).ravel()
        wv = np.outer(h, p.weight_velocity).ravel()
        wa = np.outer(h, p.weight_acceleration).ravel()
        D = np.eye(n) - np.eye(n, k=-1)                   # u_i - u_{i-1}, u_{-1} given
        hm = np.concatenate([[h[0]], 0.5 * (h[1:] + h[:-1])])
        wj = np.outer(1.0 / hm, p.weight_jerk).ravel()
        DF = _kron6(D)
        self.wp, self.wv, self.wj = wp, wv, wj
        self.DF = DF
        self.H_const = (self.SpF.T * wp) @ self.SpF + (self.SvF.T * wv) @ self.SvF \
            + np.diag(wa) + (DF.T * wj) @ DF

    def _gradient_const(self, p0, v0, u_prev):
        """Gradient of the washout, rate and jerk terms for the initial state."""
        g = self.grid
        P0 = (p0 + g.tau[:, None] * v0).ravel()
        V0 = np.tile(v0, self.n)
        J0 = np.zeros(6 * self.n)
        J0[:6] = -u_prev
        return self.SpF.T @ (self.wp * P0) + self.SvF.T @ (self.wv * V0) \
            + self.DF.T @ (self.wj * J0)

    # -- every frame ---------------------------------------------------------------
    def linearise(self, p0, v0, u_prev, U_bar):
        """Length and cue linearisations for the state (p0, v0) and the plan ``U_bar``.

        Lengths along the plan's trajectory (block ends); cues at the block midpoints of the
        plan (``cue_linearisation: plan``) or at the current state for every block
        (``current``, the default: the cost model then does not depend on the far part of
        the previous plan, which keeps the real-time iteration from alternating between
        two far-apart plans).  Returns the block-end poses P (N, 6), lengths L and leg
        Jacobians J (N, 6, 6), and the cue linearisation points and Jacobians.
        """
        g = self.grid
        P, _, Pm, Vm = g.trajectory(p0, v0, U_bar)
        L, J = self.kin.length_jacobians(P + self.neutral)
        if self.params.cue_linearisation == "current":
            Ub, Pm, Vm = (np.broadcast_to(x, (self.n, 6)) for x in (u_prev, p0, v0))
        else:
            Ub = U_bar
        cues = self.kin.cue_jacobians(np.ascontiguousarray(Ub), np.ascontiguousarray(Pm),
                                      np.ascontiguousarray(Vm))
        return P, L, J, (Ub, Pm, Vm), cues

    def _blocks(self, J, S):
        """Rows ``blockdiag(J_i) kron(S, I6)``: (N*r, N*6) from J (N, r, 6) and S (N, N)."""
        n = self.n
        return (J[:, :, None, :] * S[:, None, :, None]).reshape(J.shape[1] * n, 6 * n)

    def soft_rows(self, v0, u_prev):
        """The servo-error rows (A (12K, 6N + 6), lba, uba), K = SERVO_BLOCKS: an upper and
        a lower row per pose axis and block end, each with its axis's slack."""
        sr = self.servo_rows
        m = sr.offset(v0, u_prev)
        inf = np.full(6 * sr.n, np.inf)
        return self._A_soft, np.concatenate([-inf, -sr.bound - m]), \
            np.concatenate([sr.bound - m, inf])

    def rate_bounds(self, v0, c_ac):
        """Bounds (lo, hi) (N*6,) on the block-end pose rates ``V``: Table I, the terminal
        rest, and the tilt-rate interval on the attitude rates (see the module)."""
        n, att, reach = self.n, self._att, self._reach
        hi, lo = self._v_hi.copy(), -self._v_hi
        wa, wt = np.asarray(c_ac)[:, 3:6].ravel(), self.params.tilt_rate_limit
        w0 = np.tile(np.asarray(v0, float)[[5, 4, 3]], n)
        up = np.maximum(np.maximum(wa, 0.0), wt + np.minimum(wa, 0.0))
        dn = np.minimum(np.minimum(wa, 0.0), np.maximum(wa, 0.0) - wt)
        hi[att] = np.minimum(hi[att], np.maximum(up, w0 - reach))
        lo[att] = np.maximum(lo[att], np.minimum(dn, w0 + reach))
        hi[-6:] = lo[-6:] = 0.0                           # terminal rest
        return lo, hi

    def perceived_bounds(self, y_sim, y_ac):
        """Bounds (lo, hi) (3N,) of the perceived-rotation rows ``OcGc[rot] U`` (the
        perception map of the input at the block ends' p, q, r), from the perceived cues
        with zero input ``y_sim`` and of the aircraft ``y_ac`` (6N,)
        (:func:`perceived_rotation_bounds`)."""
        rot = self._rot
        lo, hi = perceived_rotation_bounds(y_ac[rot].reshape(self.n, 3),
                                           self.params.false_rotation_fraction)
        return lo.ravel() - y_sim[rot], hi.ravel() - y_sim[rot]

    def prepare(self, p0, v0, u_prev, U_bar, x_sim) -> "Prepared":
        """The part of the QP the aircraft's cue does not enter (the real-time iteration's
        preparation phase): the linearisations, ``H``, ``A`` and what the gradient and the
        bounds need of them, for the state (p0, v0), the last input, the plan ``U_bar``
        and the simulator's vestibular state ``x_sim`` (nx,).  The QP solver's own part
        (the daqp factorisation of ``H``) is prepared too."""
        g, n = self.grid, self.n
        _, L, J, (u_l, p_l, v_l), (c, Ja, Jq, Jv) = self.linearise(p0, v0, u_prev, U_bar)
        A_soft, lb_soft, ub_soft = self.soft_rows(v0, u_prev)
        Gc = self._blocks(Jq, g.Sm) + self._blocks(Jv, g.Svm)
        idx = np.arange(n)
        Gc.reshape(n, 6, n, 6)[idx, :, idx, :] += Ja
        _, _, Pm_free = g.free(p0, v0)
        c = c - self._c_ref                              # f relative to (0, 0, -g)
        c = c - np.einsum("iab,ib->ia", Ja, u_l) + np.einsum("iab,ib->ia", Jq, Pm_free - p_l) \
            + np.einsum("iab,ib->ia", Jv, v0 - v_l)      # c(U) = c + Gc U, exactly affine
        perc = self.perc
        OcGc = small_matmul(perc.Oc, Gc)
        y_sim = perc.Ox @ x_sim + perc.Oc @ c.ravel()    # perceived, zero input
        Mt = self.w_track[:, None] * OcGc
        nu = 6 * n
        H = np.eye(nu + N_SLACK)                          # s^2 on the slacks
        Mc = self.w_cue[:, None] * Gc                     # the cues themselves, unfiltered
        H[:nu, :nu] = self.H_const + small_matmul(Mt.T, Mt) + small_matmul(Mc.T, Mc)
        A_len = self._blocks(J, g.Sp)
        A_la = np.zeros((6 * n, 6 * n))
        A_la.reshape(n, 6, n, 6)[idx, :, idx, :] = J
        A = self._A_all                                   # the soft rows never change
        A[:6 * n, :nu], A[6 * n:12 * n, :nu] = A_len, self._blocks(J, g.Sv)
        A[12 * n:18 * n, :nu], A[18 * n:24 * n, :nu] = A_la, self.SvF
        top = 24 * n + A_soft.shape[0]
        A[24 * n:top] = A_soft
        A[top:top + 3 * n, :nu] = A[top + 3 * n:, :nu] = OcGc[self._rot]
        prep = Prepared(H, A, self._gradient_const(p0, v0, u_prev), Mt, Mc, c.ravel(),
                        y_sim, A_len @ U_bar.ravel() - L.ravel(),
                        np.einsum("ila,a->il", J, v0).ravel(), v0, lb_soft, ub_soft)
        self.qp.prepare(H, A)
        return prep

    def complete(self, prep: "Prepared", x_ac, c_ac):
        """The rest of the QP for the aircraft (the feedback phase): gradient, lba, uba,
        from its vestibular state ``x_ac`` (nx,) and its cues over the horizon ``c_ac``
        (N, 6), ``f`` relative to ``(0, 0, -g)``."""
        n, perc = self.n, self.perc
        y_ac = perc.Ox @ x_ac + perc.Oc @ c_ac.ravel()
        mt = self.w_track * (prep.y_sim - y_ac)
        mc = self.w_cue * (prep.c - c_ac.ravel())
        grad = np.concatenate([prep.g_const + prep.Mt.T @ mt + prep.Mc.T @ mc, self.g_slack])
        vtab_lo, vtab = (b - np.tile(prep.v0, n) for b in self.rate_bounds(prep.v0, c_ac))
        lo_p, hi_p = self.perceived_bounds(prep.y_sim, y_ac)
        inf = np.full(3 * n, np.inf)
        lba = np.concatenate([self.L_lo + prep.off, -self.v_leg - prep.Jv0,
                              np.full(6 * n, -self.a_leg), vtab_lo, prep.lb_soft, -inf, lo_p])
        uba = np.concatenate([self.L_hi + prep.off, self.v_leg - prep.Jv0,
                              np.full(6 * n, self.a_leg), vtab, prep.ub_soft, hi_p, inf])
        return grad, lba, uba

    def assemble(self, p0, v0, u_prev, U_bar, vest, c_ac):
        """QP data (H, g, A, lba, uba) for the state, the plan and the reference:
        :meth:`prepare` then :meth:`complete`.

        ``vest`` is the simulator's and the aircraft's vestibular states (nx,) each,
        ``c_ac`` the aircraft cues over the horizon (N, 6), ``f`` relative to ``(0, 0, -g)``.
        """
        prep = self.prepare(p0, v0, u_prev, U_bar, vest[0])
        grad, lba, uba = self.complete(prep, vest[1], c_ac)
        return prep.H, grad, prep.A, lba, uba

    def solve(self, p0, v0, u_prev, U_bar, vest, c_ac, warm: bool = True,
              prepared: "Prepared | None" = None) -> QPSolution:
        """One real-time iteration: assemble and solve the QP, warm-started from ``U_bar``
        and the last solve's multipliers (:mod:`cueing.washout.mpc_qp`).  ``vest``: the
        simulator's and the aircraft's vestibular states.  ``prepared``: this frame's
        :meth:`prepare` for the same (p0, v0, u_prev, U_bar, vest[0]), done ahead (the
        last thing prepared: the QP solver holds its factorisation); None: prepare now."""
        prep = self.prepare(p0, v0, u_prev, U_bar, vest[0]) if prepared is None else prepared
        grad, lba, uba = self.complete(prep, vest[1], c_ac)
        x0 = np.concatenate([U_bar.ravel(), np.zeros(N_SLACK)]) if warm else None
        x, ok, status = self.qp.solve_prepared(grad, lba, uba, self.lbx_all, self.ubx_all, x0)
        U = x[:-N_SLACK].reshape(self.n, 6)
        if ok and self._satisfies(prep.A, lba, uba, x):
            self.qp.keep_duals()
        elif ok:
            ok, status = False, "answer violates the QP constraints"
        return QPSolution(U, ok, status, x[-N_SLACK:])

    def _satisfies(self, A, lba, uba, x, tol: float = 1e-5) -> bool:
        """The solver's answer is finite and meets the QP's constraints (to ``tol``)."""
        if not np.all(np.isfinite(x)):
            return False
        r = A @ x
        return bool(np.all(r >= lba - tol) and np.all(r <= uba + tol)
                    and np.all(x >= self.lbx_all - tol) and np.all(x <= self.ubx_all + tol))

    def reset_duals(self):
        """Forget the dual warm start (after a fallback or a reset)."""
        self.qp.reset_duals()
