"""The typed files of many runs: a sweep file (``cueing sweep``) and a tune file
(``cueing tune``), pydantic models on :mod:`cueing.configtypes`.

Both name a base run config, the profiles (any aircraft sources) every case runs on, the
objective and the executor; a sweep lists the parameters to vary (key paths of the run
config: grids, lists or random samples with a seed), a tune file the search space.
Errors name the file, the key path, the value and what is allowed.  See ``docs/sweeps.md``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import Field, model_validator
from pydantic_core import PydanticCustomError

from ..configtypes import Choice, Flag, Model, Number, Whole, short, validate_model
from ..yamlio import load_yaml

__all__ = ["Dimension", "Objective", "ExecutorConfig", "SweepFile", "TuneFile",
           "load_sweep", "load_tune", "DEFAULT_WEIGHTS", "SCORES"]

#: Per-axis weights of the perceived cue error (fx, fy, fz per m/s^2; p, q, r per rad/s):
#: 0.1 rad/s of angular-rate error counts as much as 1 m/s^2 of specific force (a choice).
DEFAULT_WEIGHTS = {"fx": 1.0, "fy": 1.0, "fz": 1.0, "p": 10.0, "q": 10.0, "r": 10.0}

#: The objective scores a sweep or a tuning can minimise (``objective.score``), each with the
#: text its outputs state it by.  ``threshold``: the perceptual score of
#: :mod:`cueing.perception.thresholds`, each axis's RMS cue error in multiples of its
#: perception threshold, combined as the RMS over the six axes (dimensionless).
#: ``weighted_rms``: the weighted sum of the per-axis RMS perceived errors (``weights``).
SCORES = {
    "threshold": "threshold score (RMS cue error / perception threshold, RMS over the six "
                 "axes; dimensionless)",
    "weighted_rms": "perceived cue error (weighted sum of the per-axis RMS perceived "
                    "errors; m/s^2 and rad/s by the weights)",
}

_KINDS = ("values", "linspace", "uniform", "log_uniform", "choice")
_W = Number(0.0, 1e6, description="weight of the axis's RMS perceived error")


class Dimension(Model):
    """One varied key path: exactly one of ``values`` (a list, part of the grid),
    ``linspace`` ([start, stop, num], part of the grid), ``uniform`` / ``log_uniform``
    ([lo, hi], drawn per sample) or ``choice`` (a list, drawn per sample)."""

    values: list | None = None
    linspace: list | None = None
    uniform: list | None = None
    log_uniform: list | None = None
    choice: list | None = None

    @model_validator(mode="before")
    @classmethod
    def _known_keys(cls, data):
        if not isinstance(data, dict):             # a bare list is a list of values
            data = {"values": data} if isinstance(data, list) else data
        data = super()._known_keys(data)
        given = [k for k in _KINDS if data.get(k) is not None]
        if len(given) != 1:
            raise PydanticCustomError("cueing_dimension", "expected exactly one of {kinds}, "
                                      "found {found}", {"kinds": ", ".join(_KINDS),
                                                        "found": short(given or list(data))})
        kind, value = given[0], data[given[0]]
        if not isinstance(value, list) or not value:
            raise PydanticCustomError("cueing_dimension", "{kind}: expected a non-empty list, "
                                      "found {found}", {"kind": kind, "found": short(value)})
        if kind in ("uniform", "log_uniform", "linspace"):
            _check_range(kind, value)
        return data

    @property
    def kind(self) -> str:
        return next(k for k in _KINDS if getattr(self, k) is not None)

    @property
    def random(self) -> bool:
        """Drawn per sample (not part of the grid)."""
        return self.kind in ("uniform", "log_uniform", "choice")


def _check_range(kind, value):
    n = 3 if kind == "linspace" else 2
    ok = len(value) == n and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                 for v in value)
    if ok and kind == "linspace":
        ok = isinstance(value[2], int) and value[2] >= 1
    elif ok:
        ok = value[0] < value[1] and (kind == "uniform" or value[0] > 0)
    if not ok:
        what = ("[start, stop, num] with num a whole number >= 1" if kind == "linspace" else
                "[lo, hi] with lo < hi" + (" and lo > 0" if kind == "log_uniform" else ""))
        raise PydanticCustomError("cueing_dimension", "{kind}: found {found}; expected {what}",
                                  {"kind": kind, "found": short(value), "what": what})


class Objective(Model):
    """What a good case is: a small ``score`` (:data:`SCORES`; the threshold score by
    default), no limiter intervention, a smallest stroke margin above
    ``min_stroke_margin`` and, when ``max_false_rotation`` is set, at most that many
    false rotational-cue frames (``docs/sweeps.md``).  ``weights`` belong to ``weighted_rms`` and
    are refused with the threshold score, whose axes are combined only as dimensionless
    numbers."""

    score: Choice(*SCORES, description="the objective: threshold (perception thresholds, "
                                       "dimensionless) or weighted_rms") = "threshold"
    weights: dict[str, _W] = Field(default_factory=lambda: dict(DEFAULT_WEIGHTS),
                                   description="per-axis weights (fx fy fz p q r) of "
                                               "weighted_rms, merged over the defaults")
    max_interventions: Whole(0, description="limiter interventions allowed per run") = 0
    min_stroke_margin: Number(0.0, 1.0, description="smallest stroke margin allowed, m") = 0.02
    max_false_rotation: Whole(0, description="false rotational-cue frames allowed per run "
                              "(p, q, r summed: perceived above the threshold opposite to "
                              "the aircraft's, or while the aircraft's is below it); null: "
                              "no bound") | None = None

    @model_validator(mode="after")
    def _axes(self):
        if self.score != "weighted_rms" and "weights" in self.model_fields_set:
            raise PydanticCustomError(
                "cueing_weights", "weights: found {found} with score {score}; weights "
                "apply to score weighted_rms only (the threshold score combines the "
                "per-axis scores as dimensionless numbers); remove them or set score: "
                "weighted_rms", {"found": short(self.weights), "score": self.score})
        bad = [k for k in self.weights if k not in DEFAULT_WEIGHTS]
        if bad:
            raise PydanticCustomError("cueing_axes", "weights: unknown axis {found}; expected "
                                      "axes of fx, fy, fz, p, q, r", {"found": short(bad[0])})
        object.__setattr__(self, "weights", {**DEFAULT_WEIGHTS, **self.weights})
        return self

    @property
    def label(self) -> str:
        """The objective as its outputs state it (``SCORES``)."""
        return SCORES[self.score]


class ExecutorConfig(Model):
    """Where cases run: local processes (default) or a Dask cluster."""

    scheduler: str | None = Field(None, description="Dask scheduler address (tcp://host:"
                                                    "8786); null: local processes")
    workers: Whole(1, 1024, description="local worker processes; 1: in this process") | None \
        = None
    batch_size: Whole(1, 4096, description="cases per task, stepped as one batch") = 64
    batched: Flag = Field(True, description="step a task's cases as one batch")


class _ManyRuns(Model):
    name: str = "sweep"
    base: str | dict[str, Any] | None = Field(None, description="base run config: a file "
                                              "(relative to this file), a mapping, or null")
    profiles: dict[str, Any] | list = Field(default_factory=lambda: ["takeoff"],
                                            description="name -> aircraft source")
    objective: Objective = Field(default_factory=Objective)
    executor: ExecutorConfig = Field(default_factory=ExecutorConfig)
    seed: Whole(0, description="seed of every random draw") = 0
    output: str | None = Field(None, description="folder; null: out/sweeps/<name>")


class SweepFile(_ManyRuns):
    """A sweep (``cueing sweep``): every combination of the grid, times ``samples``
    random draws of the random dimensions, each run on every profile."""

    vary: dict[str, Dimension] = Field(default_factory=dict,
                                       description="run-config key path -> dimension")
    samples: Whole(1, 10**6, description="random draws per grid point") = 1


class TuneFile(_ManyRuns):
    """An automatic tuning (``cueing tune``) over ``params`` (random dimensions only)."""

    name: str = "tune"
    params: dict[str, Dimension] = Field(description="run-config key path -> search range")
    trials: Whole(1, 10**6, description="trials of the search") = 64
    batch: Whole(1, 4096, description="trials asked at once, run as one batch") = 16
    sampler: Choice("tpe", "random", description="Optuna sampler") = "tpe"
    start_from_base: Flag = Field(True, description="the base values as the first trial")
    check: dict[str, Any] | list = Field(default_factory=list,
                                         description="profiles the best is checked on")

    @model_validator(mode="after")
    def _random_only(self):
        for path, dim in self.params.items():
            if not dim.random:
                raise PydanticCustomError(
                    "cueing_dimension", "params.{path}: found {kind}; expected a search "
                    "range: uniform, log_uniform or choice", {"path": path, "kind": dim.kind})
        return self


def _load(model, path):
    path = Path(path)
    data = load_yaml(path)
    if isinstance(data, dict) and "name" not in data:
        data = {"name": path.stem, **data}
    return validate_model(model, data, file=path)


def load_sweep(path) -> SweepFile:
    """Read and validate a sweep file."""
    return _load(SweepFile, path)


def load_tune(path) -> TuneFile:
    """Read and validate a tune file."""
    return _load(TuneFile, path)
