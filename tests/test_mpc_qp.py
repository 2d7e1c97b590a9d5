"""The MPC washout's QP as daqp gets it (cueing/washout/mpc_qp.py): the least-distance form
with the leg-Jacobian rows checked instead of posed gives the answer of the whole QP, posed
as it is (DirectQP, every row, cold start), on recorded frames with active limits."""

from __future__ import annotations

import numpy as np
import pytest

import aircraft
from cueing.platform.actuators import actuator_limits
from cueing.washout.mpc import MPCParams, MPCWashout
from cueing.washout.mpc_qp import LDPQP, DirectQP
from cueing.washout.mpc_solver import N_SLACK, RTIProblem, solver_options

DT = 0.01


def _tight(langley, shrink=0.6):
    """The Langley geometry with the stroke shrunk about the neutral lengths (the MPC tests'
    tight stroke, :func:`tests.test_mpc_washout._tight_platform`)."""
    from test_mpc_washout import _tight_platform

    return _tight_platform(langley, shrink)


def _record(wash, frames, start=0):
    """The QPs (H, g, A, lba, uba) of an open-loop run of an aggressive takeoff."""
    cues = aircraft.profile("takeoff", dt=DT, accel=4.0, rotation_time=2.0, pitch_deg=18)
    t, f, w = (np.asarray(a)[:frames] for a in (cues.t, cues.specific_force,
                                                 cues.angular_velocity))
    qps = []
    complete = wash.problem.complete

    def spy(prep, *args):                        # every QP solved: its prepared part, the rest
        grad, lba, uba = out = complete(prep, *args)
        qps.append(tuple(np.array(a, copy=True) for a in (prep.H, grad, prep.A, lba, uba)))
        return out

    wash.problem.complete = spy
    wash.run(t, f, w)
    return qps[start:], wash


def _reference(problem, qp):
    """The whole QP, every row, posed as it is, cold-started (daqp)."""
    H, g, A, lba, uba = qp
    ref = DirectQP("daqp", A.shape[1], A.shape[0], solver_options("daqp"))
    x, ok, _ = ref.solve(H, g, A, lba, uba, problem.lbx_all, problem.ubx_all, None)
    assert ok
    return x


def _violation(qp, x):
    """The largest violation of a row of ``A`` by ``x``."""
    r = qp[2] @ x
    return float(max(0.0, np.max(qp[3] - r), np.max(r - qp[4])))


def _objective(qp, x):
    H, g = qp[0], qp[1]
    return 0.5 * x @ H @ x + g @ x


@pytest.fixture(scope="module")
def recorded(langley):
    qps, wash = _record(MPCWashout(DT, platform=_tight(langley)), 700, start=200)
    return qps, wash


def test_recorded_frames_have_active_limits(recorded):
    """The frames test something: length rows bind on many of them."""
    qps, wash = recorded
    pb = wash.problem
    active = 0
    for qp in qps[::10]:
        x = _reference(pb, qp)
        r = qp[2][:6 * pb.n] @ x
        active += np.any(np.minimum(r - qp[3][:6 * pb.n], qp[4][:6 * pb.n] - r) < 1e-7)
    assert active >= 10


def test_least_distance_form_gives_the_whole_qps_answer(recorded):
    """Frame by frame, warm-started as in the run, against the whole QP cold-started: the
    same objective to 1e-9 (relative) plus what the rows' multipliers make of the two
    answers' row violations (each feasible to ~1e-10 only: a point that violates rows by
    ``v`` can lie below the optimum by ``sum |lambda| v``; the perceived-rotation rows
    carry multipliers up to ~1e3), the same plan in the Hessian's norm
    (``dx^T H dx <= 1e-9 |f|``: a strictly convex QP's optimum is unique in that norm), and
    the same plan to 1e-9 on nearly every frame.  (On a few frames the Hessian is nearly flat
    along some direction, condition ~2.5e6, and the plan is determined only to ~1e-5 by any
    solver's tolerance: qpOASES cold-started differs from daqp by 2.8e-5 on one of them.)"""
    qps, wash = recorded
    pb = wash.problem
    ldp = LDPQP(6 * pb.n, N_SLACK, qps[0][2].shape[0], pb.optional_rows(),
                solver_options("daqp"))
    dx = []
    for k, qp in enumerate(qps):
        x, ok, _ = ldp.solve(*qp, pb.lbx_all, pb.ubx_all, None if k == 0 else np.zeros(1))
        assert ok
        ldp.keep_duals()
        if k % 5:
            continue
        ref = _reference(pb, qp)
        fa, fb = _objective(qp, x), _objective(qp, ref)
        scale = max(1.0, abs(fb))
        conic, rows = ldp._last
        lam = np.zeros(qp[2].shape[0] + 6 * pb.n)
        lam[rows] = conic.out["lam_a"]
        viol = max(_violation(qp, x), _violation(qp, ref))
        assert abs(fa - fb) <= 1e-9 * scale + np.abs(lam).sum() * viol
        d = x - ref
        assert d @ qp[0] @ d <= 1e-9 * scale
        dx.append(np.abs(d).max() / max(1.0, np.abs(ref).max()))
    dx = np.asarray(dx)
    assert np.mean(dx < 1e-9) >= 0.95 and dx.max() < 1e-4


def test_a_binding_leg_row_is_posed_and_met(langley):
    """With leg rate limits that bind, the rows left out are violated by the relaxation:
    the QP is solved again with every row, and the answer is the whole QP's."""
    params = MPCParams()
    v_leg, a_leg = actuator_limits(langley)
    tight = RTIProblem(langley, DT, params, 9.80665, (0.05 * v_leg, a_leg))
    wash = MPCWashout(DT, platform=langley)
    wash.problem = tight
    wash.reset()
    qps, _ = _record(wash, 400, start=150)
    assert tight.qp.resolves > 0
    ldp = LDPQP(6 * tight.n, N_SLACK, qps[0][2].shape[0], tight.optional_rows(),
                solver_options("daqp"))
    for qp in qps[::25]:
        x, ok, _ = ldp.solve(*qp, tight.lbx_all, tight.ubx_all, None)
        ref = _reference(tight, qp)
        assert ok
        r = qp[2] @ x
        assert np.all(r >= qp[3] - 1e-6) and np.all(r <= qp[4] + 1e-6)
        np.testing.assert_allclose(x, ref, atol=1e-7 * max(1.0, np.abs(ref).max()))
