"""Issue 21, item 4: every key has an effect or an error.

Walks every key of every washout's parameter model (:data:`cueing.washout.registry.WASHOUTS`,
nested models and each element of a vector included) and of the run config's ``limiter``,
``servo``, ``sensors``, ``inverse`` and ``pilot`` sections, generically: a key added to a
model is walked without editing this file.  For each key, valid different values are tried
(from the key's type and its current value; the model's own validation says which are
valid) until one changes a short run (2 s of cues on all six axes, at 25 Hz, through the
Figure 6 loop); a key none of whose accepted values changes the run fails, unless every
value is refused with a :class:`~cueing.errors.ConfigError` that names the key.  "Changes
the run": what ``cueing run`` writes, ``results.csv`` (every frame's cues, poses, lengths and
the washout's signals; by more than 1e-9) or ``summary.json`` (metrics, limiter, servo,
washout), less the wall-clock timings (``timing``, the MPC's ``solve_ms``).  Known gaps are xfail naming the issue (KNOWN);
keys that only act in a state the short run does not reach are walked in one (CONTEXT).
"""

from __future__ import annotations

import copy
import functools
import math
from typing import Literal, get_args, get_origin

import numpy as np
import pytest
import yaml
from pydantic import BaseModel

from cueing.errors import ConfigError
from cueing.runs.config import RunConfig, config_from_dict
from cueing.configtypes import merged
from cueing.runs.simulate import simulate
from cueing.washout.registry import WASHOUTS, washout_params

SEGMENTS = {"duration": 2.0, "frame": "attitude", "channels": {
    "fx": [{"kind": "hold", "start": 0.1, "duration": 1.2, "amplitude": 3.0, "rise": 0.3}],
    "fy": [{"kind": "sine", "start": 0.1, "duration": 1.8, "amplitude": 2.0, "period": 1.2}],
    "fz": [{"kind": "doublet", "start": 0.3, "duration": 1.0, "amplitude": 3.0, "rise": 0.2}],
    "p": [{"kind": "sine", "start": 0.2, "duration": 1.6, "amplitude_deg": 15.0, "period": 0.8}],
    "q": [{"kind": "doublet", "start": 0.2, "duration": 1.2, "amplitude_deg": 12.0,
           "rise": 0.2}],
    "r": [{"kind": "sine", "start": 0.1, "duration": 1.0, "amplitude_deg": 10.0, "period": 1.0},
          {"kind": "hold", "start": 1.0, "duration": 1.0, "amplitude_deg": 20.0, "rise": 0.2}]}}

#: Profiles of the CONTEXT runs: a start at a sustained surge (a trim tilt) and doublets on
#: every axis (plans that leave the stroke, the limiter's stops reached at speed).
TILTED = {"duration": 2.0, "frame": "attitude", "channels": {
    "fx": [{"kind": "hold", "start": 0.0, "duration": 2.0, "amplitude": 3.0, "rise": 0.0}]}}
STROKE = {"duration": 4.0, "frame": "attitude", "channels": {
    "fx": [{"kind": "doublet", "start": 0.1, "duration": 3.0, "amplitude": 8.0, "rise": 0.05}],
    "fy": [{"kind": "doublet", "start": 0.3, "duration": 3.0, "amplitude": 8.0, "rise": 0.05}],
    "fz": [{"kind": "doublet", "start": 0.1, "duration": 3.0, "amplitude": 8.0, "rise": 0.05}],
    "p": [{"kind": "doublet", "start": 0.2, "duration": 2.0, "amplitude_deg": 40.0, "rise": 0.05}],
    "q": [{"kind": "doublet", "start": 0.5, "duration": 2.0, "amplitude_deg": 40.0, "rise": 0.05}],
    "r": [{"kind": "doublet", "start": 0.4, "duration": 2.0, "amplitude_deg": 40.0,
           "rise": 0.05}]}}
PROFILES = {"walk": SEGMENTS, "tilted": TILTED, "stroke": STROKE}

#: Washout parameters the walk starts from (a small horizon keeps the MPC's runs short).
START = {"mpc": {"horizon": 0.5, "knots": 5}}

#: Run-config sections walked besides the washout's, with the run-config keys they need.
SECTIONS = ("limiter", "servo", "sensors", "inverse", "pilot")
RUN_START = {"sensors": {"noise_std": 1e-4, "quantum": 1e-5}}   # so that seed acts
RUN_WASHOUT = "adaptive"        # of the four, the one that drives the legs nearest the ends

_NO_STROKE_MARGIN = {"stroke_margin": 0.0, "stroke_margin_far": 0.0}

#: Keys that act only in a state the walk's short run does not reach, walked in one: the
#: washout parameters (merged over START), run-config sections (merged over RUN_START), the
#: profile (PROFILES) and, for a run-config key, the washout type.
CONTEXT = {
    ("adaptive", ("yaw", "q", "low")): {"washout": {"yaw": {"W_a": 50.0}}},  # the gain falls
    # long blocks at no margin: plans whose true lengths leave the stroke, relinearised
    ("mpc", ("max_iterations",)): {"profile": "stroke", "washout": {
        **_NO_STROKE_MARGIN, "horizon": 2.0, "knots": 3}},
    # a trim tilt the margins cannot hold over the horizon: no QP is feasible, no plan was
    # ever solved, every frame brakes towards neutral
    ("mpc", ("brake_time",)): {"profile": "tilted", "washout": {
        "stroke_margin": 0.3, "stroke_margin_far": 0.3}},
    # plans that reach the stroke: the walk's short run, with the rate and heave
    # references faded over the horizon (issue 21), stays clear of its ends
    ("mpc", ("stroke_margin",)): {"profile": "stroke", "washout": {}},
    ("mpc", ("stroke_margin_far",)): {"profile": "stroke", "washout": {}},
    # the servo overshoots the limiter's stop (10 mm at full speed) past a 5 mm margin: the
    # cues held over the horizon and no unfiltered heave weight (the MPC before issue 21's
    # reference fade and its perceived-rotation rows) drive the legs hardest, and the
    # servo-rate stage is off
    # (limiter.servo_spec_fraction 0): at its default it keeps these commands slow enough
    # that the servo stops short of the end without the cushion
    ("run", ("servo", "cushion")): {"profile": "stroke", "type": "mpc", "washout": {
        **_NO_STROKE_MARGIN, "weight_pose": [0.0] * 6, "weight_velocity": [0.0] * 6,
        "weight_cue_w": [1e5] * 3, "weight_w": [1e5] * 3, "reference_decay": [0.0] * 6,
        "weight_cue_f": [252.0, 308.0, 0.0], "false_rotation_fraction": 10.0},
        "run": {"limiter": {"margin": 0.005, "servo_spec_fraction": 0.0}}}}

#: Keys that are labels, not parameters: recorded in the run's config.yaml, no effect.
LABELS = {("classical", ("source",)): "the parameter set's citation"}

#: Known gaps, strict xfail naming the issue: a gap that closes fails here until removed.
KNOWN: dict = {}


PROFILE_FILES: dict = {}          # PROFILES' paths, written once per module


@pytest.fixture(scope="module", autouse=True)
def _segments_file(tmp_path_factory):
    folder = tmp_path_factory.mktemp("walk")
    for name, profile in PROFILES.items():
        (folder / f"{name}.yaml").write_text(yaml.safe_dump(profile))
        PROFILE_FILES[name] = str(folder / f"{name}.yaml")
    yield
    _base.cache_clear()


def _config(kind, params, run=None, profile="walk") -> dict:
    """A run config of the walk: washout ``kind`` with ``params``, the sections ``run``."""
    data = {"name": "walk", "dt": 0.04, "aircraft": {"segments": PROFILE_FILES[profile]},
            "washout": {"type": kind, "params": params}, "output": {"plots": False}}
    for section, values in merged(RUN_START, run or {}).items():
        data[section] = dict(values)
    return data


def _leaves(value: BaseModel, prefix=()):
    """``(path, field, (value, sibling values))`` of every leaf of a model instance, vectors
    element-wise; the siblings are the other numbers of the same model (a bound binds when
    it meets the value it bounds)."""
    numbers = [v for v in dict(value).values() if _number(v)]
    for name, field in type(value).model_fields.items():
        v = getattr(value, name)
        if isinstance(v, BaseModel):
            yield from _leaves(v, prefix + (name,))
        elif isinstance(v, (tuple, list)) and v and all(_number(x) for x in v):
            for i, x in enumerate(v):
                yield prefix + (name, i), field, (x, ())
        else:
            yield prefix + (name,), field, (v, tuple(x for x in numbers if x != v))


def _number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _candidates(field, value) -> list:
    """Different values of the key's type, moderate ones first, then its siblings'."""
    v, siblings = value
    out = _own_candidates(field, v)
    return out + [x for x in siblings if isinstance(v, float) and x not in out]


def _own_candidates(field, v) -> list:
    ann = field.annotation
    args = [a for a in get_args(ann) if a is not type(None)]
    if get_origin(ann) is Literal or (args and all(isinstance(a, str) for a in args)):
        return [a for a in args if a != v]
    if isinstance(v, bool):
        return [not v]
    if isinstance(v, int):
        return [v + 1, v - 1, 2 * v, 1, 0]
    if isinstance(v, float) and math.isfinite(v) and v != 0.0:
        return [0.5 * v, 2.0 * v, 0.05 * v, 20.0 * v, v + 1.0, -v, 0.0]
    if isinstance(v, float) or v is None:
        return [0.5, 0.05, 1.0, 5.0, 1e-3]
    if isinstance(v, str):
        return [v + "-walk"]
    return []


def _with(data: dict, path, value) -> dict:
    """``data`` with the key ``path`` (its last element an index into a vector) set."""
    if isinstance(path[-1], int):
        return _with(data, path[:-1], [value if i == path[-1] else x
                                       for i, x in enumerate(_get(data, path[:-1]))])
    _get(data, path[:-1])[path[-1]] = value
    return data


def _given(kind, params: dict, path, value) -> dict:
    """The washout parameters ``params`` with the one key ``path`` given as well (a vector
    element: the whole vector, the model's other elements): what a run file gives."""
    if isinstance(path[-1], int):
        full = washout_params(kind, params).model_dump(mode="python")
        path, value = path[:-1], _with({"v": list(_get(full, path[:-1]))}, ("v", path[-1]),
                                       value)["v"]
    out = copy.deepcopy(params)
    node = out
    for key in path[:-1]:
        node = node.setdefault(key, {})
    node[path[-1]] = value
    return out


def _get(data, path):
    for key in path:
        data = data[key]
    return data


def _outcome(cfg_data):
    """``(results.csv table, summary.json less wall-clock times)`` of a short run (what
    ``cueing run`` writes), or the ConfigError."""
    try:
        result = simulate(config_from_dict(cfg_data))
    except ConfigError as exc:
        return exc
    table = np.column_stack([result.t] + [result.signals[s] for s in result.signal_columns
                                          if s in result.signals and "_ms" not in s])
    summary = result.summary()
    summary.pop("timing")
    summary["washout"] = {k: v for k, v in summary["washout"].items() if "_ms" not in k}
    return table, repr(summary)


def _context(kind, path=None):
    """``(washout type, parameters, run sections, profile)`` a key is walked from: START,
    RUN_START and the key's CONTEXT; the parameters only those given (as a run file gives
    them: a key that acts only in real time is refused when given)."""
    ctx = CONTEXT.get((kind, path), {})
    washout = ctx.get("type", RUN_WASHOUT if kind == "run" else kind)
    return (washout, merged(START.get(washout, {}), ctx.get("washout", {})),
            ctx.get("run", {}), ctx.get("profile", "walk"))


@functools.lru_cache(maxsize=None)
def _base(kind, path=None):
    washout, params, run, profile = _context(kind, path)
    return _outcome(_config(washout, params, run, profile))


def _changed(a, b) -> bool:
    if a[0].shape != b[0].shape:
        return True
    with np.errstate(invalid="ignore"):
        diff = np.nanmax(np.abs(a[0] - b[0])) if a[0].size else 0.0
    return bool(diff > 1e-9) or a[1:] != b[1:]


def _washout_cases():
    for kind, entry in WASHOUTS.items():
        start = washout_params(kind, START.get(kind, {}))
        for path, field, value in _leaves(start):
            marks = ()
            if (kind, path) in KNOWN:
                marks = pytest.mark.xfail(reason=KNOWN[(kind, path)], strict=True)
            yield pytest.param(kind, path, field, value, marks=marks,
                               id=f"{kind}:{'.'.join(map(str, path))}")


def _run_cases():
    cfg = RunConfig()
    for section in SECTIONS:
        for path, field, value in _leaves(getattr(cfg, section), (section,)):
            marks = ()
            if ("run", path) in KNOWN:
                marks = pytest.mark.xfail(reason=KNOWN[("run", path)], strict=True)
            yield pytest.param(path, field, value, marks=marks, id=".".join(map(str, path)))


def _check(path, values, outcome_of, base, prefix=""):
    """Pass at the first value that changes the run; fail if a value is accepted and none
    does, or if one is refused without the key's name in the message."""
    key = prefix + ".".join(map(str, path))
    refused, idle = [], []
    for value in values:
        out = outcome_of(value)
        if isinstance(out, ConfigError):
            refused.append(str(out))
        elif _changed(out, base):
            return
        else:
            idle.append(value)
    if idle:
        pytest.fail(f"{key}: accepted {idle!r} and the run did not change ({len(refused)} "
                    "other values refused)")
    assert refused, f"{key}: no value to try"
    name = [k for k in path if isinstance(k, str)][-1]
    for msg in refused:
        assert name in msg, f"{key}: refused without naming the key: {msg}"


@pytest.mark.parametrize("kind, path, field, value", list(_washout_cases()))
def test_every_washout_key_changes_the_run_or_is_refused(kind, path, field, value):
    if (kind, path) in LABELS:
        pytest.skip(f"a label: {LABELS[(kind, path)]}")
    ctx = path if (kind, path) in CONTEXT else None
    base = _base(kind, ctx)
    assert not isinstance(base, ConfigError), base
    _, params, run, profile = _context(kind, ctx)
    _check(path, _candidates(field, value),
           lambda v: _outcome(_config(kind, _given(kind, params, path, v), run, profile)), base,
           prefix="washout.params.")


@pytest.mark.parametrize("path, field, value", list(_run_cases()))
def test_every_run_config_key_of_the_motion_blocks_changes_the_run_or_is_refused(
        path, field, value):
    ctx = path if ("run", path) in CONTEXT else None
    base = _base("run", ctx)
    assert not isinstance(base, ConfigError), base
    washout, params, run, profile = _context("run", ctx)
    sections = merged(merged(RunConfig().model_dump(mode="python", include=set(SECTIONS)),
                             RUN_START), run)

    def outcome_of(v):
        return _outcome(_config(washout, params, _with(copy.deepcopy(sections), path, v),
                                profile))

    _check(path, _candidates(field, value), outcome_of, base)


def _flat(data, prefix=()):
    if isinstance(data, dict):
        for k, v in data.items():
            yield from _flat(v, prefix + (k,))
    else:
        yield prefix, data


@pytest.mark.parametrize("kind", list(WASHOUTS))
def test_one_key_given_leaves_every_other_key_at_its_default(kind):
    """A run file gives any subset of the parameters: setting one key (to a valid value)
    changes that key and no other, nested models included (an adaptive ``heave: {d: 5}``
    once reset heave's ``e`` to the class default 1.56 from heave's own 4.0, and
    ``heave: {p: {low: 0.2}}`` its adaptation rate from 10 to 1)."""
    default = dict(_flat(washout_params(kind).model_dump(mode="python")))
    tried = 0
    for path, field, value in _leaves(washout_params(kind)):
        if isinstance(path[-1], int):
            continue
        for v in _candidates(field, value):
            partial = {}
            node = partial
            for key in path[:-1]:
                node = node.setdefault(key, {})
            node[path[-1]] = v
            try:
                got = dict(_flat(washout_params(kind, partial).model_dump(mode="python")))
            except ConfigError:
                continue
            want = {**default, path: v}
            assert got == want, (path, v, {k: (want[k], got[k]) for k in want
                                            if got[k] != want[k]})
            tried += 1
            break
    assert tried > 10


def test_a_key_that_acts_only_in_real_time_is_refused_offline_and_accepted_live():
    """``deadline_ms`` given to an offline run is a ConfigError naming it, the value and why;
    the live loop (``realtime=True``, what ``cueing live`` builds) takes it and counts it; a
    config that does not give it runs, and neither its resolved ``config.yaml`` nor a live
    session's replay config gives it (both rerun offline)."""
    from cueing.live.recording import replay_config
    from cueing.runs.build import build_loop, build_platform, resolved_config

    cfg = config_from_dict(_config("mpc", {**START["mpc"], "deadline_ms": 5.0}))
    platform = build_platform(cfg)
    with pytest.raises(ConfigError, match=r"washout\.params\.deadline_ms: found 5\.0; acts "
                                          r"only in real time .*max_iterations"):
        build_loop(cfg, platform)
    live = build_loop(cfg, platform, realtime=True)
    assert live.washout.realtime and live.washout.params.deadline_ms == 5.0
    assert "deadline_ms" not in replay_config(cfg, platform)["washout"]["params"]
    plain = config_from_dict(_config("mpc", START["mpc"]))
    assert not build_loop(plain, platform).washout.realtime
    resolved = resolved_config(plain, platform)
    assert "deadline_ms" not in resolved["washout"]["params"]
    assert resolved["washout"]["params"]["max_iterations"] == 2        # the rest spelled out
    build_loop(config_from_dict(resolved), platform)                    # reruns offline
