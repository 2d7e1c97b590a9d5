"""``simulate(config) -> RunResult``: build the Figure 6 blocks from a config and run them."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import bounded
from .build import build_cues, build_loop, build_platform, fit_duration
from .config import RunConfig, config_from_dict, load_config
from .result import build_result

__all__ = ["simulate", "prepare", "run_prepared", "as_config"]


def as_config(config) -> RunConfig:
    """A :class:`RunConfig` from a RunConfig, a path or a mapping."""
    if isinstance(config, RunConfig):
        return config
    if isinstance(config, (str, Path)):
        return load_config(config)
    if isinstance(config, dict):
        return config_from_dict(config)
    raise TypeError(f"config: expected a RunConfig, a path or a dict, found {type(config)}")


def prepare(config):
    """Everything a run needs, built and checked before the first frame.

    Returns ``(cfg, platform, (t, f, w), loop, warnings)``; raises ConfigError naming the
    file and key for anything the config gets wrong.
    """
    cfg = as_config(config)
    platform = build_platform(cfg)
    warnings: list = []
    t, f, w = fit_duration(cfg, build_cues(cfg), warnings)
    loop = build_loop(cfg, platform)
    if getattr(cfg.washout_params, "preview", False):   # offline: the whole profile ahead
        loop.washout.set_preview(t, f, w)
    return cfg, platform, (t, f, w), loop, warnings


def simulate(config, progress=None):
    """Run the Figure 6 loop a config describes.

    Parameters
    ----------
    config : RunConfig, path or dict
        A run config (``docs/runs.md``).
    progress : callable(done, total), optional
        Called after every frame.

    Returns
    -------
    RunResult
        If a frame fails, the result of the frames completed so far with ``error`` set;
        if a KeyboardInterrupt stops the loop, with ``interrupted`` set.
    """
    return run_prepared(*prepare(config), progress=progress)


def run_prepared(cfg, platform, cues, loop, warnings, progress=None, after_loop=None):
    """Run what :func:`prepare` built; see :func:`simulate`.  ``after_loop()``, if given, is
    called as soon as the loop has stopped (before the result is built)."""
    t, f, w = cues
    record = loop.run(t, f, w, progress=progress)
    if after_loop is not None:
        after_loop()
    error = None
    if record.error is not None:
        exc = record.error
        error = (f"{type(exc).__name__} at t = {t[min(record.completed, t.size - 1)]:.4f} s: "
                 f"{bounded(exc)}")
    with np.errstate(all="ignore"):     # a metric that overflows is reported as null
        result = build_result(platform, t, f, w, record, dt=cfg.dt, r_pilot=cfg.pilot.offset,
                              limiter=loop.limiter, warnings=warnings, error=error,
                              servo_rate=loop.servo_rate)
    result.washout = loop.washout.summary()
    return result
