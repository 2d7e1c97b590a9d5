"""Issue 21, item 1: the MPC's perceived rotation is never a false rotational cue.

The MPC bounds the platform's perceived p, q, r (its canal model) at every block end by
:func:`cueing.washout.mpc_solver.perceived_rotation_bounds` of the aircraft's perceived
rotation; checked here against the scorer's own definition of a false cue
(:func:`cueing.perception.metrics.false_cues`) and on a manoeuvre where the canal's
after-effect of a pitch rotation meets the MPC's untilting.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from cueing.bench.washout_table import false_rotation_frames
from cueing.constants import G
from cueing.perception.metrics import false_cues
from cueing.perception.pilot_cues import pilot_cues
from cueing.perception.thresholds import PERCEPTION_THRESHOLDS
from cueing.washout.mpc import MPCWashout
from cueing.washout.mpc_params import MPCParams
from cueing.washout.mpc_solver import perceived_rotation_bounds

DT = 0.01
TH = np.asarray(PERCEPTION_THRESHOLDS[3:])


def test_the_bounds_are_exactly_the_rates_that_are_no_false_cue():
    """At fraction 1, a perceived rate inside the interval is no false cue by the scorer's
    definition (opposite sign above threshold, or above threshold where the aircraft's is
    below it), and every rate outside it is one: 3000 draws per axis."""
    rng = np.random.default_rng(21)
    y_ac = rng.uniform(-3.0, 3.0, (3000, 3)) * TH
    y = rng.uniform(-3.0, 3.0, (3000, 3)) * TH
    lo, hi = perceived_rotation_bounds(y_ac, 1.0)
    inside = (y >= lo) & (y <= hi)
    false = np.zeros_like(inside)
    for i in range(len(y)):
        fc = false_cues(y_ac[i:i + 1], y[i:i + 1], TH, DT)
        false[i] = (fc["samples"] + fc["spurious_samples"]) > 0
    np.testing.assert_array_equal(inside, ~false)
    assert 0.2 < inside.mean() < 0.8                       # both kinds drawn


def test_a_fraction_below_one_narrows_the_interval_and_widens_the_margin():
    """``fraction`` 0.8: the bound is 0.8 th, and the aircraft frees the platform's
    rotation only from th / 0.8 on."""
    y_ac = np.array([[0.0, 1.1, -1.3], [1.2, -0.5, 2.0]]) * TH
    lo, hi = perceived_rotation_bounds(y_ac, 0.8)
    np.testing.assert_allclose(lo, [[-0.8, -0.8, -np.inf], [-0.8, -0.8, -0.8]] * TH)
    np.testing.assert_allclose(hi, [[0.8, 0.8, 0.8], [0.8, 0.8, np.inf]] * TH)


def _rotation_then_untilt():
    """A smooth 6 deg/s pitch-rate pulse (0.5-2.5 s: the canal's after-effect follows) and
    a 2 m/s^2 surge step (0.5-4 s: the MPC tilts, then untilts), 10 s."""
    t = np.arange(0.0, 10.0, DT)
    f = np.zeros((t.size, 3))
    f[:, 2] = -G
    w = np.zeros((t.size, 3))
    on = (t >= 0.5) & (t < 2.5)
    w[on, 1] = math.radians(6.0) * np.sin(np.pi * (t[on] - 0.5) / 2.0) ** 2
    f[(t >= 0.5) & (t < 4.0), 0] = 2.0
    return t, f, w


def _false_frames(params):
    t, f, w = _rotation_then_untilt()
    res = MPCWashout(DT, params).run(t, f, w)
    vel = np.gradient(res.pose, DT, axis=0)                 # the platform's own cues
    sim = pilot_cues(res.pose, vel, np.gradient(vel, DT, axis=0), (0.0, 0.0, 0.0))
    return false_rotation_frames(np.hstack([f, w]), np.hstack([sim.f, sim.w]), DT)


@pytest.mark.parametrize("fraction", [MPCParams().false_rotation_fraction, 0.8])
def test_no_false_rotational_cue_where_the_after_effect_meets_the_untilt(fraction):
    """The cues of the commanded poses (finite differences, not the MPC's model) give no
    false rotational-cue frame; with the rows relaxed (fraction 10) the same weights give
    more than a second of them, in pitch."""
    assert _false_frames({"false_rotation_fraction": fraction}).sum() == 0
    relaxed = _false_frames({"false_rotation_fraction": 10.0})
    assert relaxed[1] > 100 and relaxed[0] == relaxed[2] == 0


def test_the_fraction_is_validated():
    with pytest.raises(ValueError, match="false_rotation_fraction"):
        MPCParams(false_rotation_fraction=0.0)
