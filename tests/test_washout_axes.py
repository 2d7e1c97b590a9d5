"""Axis identity of every washout in the registry (issue 24, part 2).

A single-axis cue (a roll, pitch or yaw rate, a lateral, longitudinal or vertical specific
force) must move the platform on that axis (and on the one it coordinates: sway with roll,
surge with pitch), the right way round (``docs/conventions.md``: x fwd, y right, z down;
pose ``[x, y, z, psi, theta, phi]``; positive phi drops the right wing), and on no other.

"The right way round" is checked twice, independently: the sign of the pose's largest
excursion on the rotational axis (the tilt for a specific force), and the cue a pilot on
the platform perceives (``pilot_cues`` of the commanded motion through the vestibular
models), which must correlate positively with the aircraft's perceived cue.  (The onset of
the translation is not checked here: the LQ washout may start a heave pulse the wrong way,
expecting the cue to persist; see docs/testing.md.  The MPC's heave onset is checked below.)  The sign of a sustained specific force's tilt
is that of the gravity it borrows: ``f_y = -g cos(theta) sin(phi)`` needs ``phi < 0`` for a
force to the right, ``f_x = g sin(theta)`` needs ``theta > 0`` for a forward one.

The tolerances on the other axes: 1e-9 of the main motion on the axes the input cannot
reach even through a tilt (exact zero in every washout here), 10 % on heave under a tilt
(gravity's ``g (1 - cos)`` and the classical washout's frame transformation are second
order in the angle; the MPC may heave to keep ``f_z``).
"""

from __future__ import annotations

import numpy as np
import pytest

from cueing.constants import G
from cueing.perception import VestibularModel, pilot_cues
from cueing.platform import Platform
from cueing.washout import WASHOUTS, build_washout, washout_params

DT = 0.01
N = 300
T = np.arange(N) * DT
PULSE = np.where((T > 0.1) & (T < 1.1), np.sin(np.pi * (T - 0.1) / 1.0), 0.0)
REST = np.array([0.0, 0.0, -G])
X, Y, Z, PSI, THETA, PHI = range(6)

# name: (specific-force axis or None, rate axis or None, amplitude,
#        {pose column: sign of its largest excursion}, pose columns that must move,
#        pose columns free to move (coordinated), heave free under a tilt)
CASES = {
    "roll": (None, 0, 0.1, {PHI: +1}, {PHI}, {Y}, True),
    "pitch": (None, 1, 0.1, {THETA: +1}, {THETA}, {X}, True),
    "yaw": (None, 2, 0.1, {PSI: +1}, {PSI}, set(), False),
    "sway": (1, None, 1.0, {PHI: -1}, {Y, PHI}, set(), True),
    "surge": (0, None, 1.0, {THETA: +1}, {X, THETA}, set(), True),
    "heave": (2, None, -1.0, {}, {Z}, set(), False),        # pulled up: f_z more negative
}


def _params(kind, case):
    if kind != "mpc":
        return None
    p = {"deadline_ms": 1e4, "knots": 8}           # offline: no wall clock decides a frame
    if CASES[case][1] is not None:
        # A rate alone, with the otolith term weighted, is traded against the false
        # specific force of the tilt it needs (see docs/testing.md, issue 24): the axis
        # identity of the rate channel is checked with the rate cue alone weighted.
        p["weight_f"] = (0.0, 0.0, 0.0)
        p["weight_cue_f"] = (0.0, 0.0, 0.0)         # the unfiltered force too (issue 21)
    return p


@pytest.fixture(scope="module")
def platform():
    return Platform.langley()


def _cues(case):
    fi, wi, amp = CASES[case][:3]
    f = np.tile(REST, (N, 1))
    w = np.zeros((N, 3))
    if fi is not None:
        f[:, fi] += amp * PULSE
    else:
        w[:, wi] += amp * PULSE
    return f, w


def _run(kind, case, platform):
    wo = build_washout(kind, DT, washout_params(kind, _params(kind, case)), platform)
    f, w = _cues(case)
    return wo.run(T, f, w), f, w


def _peak_sign(x):
    """Sign of the largest-magnitude value of ``x``."""
    return np.sign(x[np.argmax(np.abs(x))])


KINDS = list(WASHOUTS)


@pytest.mark.parametrize("case", list(CASES))
@pytest.mark.parametrize("kind", KINDS)
def test_a_single_axis_cue_moves_its_axis_the_right_way_and_no_other(kind, case, platform):
    res, f, w = _run(kind, case, platform)
    fi, wi, amp, signs, moves, free, heave_free = CASES[case]
    pose = res.pose
    main = max(np.abs(pose[:, c]).max() for c in moves)
    for col in moves:
        assert np.abs(pose[:, col]).max() > 1e-4, (kind, case, col)    # it moves at all
    for col, sign in signs.items():
        assert _peak_sign(pose[:, col]) == sign, (kind, case, col, pose[::20, col])
    for col in range(6):
        if col in moves or col in free:
            continue
        tol = 0.1 if (col == Z and heave_free) else 1e-9
        assert np.abs(pose[:, col]).max() <= tol * main, (kind, case, col,
                                                          np.abs(pose[:, col]).max(), main)
    # felt on the platform: the perceived cue correlates positively with the aircraft's
    felt = pilot_cues(pose, res.velocity, res.acceleration)
    if fi is not None:
        tilt_rate = {0: 1, 1: 0}.get(fi)                  # the tilt's body rate: q, p
        others = [j for j in range(3) if j != tilt_rate]
    else:
        others = [j for j in range(3) if j != wi]
    scale = max(np.abs(felt.w).max(), 1e-12)
    np.testing.assert_allclose(felt.w[:, others], 0.0, atol=1e-9 * scale)
    sim = VestibularModel(DT).perceive(felt.f - REST, felt.w)
    air = VestibularModel(DT).perceive(f - REST, w)
    s, a = (sim.f[:, fi], air.f[:, fi]) if fi is not None else (sim.w[:, wi], air.w[:, wi])
    corr = (s * a).sum() / (a * a).sum()
    assert corr > 1e-3, (kind, case, corr)


@pytest.mark.parametrize("case, axis", [("roll", 0), ("pitch", 1)])
def test_mpc_default_weights_give_a_rate_cue_of_the_aircrafts_sign(platform, case, axis):
    """Issue 24's finding, fixed in issue 21 by fading the rate reference over the horizon
    (``reference_decay``): held, a 1 s roll- or pitch-rate pulse looked to the MPC like a
    rotation lasting the whole horizon, whose tilt's otolith cost outweighed the canal
    term, and it answered with a wrong-way rotation (perceived correlation -0.006; -0.2
    before the tilt bounds).  Faded at 2 /s, the default, the felt rate has the
    aircraft's sign (+0.10); the held reference is checked to still give the wrong way, so
    this test fails if the fade stops acting."""
    def felt_correlation(params):
        wo = build_washout("mpc", DT, washout_params("mpc", {"knots": 8, **params}),
                           platform)
        f, w = _cues(case)
        res = wo.run(T, f, w)
        felt = pilot_cues(res.pose, res.velocity, res.acceleration)
        sim = VestibularModel(DT).perceive(felt.f - REST, felt.w).w[:, axis]
        air = VestibularModel(DT).perceive(f - REST, w).w[:, axis]
        return (sim * air).sum() / (air * air).sum()

    assert felt_correlation({}) > 0.05
    held = list(washout_params("mpc", {}).reference_decay)
    held[3 + axis] = 0.0
    assert felt_correlation({"reference_decay": tuple(held)}) < 0.0


def test_mpc_heave_pulse_starts_and_peaks_the_right_way(platform):
    """Issue 21: held over the horizon, a heave cue (which no platform can sustain: the
    terminal rest fixes the plan's mean acceleration) gave the MPC nothing to gain from
    its onset; it answered the pulled-up pulse by moving down (peak +0.26 m; +0.08 m
    held at today's weights) and
    amplified fast heave inputs (OMCT heave gain 6.7 at 15.8 rad/s, ``docs/omct.md``).
    Faded (``reference_decay`` 1 /s on f_z, the default), the first move and the peak are
    up (z < 0); the held reference is checked to still give the wrong way."""
    def heave(params):
        wo = build_washout("mpc", DT, washout_params("mpc", {"knots": 8, **params}),
                           platform)
        f, w = _cues("heave")
        z = wo.run(T, f, w).pose[:, Z]
        first = z[np.argmax(np.abs(z) > 1e-3 * np.abs(z).max())]
        return first, z[np.argmax(np.abs(z))]

    first, peak = heave({})
    assert first < 0.0 and peak < 0.0, (first, peak)
    held = list(washout_params("mpc", {}).reference_decay)
    held[2] = 0.0
    assert heave({"reference_decay": tuple(held)})[1] > 0.0
