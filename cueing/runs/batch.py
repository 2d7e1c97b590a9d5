"""Many run configs at once: ``simulate_many(configs) -> [CaseOutcome]``.

Each config is prepared by the per-run code (:func:`~cueing.runs.simulate.prepare`: the
platform, the cues, every block, with the same errors); configs whose loops share one
structure and one number of frames then run as one :class:`~cueing.motion.batch.BatchLoop`
(one frame of all of them as arrays), the others one by one (a *fallback*, with the reason
recorded).  Every case gives the :class:`~cueing.runs.result.RunResult` its own
:func:`~cueing.runs.simulate.simulate` would (to rounding), or the error that stopped it;
one failing case never stops the others.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import CueingError
from ..motion.batch import BatchLoop, batch_reason
from .result import build_result
from .simulate import prepare, run_prepared

__all__ = ["CaseOutcome", "simulate_many"]


@dataclass
class CaseOutcome:
    """One config of :func:`simulate_many`.

    Attributes
    ----------
    result : RunResult or None
        None when the case failed before its first frame (``error`` says why).
    error : str or None
        Why the case failed (also in ``result.error`` for a run that stopped part-way).
    batched : bool
        Whether it ran in a batch.
    fallback : str
        Why it ran alone ('' when batched, or when it was alone in its group).
    washout_fallbacks : int or None
        The washout's own count of frames it fell back on a simpler law (a washout that
        has one declares ``fallbacks``); None for washouts without.
    """

    result: object = None
    error: str | None = None
    batched: bool = False
    fallback: str = ""
    washout_fallbacks: int | None = None


def _washout_fallbacks(loop):
    value = getattr(loop.washout, "fallbacks", None)
    if value is None:
        return None
    return int(value) if isinstance(value, (int, float)) else len(value)


def _error_text(exc) -> str:
    return f"{type(exc).__name__}: {exc}"


def _prepare_all(configs, outcomes):
    prepared = {}
    for i, cfg in enumerate(configs):
        try:
            prepared[i] = prepare(cfg)
        except (CueingError, ValueError, ArithmeticError) as exc:
            outcomes[i] = CaseOutcome(error=_error_text(exc))
    return prepared


def _groups(prepared, max_batch):
    """Indices grouped by (frame time, frames, batch structure), in order, at most
    ``max_batch`` per group."""
    groups: dict = {}
    for i, (cfg, platform, cues, loop, _) in prepared.items():
        key = (batch_reason([loop]), round(cfg.dt, 12), len(cues[0]),
               type(loop.washout).__name__, loop.servo is None, loop.feedback)
        groups.setdefault(key, []).append(i)
    out = []
    for members in groups.values():
        out += [members[j:j + max_batch] for j in range(0, len(members), max_batch)]
    return out


def _result(prep, record):
    cfg, platform, (t, f, w), loop, warnings = prep
    error = None
    if record.error is not None:
        exc = record.error
        error = (f"{type(exc).__name__} at t = {t[min(record.completed, t.size - 1)]:.4f} s: "
                 f"{exc}")
    return build_result(platform, t, f, w, record, dt=cfg.dt, r_pilot=cfg.pilot.offset,
                        limiter=loop.limiter, warnings=warnings, error=error,
                        servo_rate=loop.servo_rate)


def _run_alone(prep, reason):
    try:
        res = run_prepared(*prep)
    except (CueingError, ValueError, ArithmeticError) as exc:
        return CaseOutcome(error=_error_text(exc), fallback=reason)
    return CaseOutcome(result=res, error=res.error, fallback=reason,
                       washout_fallbacks=_washout_fallbacks(prep[3]))


def _run_group(members, prepared, outcomes):
    """One group: started case by case (a failing start drops that case), then batched."""
    loops, started = [], []
    for i in members:
        cfg, platform, (t, f, w), loop, _ = prepared[i]
        try:
            loop._start(f[0], w[0])
        except (CueingError, ValueError, ArithmeticError) as exc:
            outcomes[i] = CaseOutcome(error=_error_text(exc), batched=True)
            continue
        loops.append(loop)
        started.append(i)
    if not started:
        return
    t = prepared[started[0]][2][0]
    F = np.stack([prepared[i][2][1] for i in started])
    W = np.stack([prepared[i][2][2] for i in started])
    records = BatchLoop(loops).run(t, F, W)
    for i, rec in zip(started, records):
        res = _result(prepared[i], rec)
        outcomes[i] = CaseOutcome(result=res, error=res.error, batched=True,
                                  washout_fallbacks=_washout_fallbacks(prepared[i][3]))


def simulate_many(configs, *, batch: bool = True, max_batch: int = 256):
    """Simulate run configs (RunConfig, mappings or paths), batched where they allow it.

    Parameters
    ----------
    configs : sequence
        Anything :func:`~cueing.runs.simulate.simulate` takes.
    batch : bool
        False runs every case alone (the serial reference).
    max_batch : int
        Largest number of cases stepped together (memory: about 300 B per case-frame).

    Returns
    -------
    list of CaseOutcome
        In the order of ``configs``.
    """
    configs = list(configs)
    outcomes: list = [None] * len(configs)
    prepared = _prepare_all(configs, outcomes)
    for members in _groups(prepared, max_batch if batch else 1):
        loops = [prepared[i][3] for i in members]
        reason = "batching off" if not batch else (
            batch_reason(loops) if len(members) > 1 else "")
        if len(members) == 1 or reason:
            for i in members:
                outcomes[i] = _run_alone(prepared[i], reason or "")
        else:
            _run_group(members, prepared, outcomes)
    return outcomes
