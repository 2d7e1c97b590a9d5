"""cueing.washout.OptimalWashout: Riccati solution, stability, sustained cues, frequency
responses against an independent python-control interconnection, parameters."""

import math

import control
import numpy as np
import pytest
import scipy.linalg
from pydantic import ValidationError

from cueing.constants import G
from cueing.washout import ClassicalWashout, Washout
from cueing.washout.optimal import OptimalParams, OptimalWashout
from cueing.washout.optimal_design import riccati_residual

DT = 1.0 / 60.0
REST = np.array([0.0, 0.0, -G])


@pytest.fixture(scope="module")
def wo():
    return OptimalWashout(dt=DT)


def _step(n, axis, amp, k0=30):
    t = np.arange(n) * DT
    f = np.tile(REST, (n, 1))
    f[k0:, axis] += amp
    return t, f, np.zeros((n, 3))


@pytest.mark.parametrize("canal", ["chalmers", "observer_2009"])
def test_riccati_solution_satisfies_its_equation_and_matches_scipy(canal):
    wo = OptimalWashout(params={"canal": canal})
    for name, d in wo.designs.items():
        m = d.model
        assert riccati_residual(d) < 1e-10, name
        P = scipy.linalg.solve_continuous_are(m.A, m.B, m.Q, m.R_total, s=m.N)
        np.testing.assert_allclose(d.P, P, rtol=1e-7, atol=1e-9 * np.abs(P).max())
        K = np.linalg.solve(m.R_total, m.B.T @ P + m.N.T)
        np.testing.assert_allclose(d.K, K, rtol=1e-6, atol=1e-9 * np.abs(K).max())
    # a canal without short lag has a feed-through: the cross term is really there
    n_max = max(np.abs(d.model.N).max() for d in wo.designs.values())
    assert (n_max > 1e-3) == (canal == "observer_2009")


def test_every_channel_closed_loop_is_stable(wo):
    for name, d in wo.designs.items():
        m = d.model
        eig = np.linalg.eigvals(m.A - m.B @ d.K)
        assert eig.real.max() < -1e-3, name
    assert np.abs(np.linalg.eigvals(wo.block.A)).max() < 1.0 - 1e-6


def test_protocol_rest_and_signals(wo):
    assert isinstance(wo, Washout)
    out = wo.reset()
    assert np.array_equal(out.pose, np.zeros(6))
    t, f, w = _step(300, 0, 0.0)
    res = wo.run(t, f, w)
    assert np.abs(res.pose).max() < 1e-14 and np.abs(res.acceleration).max() < 1e-14
    assert OptimalWashout.signals == {"tilt_rate": ("theta", "phi")}
    wo.step(REST + [1.0, 0, 0], np.zeros(3))
    assert wo.frame_signals() == wo.tilt_rate and len(wo.frame_signals()) == 2


def test_trim_at_a_sustained_cue_has_no_transient(wo):
    f0 = REST + np.array([1.0, -0.5, 0.2])
    w0 = np.array([0.0, 0.0, 0.03])
    trim = wo.reset(f0, w0)
    assert trim.pose[4] > 0.05 and trim.pose[5] > 0.02           # pitch up, roll right
    np.testing.assert_allclose(trim.pose[:4], 0.0, atol=1e-9)    # no steady displacement
    poses = np.array([wo.step(f0, w0).pose for _ in range(300)])
    np.testing.assert_allclose(poses, np.tile(trim.pose, (300, 1)), atol=1e-10)


def _steady_state(design, d):
    """Steady platform states of the continuous design for constant cues d (from A, B, K)."""
    m = design.model
    nf = m.n_v + m.n_p
    Acl = m.A - m.B @ design.K
    x = np.linalg.solve(Acl[:nf, :nf], -Acl[:nf, nf:] @ d)
    return x[m.n_v:nf]


def test_sustained_surge_ends_at_neutral_carried_by_tilt_within_3_deg_s(wo):
    amp = 2.0                                                     # at the limit (2 m/s^2)
    t, f, w = _step(120 * 60, 0, amp)
    res = wo.run(t, f, w)
    x, theta = res.pose[:, 0], res.pose[:, 4]
    assert abs(x[-1]) < 1e-3 and abs(res.velocity[-1, 0]) < 1e-4
    assert np.abs(res.signals["tilt_rate"][:, 0]).max() < math.radians(3.0)
    assert np.abs(x).max() < 1.0 and np.abs(res.velocity[:, 0]).max() < 0.61
    d_in = res.signals["input"][-1, 0]                            # the conditioned cue
    _, x_ss, _, th_ss = _steady_state(wo.designs["surge_pitch"], np.array([d_in, 0.0]))
    assert abs(x_ss) < 1e-12                                      # the integral state
    assert theta[-1] == pytest.approx(th_ss, rel=2e-3)
    assert G * theta[-1] > 0.9 * d_in                             # most of the sustained cue


def test_classical_leaves_the_tilt_residual_offset_and_optimal_does_not(wo):
    """Classical, wb = 0, no limiter: g sin(th)(cos(th) - 1) / wn^2 stays in surge."""
    th = math.radians(20.0)
    params = {"surge": {"limit": math.inf, "gain": 1.0}, "pitch": {"limit": math.inf}}
    cw = ClassicalWashout(DT, params)
    t, f, w = _step(90 * 60, 0, G * math.sin(th))
    res = cw.run(t, f, w)
    expected = G * math.sin(th) * (math.cos(th) - 1.0) / 0.8 ** 2
    assert expected == pytest.approx(-0.316, abs=1e-3)
    assert res.pose[-1, 0] == pytest.approx(expected, rel=1e-3)
    ow = OptimalWashout(params={"surge_pitch": {"limit": math.inf}})
    res = ow.run(t, f, w)
    assert res.pose[-1, 4] > math.radians(15.0) and abs(res.pose[-1, 0]) < 1e-3


def _interconnect_response(design, omega):
    """Design transfer functions d -> x_f at j omega from plant and gains (python-control)."""
    m = design.model
    nf, n_d, m_u = m.n_v + m.n_p, m.n_d, m.B.shape[1]
    u = [f"u{i}" for i in range(m_u)]
    d = [f"d{i}" for i in range(n_d)]
    x = [f"x{i}" for i in range(nf)]
    # the noise-filter states are the aircraft cues: they enter the plant as inputs
    plant = control.ss(m.A[:nf, :nf], np.hstack([m.B[:nf], m.A[:nf, nf:]]), np.eye(nf),
                       np.zeros((nf, m_u + n_d)), inputs=u + d, outputs=x, name="plant")
    law = control.ss([], [], [], -design.K, inputs=x + d, outputs=u, name="law")   # u = -K x
    cl = control.interconnect([plant, law], inplist=d, outlist=x)
    return np.asarray(cl(1j * omega)).reshape(nf, n_d)


def _discrete_response(block, omega, i_out, i_in):
    z = np.exp(1j * omega * block.dt)
    n = block.n_states
    H = block.C @ np.linalg.solve(z * np.eye(n) - block.A, block.B) + block.D
    return H[i_out, i_in]


@pytest.mark.parametrize("hz", [0.1, 0.5, 2.0])
def test_frequency_responses_match_the_design_interconnection(wo, hz):
    om = 2 * math.pi * hz
    hold = np.exp(-1j * om * DT / 2)                  # ZOH: half a frame of lag
    # (channel, block output, block input, platform state, cue index in d)
    cases = [("surge_pitch", 0, 0, 1, 0), ("surge_pitch", 3, 0, 3, 0),
             ("surge_pitch", 3, 1, 3, 1), ("sway_roll", 5, 5, 1, 0), ("sway_roll", 8, 5, 3, 0),
             ("heave", 10, 10, 1, 0), ("yaw", 13, 13, 1, 0)]
    for ch, i_out, i_in, state, cue in cases:
        m = wo.designs[ch].model
        ref = _interconnect_response(wo.designs[ch], om)[m.n_v + state, cue] * hold
        got = _discrete_response(wo.block, om, i_out, i_in)
        assert abs(got - ref) < 2e-3 * abs(ref) + 1e-9, (ch, i_out, i_in, got, ref)


def test_params_are_validated_by_pydantic_naming_the_field():
    with pytest.raises(ValidationError, match="surge_pitch.r_a"):
        OptimalWashout(params={"surge_pitch": {"r_a": 0.0}})
    with pytest.raises(ValidationError, match="w_f"):
        OptimalParams.model_validate({"heave": {"w_f": -1.0}})
    with pytest.raises(ValidationError, match="extra"):
        OptimalParams.model_validate({"surge": {}})
    with pytest.raises(ValidationError, match="canal"):
        OptimalParams.model_validate({"canal": "nope"})
    p = OptimalParams.model_validate({"yaw": {"w_w": 3.0}})
    assert OptimalWashout(params=p).params.yaw.w_w == 3.0
    schema = OptimalParams.model_json_schema()
    assert "description" in schema["$defs"]["CoupledChannelParams"]["properties"]["r_w"]


def test_bad_cues_name_the_argument(wo):
    with pytest.raises(ValueError, match="f: expected shape"):
        wo.step([0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="feedback: expected finite"):
        wo.step(REST, np.zeros(3), [0, 0, 0, 0, math.nan, 0])


# -- issue 24: the feedback, the rate conditioning, the angular accelerations -----------
# The measured platform states the feedback supplies, per channel, in the order of
# OptimalWashout._delta (docs/washout.md, Feedback): pose, then its rate (and the tilt).
_MEASURED = {"surge_pitch": ("x", "x_dot", "theta"), "sway_roll": ("x", "x_dot", "theta"),
             "heave": ("z", "z_dot"), "yaw": ("psi", "psi_dot")}


@pytest.mark.parametrize("ch", list(_MEASURED))
def test_feedback_replaces_the_modelled_states_in_the_cues_and_the_control_law(wo, ch):
    """Figure 6: the measured-minus-modelled delta must act exactly as if the platform
    stood at the measured states, both in the simulator cues the vestibular models see and
    in the control law, but not in the model's own kinematics.  Recomputed here from the
    augmented model (A, B, K) and the state *names*, against closed_loop and the filter."""
    from cueing.washout.optimal import channel_filter
    from cueing.washout.optimal_design import closed_loop

    d = wo.designs[ch]
    m = d.model
    nf = m.n_v + m.n_p
    rng = np.random.default_rng(24)
    x_f, dist = rng.normal(size=nf), rng.normal(size=m.n_d)
    delta = rng.normal(size=len(_MEASURED[ch]))
    x = np.concatenate([x_f, dist])
    x_meas = x.copy()
    for name, value in zip(_MEASURED[ch], delta):
        x_meas[m.state_names.index(name)] += value
    u = -d.K @ x_meas                                     # the control law: measured states
    want = np.empty(nf)
    want[:m.n_v] = m.A[:m.n_v] @ x_meas + m.B[:m.n_v] @ u  # cues of the measured platform
    want[m.n_v:] = m.A[m.n_v:nf] @ x + m.B[m.n_v:nf] @ u  # the model integrates the command
    A_c, B_c, _, _, E = closed_loop(d)
    got = A_c @ x_f + B_c @ dist + E @ delta
    np.testing.assert_allclose(got, want, rtol=1e-10, atol=1e-10 * np.abs(want).max())
    # the filter's acceleration (and tilt-rate) outputs are that same u
    sys = channel_filter(d)
    y = sys.C @ x_f + sys.D @ np.concatenate([dist, delta])
    np.testing.assert_allclose(y[2], u[0], rtol=1e-10, atol=1e-12)
    if m.B.shape[1] == 2:
        np.testing.assert_allclose(y[4], u[1], rtol=1e-10, atol=1e-12)
    # and the effect is not nil: the cue rows really depend on the measured states
    assert np.abs(E[:m.n_v]).max() > 1e-3


def _soft_closed_form(u, limit, knee):
    kl, span = knee * limit, (1.0 - knee) * limit
    a = np.abs(u)
    return np.where(a <= kl, u, np.sign(u) * (kl + span * np.tanh((a - kl) / span)))


def test_every_cue_is_conditioned_with_its_own_channels_gain_and_limit():
    """Six different gains and limits; the recorded conditioned inputs [fx, q, fy, p, fz, r]
    against the closed form of the smooth limiter, per axis (roll rate -> sway-roll's
    rate_gain and rate_limit, pitch rate -> surge-pitch's)."""
    knee = 0.4
    params = {"limiter_knee": knee,
              "surge_pitch": {"gain": 0.7, "limit": 1.5, "rate_gain": 0.5, "rate_limit": 0.3},
              "sway_roll": {"gain": 1.3, "limit": 2.5, "rate_gain": 2.0, "rate_limit": 0.05},
              "heave": {"gain": 0.9, "limit": 3.5},
              "yaw": {"rate_gain": 1.5, "rate_limit": 0.12}}
    wo = OptimalWashout(DT, params)
    n = 240
    t = np.arange(n) * DT
    ramp = np.linspace(-1.0, 1.0, n)
    f = REST + np.column_stack([4.0 * ramp, -5.0 * ramp, 6.0 * ramp])
    w = np.column_stack([0.2 * ramp, -0.4 * ramp, 0.3 * ramp])
    got = wo.run(t, f, w).signals["input"]
    want = np.column_stack([
        _soft_closed_form(0.7 * (f[:, 0] - REST[0]), 1.5, knee),
        _soft_closed_form(0.5 * w[:, 1], 0.3, knee),
        _soft_closed_form(1.3 * (f[:, 1] - REST[1]), 2.5, knee),
        _soft_closed_form(2.0 * w[:, 0], 0.05, knee),
        _soft_closed_form(0.9 * (f[:, 2] - REST[2]), 3.5, knee),
        _soft_closed_form(1.5 * w[:, 2], 0.12, knee)])
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-15)
    assert np.abs(want[:, 3]).max() > 0.04 and np.abs(want[:, 1]).max() < 0.21  # both limited


@pytest.mark.parametrize("axis", [0, 1])
def test_angular_accelerations_are_the_differences_of_their_own_rates(wo, axis):
    """A roll-only and a pitch-only rate input (and a lateral or longitudinal force, for
    the tilt): theta'' and phi'' in the output are the backward differences of theta' and
    phi' (from rest), each of its own axis; psi'' (a filter output, the acceleration held
    over the coming frame) agrees with the forward difference of psi' to 5 %."""
    n = 300
    t = np.arange(n) * DT
    s = np.sin(2 * np.pi * 0.4 * t) * (t > 0.1)
    f = np.tile(REST, (n, 1))
    w = np.zeros((n, 3))
    w[:, axis] = 0.15 * s
    f[:, 1 - axis] += 1.5 * s
    w[:, 2] = 0.05 * s
    res = wo.run(t, f, w)
    rate = np.vstack([np.zeros((1, 6)), res.velocity])
    diff = np.diff(rate, axis=0) / DT
    np.testing.assert_allclose(res.acceleration[:, 4:6], diff[:, 4:6], rtol=1e-12,
                               atol=1e-12 * np.abs(diff[:, 4:6]).max())
    moving = 5 - axis                                  # roll rate -> phi, pitch rate -> theta
    assert np.abs(res.acceleration[:, moving]).max() > 1e-4
    big = np.abs(res.acceleration[:, 3]).max()
    assert big > 1e-3
    np.testing.assert_allclose(res.acceleration[:-1, 3], diff[1:, 3], atol=0.05 * big)


def test_feedback_reaches_each_channel_in_the_order_of_its_design():
    """The washout's own feedback wiring (OptimalWashout._delta and _block_input) against
    the design filters stepped here: feedback = the previous command plus a known offset,
    so the delta is that offset and its difference quotient; each channel's filter
    (python-control ZOH) is driven by its cues and by the delta of *its* measured states,
    by name (surge [x, x', theta], sway [y, y', phi], heave [z, z'], yaw [psi, psi'])."""
    from cueing.washout.optimal import channel_filter

    wo = OptimalWashout(DT)
    n = 200
    t = np.arange(n) * DT
    rng = np.random.default_rng(7)
    s = np.sin(2 * np.pi * 0.3 * t)
    f = REST + np.column_stack([0.8 * s, -0.6 * s, 0.5 * np.cos(2 * np.pi * 0.2 * t) - 0.5])
    w = np.column_stack([0.05 * s, -0.04 * s, 0.03 * s])
    offset = np.cumsum(rng.normal(0.0, 1e-4, (n, 6)), axis=0)     # a wandering measurement
    cues = wo.run(t, f, w).signals["input"]                      # [fx, q, fy, p, fz, r]
    wo.reset()
    pose, got = np.zeros(6), np.empty((n, 6))
    for k in range(n):
        pose = wo.step(f[k], w[k], feedback=pose + offset[k]).pose
        got[k] = pose
    dp = offset
    dv = np.diff(np.vstack([np.zeros(6), offset]), axis=0) / DT
    wiring = {  # channel: (its cue columns, its measured (array, pose column)), pose outputs
        "surge_pitch": ([0, 1], [(dp, 0), (dv, 0), (dp, 4)], {0: 0, 4: 3}),
        "sway_roll": ([2, 3], [(dp, 1), (dv, 1), (dp, 5)], {1: 0, 5: 3}),
        "heave": ([4], [(dp, 2), (dv, 2)], {2: 0}),
        "yaw": ([5], [(dp, 3), (dv, 3)], {3: 0})}
    for ch, (cols, meas, outs) in wiring.items():
        sysd = control.c2d(channel_filter(wo.designs[ch]), DT, "zoh")
        A, B, C, D = (np.asarray(M) for M in (sysd.A, sysd.B, sysd.C, sysd.D))
        u = np.column_stack([cues[:, cols]] + [a[:, c] for a, c in meas])
        x, y = np.zeros(A.shape[0]), np.empty((n, C.shape[0]))
        for k in range(n):
            y[k] = C @ x + D @ u[k]
            x = A @ x + B @ u[k]
        for col, row in outs.items():
            np.testing.assert_allclose(got[:, col], y[:, row], rtol=1e-7,
                                       atol=1e-9 * np.abs(y[:, row]).max(), err_msg=ch)
    # the feedback mattered: not the open-loop answer
    assert np.abs(got - wo.run(t, f, w).pose).max() > 1e-4


@pytest.mark.parametrize("channel", ["heave", "surge_pitch"])
def test_weights_that_leave_no_lq_solution_are_a_config_error_naming_the_channel(channel):
    """Every platform weight 0 is valid field by field (ge=0) but leaves the integrators
    free: no stabilising Riccati solution.  The answer is a ConfigError at the channel's
    key, not numpy's LinAlgError."""
    from cueing.errors import ConfigError

    zero = {"w_int": 0.0, "w_x": 0.0, "w_v": 0.0}
    if channel == "surge_pitch":
        zero["w_tilt"] = 0.0
    with pytest.raises(ConfigError, match=f"washout.params.{channel}: the LQ design has no "
                                          "stabilising solution"):
        OptimalWashout(DT, {channel: zero})


@pytest.mark.parametrize("branch", ["solver_fails", "pole_just_right", "pole_just_left"])
def test_no_lq_solution_is_the_same_error_whichever_way_the_solver_rounds(monkeypatch, branch):
    """A free integrator puts a closed-loop pole at 0: ``control.lqr`` raises on one
    machine and returns a pole at +-1e-6 on another.  Each branch, forced here, is the same
    ConfigError at the channel's key."""
    import control

    from cueing.errors import ConfigError
    from cueing.washout import optimal_design as od

    real = control.lqr

    def rounded(A, B, Q, R, N):
        if branch == "solver_fails":
            raise np.linalg.LinAlgError("failed to find a finite solution")
        K, P, E = real(A, B, Q, R, N)
        E = np.array(E, dtype=complex)
        E[np.argmax(E.real)] = 1e-6 if branch == "pole_just_right" else -0.1 * od.STABILITY_MARGIN
        return K, P, E

    monkeypatch.setattr(control, "lqr", rounded)
    with pytest.raises(ConfigError, match="washout.params.surge_pitch: the LQ design has no "
                                          "stabilising solution"):
        OptimalWashout(DT)
