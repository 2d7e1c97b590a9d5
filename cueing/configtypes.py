"""Typed-config building blocks (pydantic v2): numbers with ranges, strict booleans and
whole numbers, choices, fixed-shape arrays, and the translation of a pydantic
``ValidationError`` into a :class:`~cueing.errors.ConfigError`.

Every range is written once, in the field's type, and checked there; the JSON Schema of a
model carries the same range (``minimum``, ``maximum``, ``enum``).  Messages follow the
project's form ``file: key.path: found VALUE; expected WHAT``, with values abbreviated so
a message stays short whatever the input.
"""

from __future__ import annotations

import math
import re
import reprlib
from typing import Annotated, Any

import numpy as np
from pydantic import (BaseModel, BeforeValidator, ConfigDict, Field, ValidationError,
                      model_validator)
from pydantic_core import PydanticCustomError

from .errors import ConfigError

__all__ = [
    "Model",
    "Number",
    "Whole",
    "Flag",
    "Choice",
    "Text",
    "Vector",
    "short",
    "merged",
    "config_error_from",
    "validate_model",
]

# C0 controls other than tab, newline and carriage return; DEL; C1 controls; surrogates.
_BAD_TEXT = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\x7f-\x9f\ud800-\udfff]")

# The numbers YAML 1.1 (PyYAML) reads as strings: an exponent with no dot, as in 1e-4.
_EXPONENT = re.compile(r"^[-+]?\d+[eE][-+]?\d+$")

_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxdict, _REPR.maxlist, _REPR.maxtuple = 3, 6, 8, 8
_REPR.maxstring, _REPR.maxother, _REPR.maxlong = 60, 60, 40


def short(value) -> str:
    """``repr(value)`` bounded in size and depth (a config value can be anything)."""
    try:
        return _REPR.repr(value)
    except Exception:                       # noqa: BLE001 - a repr must never fail here
        return f"<{type(value).__name__}>"


def _fail(kind: str, message: str, value) -> PydanticCustomError:
    return PydanticCustomError(kind, message, {"found": short(value)})


def _as_float(value) -> float:
    """A finite float from a YAML scalar, or a ``number`` error."""
    if isinstance(value, str) and _EXPONENT.match(value.strip()):
        value = float(value)                # YAML 1.1 reads 1e-4 (no dot) as a string
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise _fail("number", "expected a finite number, found {found}", value)
    try:
        out = float(value)
    except OverflowError:
        raise _fail("number", "expected a finite number, found an integer too large for a "
                    "float ({found})", value) from None
    if not math.isfinite(out):
        raise _fail("number", "expected a finite number, found {found}", value)
    return out


def _range_text(lo, hi, lo_open, hi_open) -> str:
    if hi is None:
        return f"a value {'>' if lo_open else '>='} {lo!r}"
    if lo is None:
        return f"a value {'<' if hi_open else '<='} {hi!r}"
    return f"a value in {'(' if lo_open else '['}{lo!r}, {hi!r}{')' if hi_open else ']'}"


def Number(lo: float | None = None, hi: float | None = None, *, lo_open: bool = False,
           hi_open: bool = False, allow_inf: bool = False, optional: bool = False,
           description: str = ""):
    """A float field within ``lo``..``hi`` (open ends as asked); ``allow_inf`` admits +inf
    (``.inf`` in YAML: "no limit"), ``optional`` admits None (``null``)."""
    lo = None if lo is None else float(lo)
    hi = None if hi is None else float(hi)
    expected = _range_text(lo, hi, lo_open, hi_open)

    def check(value):
        if value is None and optional:
            return None
        if allow_inf and isinstance(value, float) and value == math.inf:
            return value
        out = _as_float(value)
        low = lo is not None and (out <= lo if lo_open else out < lo)
        high = hi is not None and (out >= hi if hi_open else out > hi)
        if low or high:
            raise PydanticCustomError("range", "found {found}; expected " + expected,
                                      {"found": short(value)})
        return out

    schema: dict[str, Any] = {"type": "number"}
    if lo is not None:
        schema["exclusiveMinimum" if lo_open else "minimum"] = lo
    if hi is not None and not allow_inf:
        schema["exclusiveMaximum" if hi_open else "maximum"] = hi
    if optional:
        schema = {"anyOf": [schema, {"type": "null"}]}
    return Annotated[float | None if optional else float, BeforeValidator(check),
                     Field(description=description, json_schema_extra=schema)]


def Whole(lo: int | None = None, hi: int | None = None, *, description: str = ""):
    """A whole-number field (no bool, no float) within ``lo``..``hi``."""
    if hi is None:
        expected = f"a whole number >= {lo}"
    else:
        expected = f"a whole number from {lo} to {hi}"

    def check(value):
        if (isinstance(value, bool) or not isinstance(value, (int, np.integer))
                or (lo is not None and value < lo) or (hi is not None and value > hi)):
            raise _fail("whole", "found {found}; expected " + expected, value)
        return int(value)

    schema: dict[str, Any] = {"type": "integer"}
    if lo is not None:
        schema["minimum"] = lo
    if hi is not None:
        schema["maximum"] = hi
    return Annotated[int, BeforeValidator(check),
                     Field(description=description, json_schema_extra=schema)]


def Text(max_length: int = 200, *, description: str = ""):
    """A string of 1 to ``max_length`` printable characters (no control characters, no
    lone surrogates: it must be writable to any file)."""

    def check(value):
        if not isinstance(value, str) or not 0 < len(value) <= max_length:
            raise _fail("text", f"expected text of 1 to {max_length} characters, "
                        "found {found}", value)
        bad = _BAD_TEXT.search(value)
        if bad:
            raise _fail("text", f"found {{found}}, with the character U+{ord(bad.group()):04X}"
                        "; expected printable text", value)
        return value

    return Annotated[str, BeforeValidator(check),
                     Field(description=description,
                           json_schema_extra={"type": "string", "minLength": 1,
                                              "maxLength": max_length})]


def _flag(value):
    if not isinstance(value, bool):
        raise _fail("flag", "expected true or false, found {found}", value)
    return value


Flag = Annotated[bool, BeforeValidator(_flag)]
"""A strict boolean: ``true`` or ``false``, never 1 or "yes"."""


def Choice(*allowed: str, description: str = ""):
    """One of the strings ``allowed`` (a JSON Schema ``enum``)."""
    text = ", ".join(map(str, allowed))

    def check(value):
        if not isinstance(value, str) or value not in allowed:
            raise _fail("choice", "found {found}; expected one of " + text, value)
        return value

    return Annotated[str, BeforeValidator(check),
                     Field(description=description,
                           json_schema_extra={"type": "string", "enum": list(allowed)})]


def Vector(*shape: int, description: str = ""):
    """A finite float array of exactly ``shape``, stored as nested lists."""
    shape = tuple(shape)

    def check(value):
        if isinstance(value, (str, bytes, dict)) or isinstance(value, bool):
            raise _fail("array", f"expected numbers of shape {shape}, found {{found}}", value)
        try:
            arr = np.array(value, dtype=float)
        except (TypeError, ValueError, OverflowError):
            raise _fail("array", f"expected finite numbers of shape {shape}, found {{found}}",
                        value) from None
        if arr.shape != shape:
            raise PydanticCustomError(
                "array", f"expected shape {shape}, found shape {arr.shape}: {{found}}",
                {"found": short(value)})
        if not np.all(np.isfinite(arr)):
            raise _fail("array", "expected finite numbers, found {found}", value)
        return arr.tolist()

    item: dict[str, Any] = {"type": "number"}
    for n in reversed(shape):
        item = {"type": "array", "items": item, "minItems": n, "maxItems": n}
    return Annotated[list, BeforeValidator(check),
                     Field(description=description, json_schema_extra=item)]


class Model(BaseModel):
    """Base of every typed config: unknown keys rejected by name, immutable, and a
    non-mapping section rejected with what was found."""

    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True)

    @model_validator(mode="before")
    @classmethod
    def _known_keys(cls, data):
        if isinstance(data, BaseModel):
            return data
        if not isinstance(data, dict):
            raise _fail("mapping", "expected a mapping, found {found}", data)
        allowed = list(cls.model_fields)
        for key in data:
            if key not in allowed:
                raise PydanticCustomError(
                    "unknown_key", "unknown key {key}; allowed keys: {allowed}",
                    {"key": short(key), "allowed": ", ".join(sorted(allowed)),
                     "at": key if isinstance(key, str) else short(key)})
        return data


def merged(base, override) -> dict:
    """``override`` over ``base``, mapping by mapping (a config gives any subset of a set)."""
    out = dict(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merged(out[key], value)
        else:
            out[key] = value
    return out


def _key_path(loc, prefix: str) -> str:
    parts = [prefix] if prefix else []
    for p in loc:
        if isinstance(p, int):
            parts.append(str(p))
        elif p not in ("function-after", "function-before", "function-plain"):
            parts.append(str(p))
    return ".".join(p for p in parts if p)


_BOUNDS = {"greater_than": ">", "greater_than_equal": ">=", "less_than": "<",
           "less_than_equal": "<="}


def _pydantic_message(kind: str, ctx: dict, msg: str, value) -> str:
    """pydantic's own error types (models written with plain ``Field`` constraints) in the
    project's ``found X; expected Y`` form."""
    found = short(value)
    if kind in _BOUNDS:
        bound = next(iter(ctx.values()), "?")
        return f"found {found}; expected a value {_BOUNDS[kind]} {bound}"
    if kind in ("float_type", "float_parsing", "finite_number", "int_type", "int_parsing"):
        return f"expected a finite number, found {found}"
    if kind in ("bool_type", "bool_parsing"):
        return f"expected true or false, found {found}"
    if kind == "literal_error":
        return f"found {found}; expected one of {ctx.get('expected', '?')}"
    if kind in ("dict_type", "model_type", "model_attributes_type"):
        return f"expected a mapping, found {found}"
    if kind == "string_type":
        return f"expected a string, found {found}"
    if kind == "value_error":
        return msg.removeprefix("Value error, ")
    return f"{msg}; found {found}"


def _allowed_at(model, loc) -> str:
    """The keys a pydantic ``model`` allows at the mapping ``loc`` (a key path below it),
    sorted and joined ('' where the path leaves the nested models)."""
    for key in loc:
        field = getattr(model, "model_fields", {}).get(key) if isinstance(key, str) else None
        model = getattr(field, "annotation", None)
    fields = getattr(model, "model_fields", None) if isinstance(model, type) else None
    return ", ".join(sorted(fields)) if fields else ""


def config_error_from(exc: ValidationError, *, file=None, prefix: str = "",
                      model=None) -> ConfigError:
    """The first error of a pydantic ``ValidationError`` as a :class:`ConfigError` naming the
    file, the key path, the value found and what is allowed (for an unknown key of a nested
    pydantic ``model``, its allowed keys)."""
    err = exc.errors(include_url=False)[0]
    loc = tuple(p for p in err["loc"] if not (isinstance(p, str) and p.startswith("function")))
    kind, ctx = err["type"], err.get("ctx") or {}
    value = err.get("input")
    if len(loc) >= 2 and loc[-1] == "[key]":        # a mapping key that is not text
        value, loc = loc[-2], loc[:-2]
        message = (f"found the key {short(value)} ({type(value).__name__}); expected a key "
                   "name (text)")
    elif kind == "unknown_key":
        loc = loc + (ctx["at"],)
        value = ctx["at"]
        message = err["msg"]
    elif kind == "missing":
        message, value = "missing required key", None
    elif kind == "extra_forbidden" and loc:
        allowed = _allowed_at(model, loc[:-1])
        message = f"unknown key {short(loc[-1])}" + (f"; allowed keys: {allowed}"
                                                      if allowed else "")
    elif kind in ("number", "range", "whole", "flag", "choice", "array", "mapping", "text") \
            or kind.startswith("cueing_"):
        message = err["msg"]
    else:
        message = _pydantic_message(kind, ctx, err["msg"], value)
    return ConfigError(message, file=file, key=_key_path(loc, prefix) or None, value=value)


def validate_model(model: type[BaseModel], data, *, file=None, prefix: str = ""):
    """``model.model_validate(data)``, with any failure as a :class:`ConfigError`."""
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise config_error_from(exc, file=file, prefix=prefix, model=model) from None
    except RecursionError:
        raise ConfigError("nested too deeply to read", file=file, key=prefix or None) from None
