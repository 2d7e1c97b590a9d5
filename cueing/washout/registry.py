"""The washout registry: ``washout.type`` -> the class, its parameter model, its named sets
and its batch form (or why it has none).

Adding a washout is one module (the class and its pydantic parameter model) plus one entry
in :data:`WASHOUTS`; the run config, the loop and the results need no edit.  A washout's
batch form (B cases stepped as arrays, for sweeps) sits beside it, in its own family of
modules (``classical_batch.py`` beside ``classical.py``), and is named in its entry; a
washout without one says why in ``per_case``, and sweeps run its cases one by one with that
reason in their output (:func:`batch_reason`).  There is no other list of batch forms.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping

from pydantic import BaseModel

from ..configtypes import merged, validate_model
from ..errors import ConfigError
from .adaptive import AdaptiveParams, AdaptiveWashout
from .adaptive_batch import AdaptiveBatch
from .classical import ClassicalWashout
from .classical_batch import ClassicalBatch
from .classical_params import DEFAULT_PARAMETER_SET, PARAMETER_SETS, ClassicalParams
from .mpc import MPCParams, MPCWashout
from .optimal import OptimalParams, OptimalWashout
from .optimal_batch import OptimalBatch

__all__ = ["WashoutEntry", "WASHOUTS", "washout_params", "build_washout", "batch_reason",
           "batch_washouts"]


@dataclass(frozen=True)
class WashoutEntry:
    """One washout type.

    Attributes
    ----------
    cls : type
        The washout; ``cls(dt, params, platform=platform)`` builds it, ``params`` an
        instance of ``params``.
    params : type of pydantic.BaseModel
        Its parameter model (the ``washout.params`` section of a run file).
    parameter_sets : mapping of str -> mapping
        Named base sets a run file's ``params`` is merged over (may be empty).
    default_set : str or None
        The set used when a run file names none.
    batch : type or None
        Its batch form: ``batch(washouts)`` steps B cases, each reset at its trim, as
        arrays (``step(f, w, feedback) -> poses (B, 6)``, ``frame_signals``, ``park``,
        ``signals``); defined beside the washout, in its own family of modules.
    per_case : str
        Without a batch form: why its cases run one by one (given exactly when ``batch``
        is None).
    """

    cls: type
    params: type[BaseModel]
    parameter_sets: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    default_set: str | None = None
    batch: type | None = None
    per_case: str = ""

    def __post_init__(self):
        if (self.batch is None) == (not self.per_case):
            raise TypeError(f"WashoutEntry({self.cls.__name__}): give a batch form or, "
                            f"without one, per_case (why its cases run one by one); found "
                            f"batch={self.batch!r}, per_case={self.per_case!r}")


WASHOUTS: dict[str, WashoutEntry] = {
    "classical": WashoutEntry(ClassicalWashout, ClassicalParams, PARAMETER_SETS,
                              DEFAULT_PARAMETER_SET, batch=ClassicalBatch),
    "optimal": WashoutEntry(OptimalWashout, OptimalParams, batch=OptimalBatch),
    "adaptive": WashoutEntry(AdaptiveWashout, AdaptiveParams, batch=AdaptiveBatch),
    "mpc": WashoutEntry(MPCWashout, MPCParams, per_case=(
        "each case solves its own nonlinear program every frame (its active set, warm "
        "start, iteration budget and fallbacks are the case's): no common array form")),
}
"""Every washout a run config can name, by ``washout.type``."""


def washout_params(kind: str, params=None, parameter_set: str | None = None, *,
                   file=None, prefix: str = "washout") -> BaseModel:
    """The validated parameter model of washout ``kind``: ``params`` merged over the named
    set (or the type's default set, or, for a type without sets, its defaults).  Errors name
    ``file`` and the key path under ``prefix``."""
    if kind not in WASHOUTS:
        raise ConfigError(f"found {kind!r}; expected one of {', '.join(WASHOUTS)}", file=file,
                          key=f"{prefix}.type", value=kind)
    entry = WASHOUTS[kind]
    if isinstance(params, entry.params):
        return params
    name = parameter_set or entry.default_set
    if name is not None and name not in entry.parameter_sets:
        allowed = ", ".join(entry.parameter_sets) or "none (this washout has no named sets)"
        raise ConfigError(f"found {name!r}; expected one of {allowed}", file=file,
                          key=f"{prefix}.parameter_set", value=name)
    params = {} if params is None else params
    if not isinstance(params, Mapping):
        raise ConfigError(f"expected a mapping of washout parameters, found {params!r}",
                          file=file, key=f"{prefix}.params", value=params)
    # without a named set, over the model's own defaults: a partial override of a nested
    # model keeps that model's other defaults (heave {d: 5} keeps heave's e, not the class's)
    base = entry.parameter_sets[name] if name is not None else _defaults(entry.params)
    return validate_model(entry.params, merged(base, params), file=file,
                          prefix=f"{prefix}.params")


def _defaults(model: type[BaseModel]) -> dict:
    """Every key of ``model`` at its default, nested models included, as a mapping."""
    return model().model_dump(mode="python")


def build_washout(kind: str, dt: float, params: BaseModel, platform):
    """Washout ``kind`` at frame time ``dt`` (s) with validated ``params`` on ``platform``."""
    return WASHOUTS[kind].cls(dt, params, platform=platform)


def _entry(kind: type) -> tuple[str, WashoutEntry] | None:
    return next(((name, e) for name, e in WASHOUTS.items() if e.cls is kind), None)


def batch_reason(washouts) -> str | None:
    """Why these washouts cannot step as one batch (None: they can): mixed types, a type
    whose entry has no batch form (its ``per_case`` reason), or different frame times."""
    kinds = {type(w) for w in washouts}
    if len(kinds) != 1:
        return f"mixed washout types {sorted(k.__name__ for k in kinds)}"
    kind = kinds.pop()
    found = _entry(kind)
    if found is None:
        return f"{kind.__name__} is not in the washout registry"
    name, entry = found
    if entry.batch is None:
        return f"the {name} washout runs per case: {entry.per_case}"
    if len({round(w.dt, 15) for w in washouts}) != 1:
        return "different frame times"
    return None


def batch_washouts(washouts):
    """The batch form of ``washouts`` (each reset at its trim), or None if they have none."""
    if batch_reason(washouts) is not None:
        return None
    return _entry(type(washouts[0]))[1].batch(washouts)
