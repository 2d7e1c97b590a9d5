"""Building the Figure 6 blocks a :class:`~cueing.runs.config.RunConfig` describes: the
platform, the aircraft cues, the washout (from the registry), the limiter, the servo, the
sensors and the inverse, and the resolved config a rerun needs."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np

import aircraft
from aircraft import replay

from ..budget import check_frames
from ..errors import ConfigError, CueingError
from ..motion import Figure6Loop, Limiter, MotionBase, Potentiometers, ServoParams, ServoRate
from ..platform import InverseTransformation, Platform
from ..washout import build_washout
from .config import RunConfig

__all__ = ["build_platform", "build_cues", "fit_duration", "build_loop", "check_offline",
           "servo_params", "resolved_config"]


def build_platform(cfg: RunConfig) -> Platform:
    """The platform a config names: ``langley``, a YAML file, or an inline mapping."""
    spec = cfg.platform
    if spec == "langley":
        return Platform.langley()
    if isinstance(spec, dict):
        return Platform.from_dict(spec, source=cfg.source, key="platform")
    path = cfg.resolve(spec)
    if not path.exists():
        raise ConfigError(f"found {spec!r}; expected 'langley' or an existing platform file "
                          f"(looked for {path})", file=cfg.source, key="platform", value=spec)
    return Platform.from_yaml(path)


def _cues_from_source(cfg: RunConfig):
    spec, dt, file = cfg.aircraft, cfg.dt, cfg.source
    if spec.profile is not None:
        try:
            return aircraft.profile(spec.profile, dt=dt, **(spec.params or {}))
        except ConfigError as exc:
            raise exc.within("" if exc.key == "profile" else "params") from None
    if spec.segments is not None:
        if isinstance(spec.segments, str):
            return aircraft.profile_from_yaml(cfg.resolve(spec.segments), dt=dt)
        return aircraft.profile_from_segments(spec.segments, dt=dt, source=file, key="segments")
    if spec.replay is not None:
        return replay.cues_from_spec(spec.replay, dt, cfg.base_dir, source=file)
    from aircraft import jsbsim                       # optional dependency: imported on use

    return jsbsim.cues_from_spec(spec.jsbsim, dt, source=file)


def build_cues(cfg: RunConfig):
    """The aircraft cues (an :class:`aircraft.Cues`) the config's ``aircraft`` names."""
    file = cfg.source
    try:
        return _cues_from_source(cfg)
    except ConfigError as exc:
        if exc.file and file is not None and Path(exc.file) != Path(file):
            # an error in another file the run names (a replay, a segment profile): say
            # which run config and key led there, then what is wrong in that file
            raise ConfigError(str(exc), file=file, key=f"aircraft.{cfg.aircraft.source}") \
                from None
        raise exc.within("aircraft", file) from None
    except (CueingError, ValueError) as exc:
        raise ConfigError(str(exc), file=file, key="aircraft") from None


def fit_duration(cfg: RunConfig, cues, warnings: list):
    """The cue histories ``(t, f, w)`` cut or extended (last cues held) to ``duration``."""
    t = np.asarray(cues.t, dtype=float)
    f = np.asarray(cues.specific_force, dtype=float)
    w = np.asarray(cues.angular_velocity, dtype=float)
    if cfg.duration is None:
        return t, f, w
    n = check_frames(math.floor(cfg.duration / cfg.dt + 1e-9) + 1,
                     what=f"the run ({cfg.duration:g} s at dt = {cfg.dt:g} s)", file=cfg.source,
                     key="duration")
    if n <= t.size:
        return t[:n], f[:n], w[:n]
    warnings.append(f"duration {cfg.duration:g} s is longer than the aircraft cues "
                    f"({t[-1] - t[0]:g} s): the last cues are held")
    extra = n - t.size
    t_new = np.concatenate([t, t[-1] + cfg.dt * np.arange(1, extra + 1)])
    return (t_new, np.vstack([f, np.repeat(f[-1:], extra, 0)]),
            np.vstack([w, np.repeat(w[-1:], extra, 0)]))


def servo_params(cfg: RunConfig, platform: Platform) -> ServoParams:
    """The servo parameters of a config, rate and acceleration limits derived if not given."""
    s = cfg.servo
    over = {k: getattr(s, k) for k in ("velocity_limit", "acceleration_limit")
            if getattr(s, k) is not None}
    return ServoParams.for_platform(platform, natural_frequency_hz=s.natural_frequency_hz,
                                    damping=s.damping, delay=s.delay, cushion=s.cushion, **over)


def resolved_config(cfg: RunConfig, platform: Platform) -> dict:
    """The config with everything a rerun needs spelled out: absolute paths, the complete
    washout parameters, the derived servo limits (what ``config.yaml`` holds)."""
    data = copy.deepcopy(cfg.data())
    if isinstance(data["platform"], str) and data["platform"] != "langley":
        data["platform"] = str(cfg.resolve(data["platform"]).resolve())
    src = data["aircraft"]
    if isinstance(src.get("segments"), str):
        src["segments"] = str(cfg.resolve(src["segments"]).resolve())
    if isinstance(src.get("replay"), dict) and "path" in src["replay"]:
        src["replay"]["path"] = str(cfg.resolve(src["replay"]["path"]).resolve())
    params = cfg.washout_params
    w = data["washout"]
    w["parameter_set"] = w["parameter_set"] or getattr(params, "name", None)
    unset = set(_realtime_only(params)) - set(cfg.washout.params)   # defaults, real time only
    w["params"] = params.model_dump(mode="json", exclude=unset)
    servo = servo_params(cfg, platform)
    data["servo"]["velocity_limit"] = servo.velocity_limit
    data["servo"]["acceleration_limit"] = servo.acceleration_limit
    return data


def _realtime_only(params) -> dict:
    """``{key: why}`` of the washout parameters that act only in real time
    (``REALTIME_ONLY`` of the parameter model, e.g. :class:`cueing.washout.mpc.MPCParams`)."""
    return dict(getattr(type(params), "REALTIME_ONLY", {}))


def check_offline(cfg: RunConfig) -> None:
    """Refuse a washout key that acts only in real time when the config gives it to an
    offline run (``cueing run``, sweeps, batches): accepted, it would do nothing.  Only a
    value the config's ``washout.params`` gives (the merged model holds every key)."""
    for key, why in _realtime_only(cfg.washout_params).items():
        if key in cfg.washout.params:
            value = cfg.washout.params[key]
            raise ConfigError(f"found {value!r}; {why}: remove it from an offline run (cueing "
                              "live accepts it)", file=cfg.source, key=f"washout.params.{key}",
                              value=value)


def build_loop(cfg: RunConfig, platform: Platform, realtime: bool = False) -> Figure6Loop:
    """Washout, servo-rate stage, limiter, servo, sensors and inverse as the config says.

    ``realtime`` (``cueing live``): the washout's wall-clock deadline counts
    (``MPCWashout.realtime``); offline (the default) a key that acts only in real time is
    refused (:func:`check_offline`)."""
    dt = cfg.dt
    if not realtime:
        check_offline(cfg)
    washout = build_washout(cfg.washout.type, dt, cfg.washout_params, platform)
    if realtime and hasattr(washout, "realtime"):       # live: the MPC's deadline counts
        washout.realtime = True
    params = servo_params(cfg, platform)
    if hasattr(washout, "set_servo"):           # the MPC plans for what this servo tracks
        washout.set_servo(params)
    try:
        limiter = Limiter(platform, dt, params.velocity_limit, params.acceleration_limit,
                          margin=cfg.limiter.margin)
    except ConfigError as exc:
        raise exc.within("", cfg.source) from None
    servo = None if cfg.servo.ideal else MotionBase(platform, dt, params)
    sn = cfg.sensors
    sensors = None
    if sn.noise_std > 0 or sn.quantum > 0:
        sensors = Potentiometers(sn.noise_std, sn.quantum, np.random.default_rng(sn.seed))
    inv = cfg.inverse
    # Measured lengths may lie just past an end stop (sensor noise): flagged after the run
    # (RunResult.warnings), not an error that ends it.
    inverse = None if inv.converged else InverseTransformation(
        platform, iterations=inv.iterations, predictor=inv.predictor, check_stroke=False,
        frame_time=dt)
    # what the servo tracks within its spec (docs/servo.md); an ideal base tracks anything
    rate = None if servo is None else ServoRate.for_servo(dt, params,
                                                          cfg.limiter.servo_spec_fraction)
    return Figure6Loop(platform, washout, limiter, servo, sensors, inverse,
                       feedback=cfg.feedback, servo_rate=rate)
