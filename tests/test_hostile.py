"""Hostile input, property-based (Hypothesis): every input path answers with a clear
:class:`~cueing.errors.CueingError` or a valid result, never anything else.

Derandomized (a fixed seed) with a bounded budget per property, so the default suite stays
fast and repeatable; the campaign at the end (``-m campaign``, ``docs/robustness.md``)
runs the same properties on many more inputs.
"""

from __future__ import annotations

import math
import os
import time

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, seed, settings
from hypothesis import strategies as st

import cueing
from aircraft import replay
from cueing.errors import ConfigError, CueingError
from cueing.platform import solve_pose
from cueing.runs.build import build_loop
from cueing.runs.config import config_from_dict
from cueing.runs.simulate import prepare
from cueing.yamlio import LIMITS, parse_yaml

PLATFORM = cueing.Platform.langley()
DT = 1.0 / 60.0
#: Scale of the campaign's sizes (``-m campaign``; see :func:`test_campaign`).
SCALE = float(os.environ.get("CUEING_FUZZ_SCALE", "1"))
COUNTS: dict[str, dict[str, int]] = {}


def _fast(n):
    return settings(max_examples=n, derandomize=True, deadline=None, database=None,
                    suppress_health_check=list(HealthCheck))


def _outcome(name, fn, *args):
    """Run ``fn``; a CueingError or a return is fine (counted), anything else fails."""
    tally = COUNTS.setdefault(name, {"inputs": 0, "error": 0, "valid": 0})
    tally["inputs"] += 1
    try:
        out = fn(*args)
    except CueingError as exc:
        text = str(exc)
        assert len(text) <= 3000, f"message of {len(text)} characters"
        tally["error"] += 1
        return None
    tally["valid"] += 1
    return out


# -- strategies ---------------------------------------------------------------------------
HUGE_INT = st.integers(min_value=10**300, max_value=10**400) | st.integers(-(10**400), -(10**300))
NUMBER = (st.floats(allow_nan=True, allow_infinity=True) | st.integers(-(10**6), 10**6)
          | HUGE_INT | st.sampled_from([0, -1, 1e300, -1e300, 1e-300, 0.5, 2.0]))
JUNK = st.recursive(
    st.none() | st.booleans() | NUMBER | st.text(max_size=20)
    | st.sampled_from(["a\x00b", "\ud800", "1e-4", "takeoff", "langley", "deg/s"]),
    lambda kids: st.lists(kids, max_size=4) | st.dictionaries(
        st.text(max_size=6) | st.integers(0, 3) | st.booleans(), kids, max_size=3),
    max_leaves=8)


def _history(n):
    cue = st.floats(-1e6, 1e6, allow_nan=False) | st.sampled_from([0.0, -9.81, 50.0, -50.0])
    return st.lists(st.tuples(*[cue] * 6), min_size=n, max_size=n)


# -- cue histories into the loop: the motion promise on every frame -------------------------
_LOOP = build_loop(config_from_dict({"aircraft": {"profile": "rest"}}), PLATFORM)


def _check_record(rec, loop):
    n = rec.completed
    L = rec["cmd_L"][:n]
    assert np.all(np.isfinite(L)) and np.all(np.isfinite(rec["cmd"][:n]))
    lim = loop.limiter
    assert np.all(L >= lim.lo - 1e-12) and np.all(L <= lim.hi + 1e-12)
    if n >= 2:
        v = np.diff(L, axis=0) / DT
        assert np.all(np.abs(v) <= lim.vmax * (1 + 1e-9) + 1e-12)
    if n >= 3:
        a = np.diff(L, 2, axis=0) / DT**2
        assert np.all(np.abs(a) <= lim.amax * (1 + 1e-9) + 1e-9)


def _loop_property(rows, scale):
    arr = np.array(rows, dtype=float) * scale
    t = DT * np.arange(len(rows))
    f = arr[:, :3] + np.array([0.0, 0.0, -9.81])
    rec = _outcome("loop", _LOOP.run, t, f, arr[:, 3:] * 0.1)
    if rec is not None:
        _check_record(rec, _LOOP)


@_fast(100)
@given(st.integers(1, 40).flatmap(_history), st.sampled_from([1e-3, 0.1, 1.0, 10.0]))
def test_loop_keeps_every_frame_inside_the_limits(rows, scale):
    _loop_property(rows, scale)


def _loop_junk_property(t, f, w):
    _outcome("loop-junk", _LOOP.run, t, f, w)


@_fast(40)
@given(JUNK, JUNK, JUNK)
def test_loop_answers_junk_histories_clearly(t, f, w):
    _loop_junk_property(t, f, w)


# -- lengths and guesses into the inverse --------------------------------------------------
NEAR = st.lists(st.floats(-0.1, 0.1), min_size=6, max_size=6).map(
    lambda d: (PLATFORM.neutral_lengths + np.array(d)).tolist())
LENGTHS = (NEAR | NEAR | st.lists(NEAR, min_size=1, max_size=3)
           | st.lists(st.floats(0.5, 3.0), min_size=6, max_size=6)
           | st.lists(st.lists(st.floats(0.5, 3.0), min_size=6, max_size=6), max_size=3)
           | JUNK)


def _inverse_property(lengths, guess, tol):
    out = _outcome("inverse", lambda: solve_pose(PLATFORM, lengths, guess, 1, tol=tol))
    if out is not None:
        pose = out[0] if isinstance(out, tuple) else out
        assert np.asarray(pose).shape[-1:] == (6,)


@_fast(60)
@given(LENGTHS, st.none() | JUNK | st.lists(st.floats(-2, 2), min_size=6, max_size=6),
       st.none() | st.sampled_from([1e-12, 1e-6]))
def test_inverse_answers_any_lengths_and_guess(lengths, guess, tol):
    _inverse_property(lengths, guess, tol)


# -- geometries into Platform ----------------------------------------------------------------
GEOM = st.floats(0.01, 5.0) | NUMBER | JUNK


def _platform_property(ur, lr, h, lim, angle):
    _outcome("platform", lambda: cueing.Platform.symmetric(
        upper_radius=ur, lower_radius=lr, neutral_height=h, length_limits=lim,
        upper_pair_angle=angle))


@_fast(60)
@given(GEOM, GEOM, GEOM, st.lists(st.floats(0.1, 3.0), min_size=2, max_size=2) | JUNK,
       st.floats(0, 2.5) | NUMBER)
def test_platform_answers_any_geometry(ur, lr, h, lim, angle):
    _platform_property(ur, lr, h, lim, angle)


# -- mutated run configs ----------------------------------------------------------------------
BASE = {"name": "fuzz", "dt": 0.05, "duration": 0.2, "aircraft": {"profile": "rest"},
        "washout": {"type": "classical"}, "output": {"plots": False}}
PATHS = [("name",), ("dt",), ("duration",), ("platform",), ("aircraft",),
         ("aircraft", "profile"), ("aircraft", "params"), ("aircraft", "params", "duration"),
         ("aircraft", "segments"), ("aircraft", "replay"), ("washout", "type"),
         ("washout", "params"), ("washout", "params", "surge"),
         ("washout", "params", "surge", "wn"), ("washout", "parameter_set"),
         ("servo", "damping"), ("servo", "natural_frequency_hz"), ("servo", "ideal"),
         ("sensors", "seed"), ("inverse", "iterations"), ("inverse", "predictor"),
         ("limiter", "margin"), ("pilot", "offset"), ("feedback",), ("output", "dir"),
         ("platform", "length_limits"), ("platform", "symmetric"), ("washout", True),
         (1,)]


def _mutated(mutations):
    data = yaml.safe_load(yaml.safe_dump(BASE))
    for path, value in mutations:
        node = data
        for key in path[:-1]:
            if not isinstance(node.get(key), dict):
                node[key] = {}
            node = node[key]
        node[path[-1]] = value
    return data


def _config_property(mutations):
    data = _mutated(mutations)
    cfg = _outcome("config", config_from_dict, data)
    if cfg is not None:
        _outcome("config", prepare, cfg)


@_fast(150)
@given(st.lists(st.tuples(st.sampled_from(PATHS), JUNK), min_size=1, max_size=3))
def test_mutated_run_configs_answer_clearly(mutations):
    _config_property(mutations)


YAML_PIECES = st.sampled_from([
    "dt: 0.01\n", "name: x\n", "a: &a [1, 2, 3]\nb: [*a, *a]\n", "{", "[", "]", ":", "- ",
    "dt: 99999999999999999999999999999999999999999999999999\n", "true: 1\n", "1: 2\n",
    "name: \"\\0\"\n", "name: \"\\ud800\"\n", "x: !!python/object:os.system [ls]\n",
    "aircraft: {profile: [takeoff]}\n", "<<: {dt: 0.01}\n", "\t", "\x00", "\ufeff", "&x *x\n",
])


def _yaml_property(pieces, depth):
    text = "".join(pieces) + "a: " + "[" * depth + "]" * depth + "\n"
    data = _outcome("yaml", parse_yaml, text)
    if isinstance(data, dict):
        _outcome("yaml", config_from_dict, data)


@_fast(60)
@given(st.lists(YAML_PIECES, max_size=6), st.integers(0, LIMITS["depth"] + 200))
def test_yaml_text_answers_clearly(pieces, depth):
    _yaml_property(pieces, depth)


def test_alias_bomb_is_refused_fast():
    lines = ['a0: &a0 ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    lines += [f"a{i}: &a{i} [" + ",".join([f"*a{i - 1}"] * 9) + "]" for i in range(1, 9)]
    lines.append("name: *a8")
    text = "\n".join(lines) + "\n"
    assert len(text) < 500
    t0 = time.process_time()
    with pytest.raises(ConfigError, match="expands to more than") as err:
        parse_yaml(text, file="bomb.yaml")
    assert len(str(err.value)) < 300 and time.process_time() - t0 < 5


# -- malformed replay CSVs --------------------------------------------------------------------
CELL = (st.floats(-100, 100).map(repr) | st.floats(-100, 100).map(repr)
        | st.floats(allow_nan=True, allow_infinity=True).map(repr)
        | st.sampled_from(["", "nan", "1e308", "-1e308", "x", '"', '"a,b"', "1" * 200,
                           "\x00", "9" * 400]) | st.text(max_size=8))
NUMROW = st.lists(st.floats(-100, 100).map(repr), min_size=6, max_size=6)
ROW = NUMROW | NUMROW | NUMROW | st.lists(CELL, max_size=9)
HEADERS = st.just("t,nx,ny,nz,p,q,r") | st.sampled_from(["t,nx,ny,nz,p,q,r", "t,fx,fy,fz,p,q,r",
                           "t,ax,ay,az,p,q,r,psi,theta,phi", "t,nx,fx,nz,p,q,r", "t,p,q",
                           "", "# only a comment"]) | st.text(max_size=30)


def _replay_property(tmp_path, header, rows, garbage, dt):
    lines = [header] + [f"{k * 0.05:.6g}," + ",".join(r) for k, r in enumerate(rows)]
    body = ("\n".join(lines) + "\n").encode("utf-8", "surrogatepass") + garbage
    path = tmp_path / "fuzz.csv"
    path.write_bytes(body)
    cues = _outcome("replay", lambda: replay.load(path, dt=dt))
    if cues is not None:
        assert cues.t.ndim == 1 and cues.specific_force.shape == (cues.t.size, 3)


@_fast(60)
@given(HEADERS, st.lists(ROW, max_size=8),
       st.sampled_from([b"", b"\xff\xfe", b"1,2,3\n", b"0" * 200_000]),
       st.none() | st.sampled_from([1 / 60, 1e-7]))
def test_replay_csv_answers_clearly(tmp_path_factory, header, rows, garbage, dt):
    _replay_property(tmp_path_factory.mktemp("replay"), header, rows, garbage, dt)


# -- the campaign (-m campaign) ----------------------------------------------------------------
def _campaign_properties(tmp):
    """name -> (the property with its strategies, inputs at scale 1)."""
    return {
        "loop": (given(st.integers(1, 40).flatmap(_history),
                       st.sampled_from([1e-3, 0.1, 1.0, 10.0]))(_loop_property), 5000),
        "loop-junk": (given(JUNK, JUNK, JUNK)(_loop_junk_property), 3000),
        "inverse": (given(LENGTHS, st.none() | JUNK | st.lists(st.floats(-2, 2), min_size=6,
                                                             max_size=6),
                          st.none() | st.sampled_from([1e-12, 1e-6]))(_inverse_property),
                    30000),
        "platform": (given(GEOM, GEOM, GEOM,
                           st.lists(st.floats(0.1, 3.0), min_size=2, max_size=2) | JUNK,
                           st.floats(0, 2.5) | NUMBER)(_platform_property), 30000),
        "config": (given(st.lists(st.tuples(st.sampled_from(PATHS), JUNK), min_size=1,
                                  max_size=3))(_config_property), 10000),
        "yaml": (given(st.lists(YAML_PIECES, max_size=6),
                       st.integers(0, LIMITS["depth"] + 200))(_yaml_property), 30000),
        "replay": (given(HEADERS, st.lists(ROW, max_size=8),
                         st.sampled_from([b"", b"\xff\xfe", b"1,2,3\n"]),
                         st.none() | st.sampled_from([1 / 60, 1e-7]))(
            lambda h, r, g, d: _replay_property(tmp, h, r, g, d)), 3000),
    }


CAMPAIGN_NAMES = ("loop", "loop-junk", "inverse", "platform", "config", "yaml", "replay")


@pytest.mark.campaign
@pytest.mark.parametrize("name", CAMPAIGN_NAMES)
def test_campaign(name, tmp_path_factory, capsys):
    """One property on many inputs; 111,000 inputs in all at CUEING_FUZZ_SCALE=1
    (docs/robustness.md).  New inputs every campaign from a printed seed;
    ``CUEING_FUZZ_SEED=<seed>`` repeats one exactly."""
    prop, n = _campaign_properties(tmp_path_factory.mktemp("campaign"))[name]
    n = max(1, int(n * SCALE))
    run_seed = int(os.environ.get("CUEING_FUZZ_SEED", time.time_ns() % 2**32))
    COUNTS.pop(name, None)
    t0 = time.perf_counter()
    seed(run_seed)(settings(max_examples=n, deadline=None, database=None,
                            suppress_health_check=list(HealthCheck))(prop))()
    c = COUNTS[name]
    with capsys.disabled():
        print(f"\ncampaign {name} (CUEING_FUZZ_SEED={run_seed}): {c['inputs']} inputs in "
              f"{time.perf_counter() - t0:.0f} s: {c['error']} CueingError, {c['valid']} "
              "valid results")
    assert c["inputs"] >= min(n, 100) and math.isfinite(c["inputs"])
