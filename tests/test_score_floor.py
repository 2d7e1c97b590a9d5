"""The heave score floor (cueing.bench.score_floor): a closed form, and below every motion."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.signal

from cueing.bench.score_floor import heave_score_floor
from cueing.constants import G
from cueing.perception.thresholds import PERCEPTION_THRESHOLDS

DT = 0.01


def test_a_sustained_heave_cue_leaves_its_mean_less_what_the_rate_allows():
    """60 s of 0.5 m/s^2 and 30 s windows: (0.5 - 2 v_max / 30) / 0.154, in closed form."""
    fz = np.full(6000, -G + 0.5)
    floor, window = heave_score_floor(fz, DT, 0.61, windows=(30.0,))
    assert window == 30.0
    assert floor == pytest.approx((0.5 - 2 * 0.61 / 30.0) / PERCEPTION_THRESHOLDS[2], rel=1e-12)
    assert heave_score_floor(np.full(6000, -G), DT, 0.61)[0] == 0.0


@pytest.mark.parametrize("cutoff", [0.05, 0.2, 1.0])
def test_no_level_heave_motion_scores_below_the_floor(cutoff):
    """A seeded random heave cue, followed by a high-passed heave acceleration (any
    motion will do): its RMS error in thresholds is above the floor for its own peak rate."""
    rng = np.random.default_rng(7)
    n = 4000
    d = np.repeat(rng.normal(0.0, 0.8, n // 200), 200)           # 2 s steps of heave cue
    d = scipy.signal.lfilter([0.05], [1.0, -0.95], d)               # smoothed
    b, a = scipy.signal.butter(2, cutoff, "highpass", fs=1 / DT)
    acc = scipy.signal.lfilter(b, a, d)
    vel = np.cumsum(acc) * DT
    score = np.sqrt(np.mean((acc - d) ** 2)) / PERCEPTION_THRESHOLDS[2]
    floor, _ = heave_score_floor(d - G, DT, np.abs(vel).max())
    assert 0.0 < floor <= score
