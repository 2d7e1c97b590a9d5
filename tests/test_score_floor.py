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


# -- the optimum over the whole profile (heave_score_optimum) --------------------------------
from cueing.bench.score_floor import gradient_operator, heave_score_optimum  # noqa: E402


def test_the_gradient_operator_is_numpys_gradient():
    rng = np.random.default_rng(3)
    z = rng.normal(size=57)
    D = gradient_operator(z.size, DT)
    assert np.allclose(D @ z, np.gradient(z, DT), rtol=0, atol=1e-9)
    assert np.allclose(D @ (D @ z), np.gradient(np.gradient(z, DT), DT), rtol=0, atol=1e-6)


@pytest.mark.parametrize("T", [6.0, 20.0])
def test_a_sustained_cue_under_a_rate_limit_is_cued_at_its_mean_less_2_v_over_T(T):
    """Only the rate binds: the least-squares acceleration is the even 2 v_max / T (the rate
    swept from -v_max to v_max), the error d - 2 v_max / T everywhere; the frames' edges
    move it by O(dt / T)."""
    d, v = 1.0, 0.5
    fz = np.full(int(round(T / DT)) + 1, -G + d)
    score, path = heave_score_optimum(fz, DT, (-1e3, 1e3), v, 1e3)
    assert score == pytest.approx((d - 2 * v / T) / PERCEPTION_THRESHOLDS[2], rel=2e-3)
    assert np.abs(np.gradient(path, DT)).max() <= v * (1 + 1e-6)


def test_a_sustained_cue_fits_the_stroke_exactly_when_its_parabola_does():
    """Constant d over T from z = 0: the path z = -d T t / 2 + d t^2 / 2 stays within
    d T^2 / 8 of neutral, so a box 5 % wider leaves no error and one half as wide does."""
    d, T = 1.0, 6.0
    fz = np.full(int(round(T / DT)) + 1, -G + d)
    b = d * T ** 2 / 8
    wide, _ = heave_score_optimum(fz, DT, (-1.05 * b, 1.05 * b), 1e3, 1e3)
    narrow, path = heave_score_optimum(fz, DT, (-0.5 * b, 0.5 * b), 1e3, 1e3)
    assert wide < 1e-6
    assert narrow > 1.0
    assert path[0] == 0.0 and np.abs(path).max() <= 0.5 * b * (1 + 1e-6)


def test_no_level_motion_inside_the_limits_scores_below_the_optimum():
    """Seeded random heave paths inside the box, rate and acceleration limits, scored as the
    run's metrics score them (numpy.gradient twice), against a random aircraft heave cue."""
    rng = np.random.default_rng(11)
    n = 1500
    d = scipy.signal.lfilter([0.02], [1.0, -0.98], rng.normal(0.0, 1.5, n))
    box, v_max, a_max = (-0.5, 0.4), 0.3, 3.0
    best, path = heave_score_optimum(d - G, DT, box, v_max, a_max)
    err = np.gradient(np.gradient(path, DT), DT) - d
    assert np.sqrt(np.mean(err ** 2)) / PERCEPTION_THRESHOLDS[2] == pytest.approx(best, rel=1e-9)
    b, a = scipy.signal.butter(2, 0.3, fs=1 / DT)
    for _ in range(20):
        z = scipy.signal.lfilter(b, a, rng.normal(0.0, 1.0, n))
        z = z - z[0]
        vel, acc = np.gradient(z, DT), np.gradient(np.gradient(z, DT), DT)
        scale = min(box[1] / max(z.max(), 1e-12), -box[0] / max(-z.min(), 1e-12),
                    v_max / np.abs(vel).max(), a_max / np.abs(acc).max())
        motion = rng.uniform(0.2, 1.0) * scale * z
        score = np.sqrt(np.mean((np.gradient(np.gradient(motion, DT), DT) - d) ** 2))
        assert best <= score / PERCEPTION_THRESHOLDS[2]


@pytest.mark.parametrize("kwargs, match", [
    ({"position": (0.1, 0.7)}, "position lo < 0 < hi"),
    ({"v_max": 0.0}, "v_max 0.0"),
    ({"fz": np.zeros(2)}, "at least 3 frames"),
])
def test_bad_arguments_are_named(kwargs, match):
    args = {"fz": np.full(50, -G), "dt": DT, "position": (-0.9, 0.7), "v_max": 0.6,
            "a_max": 7.8, **kwargs}
    with pytest.raises(ValueError, match=match):
        heave_score_optimum(**args)
