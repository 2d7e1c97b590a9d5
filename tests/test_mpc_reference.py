"""The reference the MPC tracks over its horizon (``reference_decay``), against closed forms.

With every weight zero but the unfiltered heave weight (and a vanishing effort weight that
keeps the QP strictly convex), the QP of the first frame from rest is, in the heave
acceleration ``u`` (N,) of the blocks,

    min sum_i h_i (u_i - c_i)^2   s.t.   sum_i h_i u_i = 0     (the terminal rest, v0 = 0)

whose solution is ``u_i = c_i - sum_j h_j c_j / T`` (Lagrange; ``T`` the horizon).  The cue
held over the horizon (``c_i = c``) leaves ``u = 0``: nothing to gain from an onset a platform
cannot sustain, which is why the MPC's heave was a perceived-model inversion before the decay.
Faded (``c_i = c exp(-r tau_i)``, ``tau_i`` the block starts) the first move is
``c (1 - sum_j h_j exp(-r tau_j) / T)``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from cueing.constants import G
from cueing.platform import Platform
from cueing.washout.mpc import MPCParams, MPCWashout
from cueing.washout.mpc_model import prediction_grid

DT = 0.01
ONLY_HEAVE = dict(weight_f=(0.0,) * 3, weight_w=(0.0,) * 3, weight_cue_f=(0.0, 0.0, 100.0),
                  weight_cue_w=(0.0,) * 3, weight_pose=(0.0,) * 6, weight_velocity=(0.0,) * 6,
                  weight_acceleration=(1e-9,) * 6, weight_jerk=(0.0,) * 6)


@pytest.fixture(scope="module")
def langley():
    return Platform.langley()


def _first_move(langley, decay, c):
    p = dict(ONLY_HEAVE, reference_decay=(0.0, 0.0, decay, 0.0, 0.0, 0.0))
    wo = MPCWashout(DT, p, platform=langley)
    out = wo.step(np.array([0.0, 0.0, -G + c]), np.zeros(3))
    return out.acceleration[2], wo


@pytest.mark.parametrize("decay", [0.0, 0.5, 2.0, 8.0])
def test_the_first_heave_move_is_the_constrained_least_squares_answer(langley, decay):
    c = 0.3                                                  # m/s^2, f_z + g
    h = prediction_grid(DT, MPCParams().horizon, MPCParams().knots)
    start = np.cumsum(h) - h
    expected = c * (1.0 - float(np.sum(h * np.exp(-decay * start))) / float(np.sum(h)))
    u0, wo = _first_move(langley, decay, c)
    assert wo.fallbacks == 0
    assert u0 == pytest.approx(expected, abs=1e-6 * c)
    if decay == 0.0:
        assert abs(u0) <= 1e-6 * c                           # held: no onset at all


def test_the_decay_fades_a_previewed_cue_too(langley):
    p = dict(ONLY_HEAVE, preview=True, reference_decay=(0.0, 0.0, 2.0, 0.0, 0.0, 0.0))
    wo = MPCWashout(DT, p, platform=langley)
    n = 400
    t = np.arange(n) * DT
    f = np.tile([0.0, 0.0, -G], (n, 1))
    f[:, 2] += 0.3                                           # the same cue, previewed
    wo.set_preview(t, f, np.zeros((n, 3)))
    wo.reset()
    u_prev = wo.step(f[0], np.zeros(3)).acceleration[2]
    u_held, _ = _first_move(langley, 2.0, 0.3)
    assert u_prev == pytest.approx(u_held, abs=1e-9)         # a constant cue: one answer


def test_a_decay_outside_its_range_is_refused():
    from cueing.errors import ConfigError
    from cueing.washout import washout_params

    for bad in ((0.0, 0.0, -1.0, 0.0, 0.0, 0.0), (0.0, 0.0, math.inf, 0.0, 0.0, 0.0)):
        with pytest.raises(ConfigError, match="reference_decay"):
            washout_params("mpc", {"reference_decay": bad})
