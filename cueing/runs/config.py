"""Run configurations: the typed :class:`RunConfig` (pydantic), read from YAML, with its
JSON Schema.

Every default lives in the field that holds it; every range in the field's type
(:mod:`cueing.configtypes`).  Every error is a :class:`~cueing.errors.ConfigError` naming
the file, the key path, the value found and what is allowed.  Paths in a config resolve
relative to the config file.  See ``docs/runs.md``; ``configs/runs/`` holds one config per
example, each checked against ``configs/schema/run.schema.json`` (``cueing schema``).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from pydantic import Field, PrivateAttr, field_validator, model_validator
from pydantic_core import PydanticCustomError

from ..configtypes import (Choice, Flag, Model, Number, Text, Vector, Whole, short,
                           validate_model)
from ..constants import (SERVO_DAMPING, SERVO_DELAY, SERVO_NATURAL_FREQUENCY_HZ,
                         SERVO_SPEC_FRACTION)
from ..platform import PREDICTORS
from ..washout import WASHOUTS, washout_params
from ..yamlio import load_yaml
from .live_config import LiveConfig

__all__ = ["RunConfig", "load_config", "config_from_dict", "run_schema", "AIRCRAFT_SOURCES",
           "SCHEMA_COMMENT"]

AIRCRAFT_SOURCES = ("profile", "segments", "replay", "jsbsim")

#: The first line of every shipped run config: YAML-aware editors complete and check keys.
SCHEMA_COMMENT = "# yaml-language-server: $schema=../schema/run.schema.json"


class ServoConfig(Model):
    """The motion base's actuator servos (``docs/servo.md``): the keys, units and defaults of
    :class:`cueing.platform.actuators.ServoParams` (Hz, s, m/s, m/s^2, m), limits derived by
    :func:`cueing.platform.actuators.actuator_limits` when not given."""

    ideal: Flag = Field(False, description="an ideal base: at every command by the next frame")
    natural_frequency_hz: Number(0.0, 500.0, lo_open=True, description="Hz") = \
        SERVO_NATURAL_FREQUENCY_HZ
    damping: Number(0.0, 10.0, lo_open=True, description="damping ratio, 1") = SERVO_DAMPING
    delay: Number(0.0, 1.0, description="transport delay, s") = SERVO_DELAY
    velocity_limit: Number(0.0, 100.0, lo_open=True, optional=True,
                           description="actuator rate limit, m/s; null: derived") = None
    acceleration_limit: Number(0.0, 1000.0, lo_open=True, optional=True,
                               description="actuator acceleration limit, m/s^2; null: "
                                           "derived") = None
    cushion: Number(0.0, 1.0, description="end-stop cushion length at each end, m: inside "
                    "it a leg moving towards the end is slowed so that it stops before the "
                    "end (docs/servo.md); 0: none") = 0.0


class SensorsConfig(Model):
    """The potentiometers that measure the actuator lengths."""

    noise_std: Number(0.0, 0.1, description="Gaussian noise, m") = 0.0
    quantum: Number(0.0, 0.1, description="resolution, m; 0: none") = 0.0
    seed: Whole(0, description="seed of the noise generator") = 0


class InverseConfig(Model):
    """The inverse transformation in the loop (TN D-7067 eq. 4-10)."""

    iterations: Whole(1, 10, description="Newton-Raphson iterations per frame") = 1
    predictor: Choice(*PREDICTORS, description="warm-start predictor") = "none"
    converged: Flag = Field(False, description="a converged inverse instead of real time")


class LimiterConfig(Model):
    """The length-space limiter between washout and servo."""

    margin: Number(0.0, 0.5, description="distance kept from each end of the stroke, m") = 0.01
    servo_spec_fraction: Number(0.0, 1.0, optional=True, description=(
        "the servo-rate stage (docs/servo.md): each pose axis of the washout's request is "
        "rate-limited so that the servo's delay error |c1| v stays within this fraction of "
        "the servo specification (3.074 mm, 0.8726 mrad); 0 or null: off")) = SERVO_SPEC_FRACTION


class PilotConfig(Model):
    """Where the pilot's head is."""

    offset: Vector(3, description="head relative to the payload centroid, m (z down)") = \
        [0.0, 0.0, 0.0]


class OutputConfig(Model):
    """Where results go."""

    dir: Text(1000, description="folder, relative to the config, inside the working "
                                "directory; null: out/<name>") | None = None
    plots: Flag = True


class WashoutConfig(Model):
    """The washout: ``type`` from the registry, an optional named set, parameter overrides."""

    type: Choice(*WASHOUTS, description="washout algorithm") = "classical"
    parameter_set: str | None = Field(None, description="named base set; null: the default")
    params: dict[str, Any] = Field(default_factory=dict,
                                   description="parameters merged over the set")


class AircraftConfig(Model):
    """Where the cues come from: exactly one of the source keys."""

    profile: str | None = Field(None, description="a built-in profile (cueing profiles)")
    params: dict[str, Any] | None = Field(None, description="profile parameters")
    segments: str | list | None = Field(None, description="segment profile: file or list")
    replay: dict[str, Any] | None = Field(None, description="recorded-flight replay")
    jsbsim: dict[str, Any] | None = Field(None, description="JSBSim flight")

    @model_validator(mode="before")
    @classmethod
    def _known_keys(cls, data):
        data = super()._known_keys(data)            # a mapping with known keys only
        given = [k for k in AIRCRAFT_SOURCES if data.get(k) is not None]
        if len(given) != 1:
            raise PydanticCustomError(
                "cueing_source", "expected exactly one source key of {keys}, found {found}",
                {"keys": ", ".join(AIRCRAFT_SOURCES), "found": short(given or list(data))})
        if data.get("params") is not None and given != ["profile"]:
            raise PydanticCustomError("cueing_source", "params: only a profile takes params")
        return data

    @property
    def source(self) -> str:
        """Which source key is given."""
        return next(k for k in AIRCRAFT_SOURCES if getattr(self, k) is not None)

    def spec(self) -> dict:
        """The section as a plain mapping, unset keys left out."""
        return self.model_dump(exclude_none=True)


class RunConfig(Model):
    """A validated run configuration (``docs/runs.md``).

    Sections are typed objects with attribute access (``cfg.servo.natural_frequency_hz``);
    :meth:`data` is the complete mapping with every default filled in.  ``source`` is the
    file it came from (None for a mapping) and ``base_dir`` the folder relative paths
    resolve against.
    """

    name: Text(200, description="run name (output folder out/<name>, the name made safe "
                                "for a folder)") = "run"
    dt: Number(1e-4, 0.1, description="frame time, s") = 1.0 / 60.0
    duration: Number(0.0, 86400.0, lo_open=True, optional=True,
                     description="s; null: the length of the aircraft cues") = None
    platform: str | dict[str, Any] = Field("langley", description="'langley', a platform "
                                                                  "file or a mapping")
    aircraft: AircraftConfig = Field(default_factory=lambda: AircraftConfig(profile="takeoff",
                                                                            params={}))
    washout: WashoutConfig = Field(default_factory=WashoutConfig)
    servo: ServoConfig = Field(default_factory=ServoConfig)
    sensors: SensorsConfig = Field(default_factory=SensorsConfig)
    inverse: InverseConfig = Field(default_factory=InverseConfig)
    limiter: LimiterConfig = Field(default_factory=LimiterConfig)
    pilot: PilotConfig = Field(default_factory=PilotConfig)
    feedback: Flag = Field(True, description="feed the inverse's estimate to the washout")
    output: OutputConfig = Field(default_factory=OutputConfig)
    live: LiveConfig | None = Field(None, description="cueing live: the network stream, the "
                                                      "rig output, engage and park; null: "
                                                      "not a live config")

    _source: Path | None = PrivateAttr(None)
    _base_dir: Path = PrivateAttr(default_factory=Path.cwd)
    _washout_params: Any = PrivateAttr(None)

    @field_validator("platform", mode="before")
    @classmethod
    def _platform_kind(cls, value):
        if not isinstance(value, (str, dict)):
            raise PydanticCustomError(
                "cueing_platform", "expected 'langley', a platform file path or a mapping, "
                "found {found}", {"found": short(value)})
        return value

    @property
    def source(self) -> Path | None:
        return self._source

    @property
    def base_dir(self) -> Path:
        return self._base_dir

    @property
    def washout_params(self):
        """The washout's validated parameter model (the set merged with ``params``)."""
        if self._washout_params is None:            # built by model_validate, not a loader
            w = self.washout
            self._washout_params = washout_params(w.type, w.params, w.parameter_set,
                                                  file=self._source)
        return self._washout_params

    def resolve(self, path) -> Path:
        """A path from the config, relative to the config file's folder."""
        p = Path(path)
        return p if p.is_absolute() else (self._base_dir / p)

    def data(self) -> dict:
        """The complete config as plain data (what ``config.yaml`` holds before resolution)."""
        out = self.model_dump(mode="json")
        out["aircraft"] = self.aircraft.spec()
        return out


def config_from_dict(data, *, source=None, base_dir=None) -> RunConfig:
    """Validate a run config mapping (e.g. loaded from YAML); see :func:`load_config`."""
    if isinstance(data, dict) and "name" not in data and source is not None:
        data = {"name": Path(source).stem, **data}
    cfg = validate_model(RunConfig, data, file=source)
    cfg._source = Path(source) if source is not None else None
    cfg._base_dir = Path(base_dir) if base_dir is not None else Path.cwd()
    cfg.washout_params                               # validated now: errors before any run
    return cfg


def load_config(path) -> RunConfig:
    """Read and validate a run config file."""
    path = Path(path)
    return config_from_dict(load_yaml(path), source=path, base_dir=path.resolve().parent)


def run_schema() -> dict:
    """The JSON Schema of run configs (what ``cueing schema`` writes)."""
    schema = RunConfig.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "cueing run config"
    return schema


def schema_text() -> str:
    """:func:`run_schema` as the text of ``configs/schema/run.schema.json``."""
    return json.dumps(run_schema(), indent=2, sort_keys=False) + "\n"
