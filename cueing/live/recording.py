"""A live session's folder: what ``cueing run`` writes, plus the live figures, every
datagram sent, and the recorded cues with a config that replays them (``docs/live.md``).

Files (in ``out/<name>/`` unless told otherwise):

* ``timeseries.csv``, ``summary.json``, ``config.yaml``, plots, ``interventions.csv``:
  as for ``cueing run``, over the loop frames of the first engagement, plus the columns ``rx_*`` (the cues as
  received, held) and ``live_weight``, ``live_status``, ``live_age``, ``live_latency``;
  ``summary.json`` has a ``live`` section (:meth:`LiveSession.stats`);
* ``sent.csv``: every datagram sent to the rig (time, phase, status, L1..L6);
* ``events.jsonl``: every transition of the operator's state machine, one JSON object a
  line: session time ``t`` (s), ``from``, ``to``, ``by`` (operator, safety, session),
  ``reason``;
* ``recorded_cues.csv``: the cues fed to the washout, every frame, to 17 digits;
* ``replay.yaml``: a run config of them (``aircraft: replay``); ``cueing run`` of it
  gives the commanded lengths of the session.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import yaml

from ..constants import CUE_AXES, LEG_NAMES
from ..files import write_atomic, write_table_atomic
from ..motion import LoopRecord
from ..runs.build import resolved_config
from ..runs.plots import save_run_plots
from ..runs.result import build_result
from ..runs.runner import default_out_dir
from .rig_protocol import PHASES

__all__ = ["live_result", "write_live_dir", "replay_config", "RECORDED_CUES", "REPLAY"]

RECORDED_CUES = "recorded_cues.csv"
EVENTS = "events.jsonl"
REPLAY = "replay.yaml"
_LIVE_COLUMNS = ("weight", "status", "age", "latency")


def _loop_record(session) -> LoopRecord:
    rec, loop = session.record, session.loop
    t = np.asarray(rec.t, dtype=float)
    out = LoopRecord.allocate(t, loop.washout.signals)
    if t.size:
        out.table[:] = np.asarray(rec.rows)
        out.frame_ns[:] = rec.frame_ns
    out.completed = t.size
    return out


def live_result(session):
    """The :class:`~cueing.runs.RunResult` of a session's engaged frames, with the
    received cues and the live columns as extra signals."""
    rec, cfg = session.record, session.cfg
    record = _loop_record(session)
    fed = np.asarray(rec.fed, dtype=float).reshape(-1, 6)
    result = build_result(session.platform, record.t, fed[:, :3], fed[:, 3:], record,
                          dt=cfg.dt, r_pilot=cfg.pilot.offset, limiter=session.loop.limiter,
                          error=rec.error)
    result.signals["rx"] = np.asarray(rec.rx, dtype=float).reshape(-1, 6)
    result.signal_columns["rx"] = CUE_AXES
    result.signals["live"] = np.column_stack(
        [np.asarray(getattr(rec, c), dtype=float) for c in _LIVE_COLUMNS]).reshape(-1, 4)
    result.signal_columns["live"] = _LIVE_COLUMNS
    return result


def replay_config(cfg, platform, cues_file: str = RECORDED_CUES) -> dict:
    """The resolved run config with the recorded cues as its aircraft, no live section and
    no washout key that acts only in real time (an offline run refuses them)."""
    data = resolved_config(cfg, platform)
    data.pop("live", None)
    for key in getattr(type(cfg.washout_params), "REALTIME_ONLY", {}):
        data["washout"]["params"].pop(key, None)     # offline: no clock (check_offline)
    data["name"] = f"{cfg.name}_replay"
    data["duration"] = None
    data["aircraft"] = {"replay": {"path": cues_file}}
    data["output"] = {"dir": "replay", "plots": bool(cfg.output.plots)}
    return data


def _write_sent(path: Path, sent):
    table = np.asarray(sent, dtype=float).reshape(-1, 8)
    phase = (table[:, 1].astype(int) & 0xF).astype(float)
    write_table_atomic(path, ("t", "phase", "status") + LEG_NAMES,
                       np.column_stack([table[:, :1], phase, table[:, 1:]]), fmt="%.17g")


def write_live_dir(session, out_dir=None):
    """Write a finished session's folder; returns ``(result, out_dir)``."""
    cfg = session.cfg
    out = Path(out_dir) if out_dir is not None else default_out_dir(cfg)
    out.mkdir(parents=True, exist_ok=True)
    result = live_result(session)
    resolved = resolved_config(cfg, session.platform)
    write_atomic(out / "config.yaml", yaml.safe_dump(resolved, sort_keys=False))
    result.to_csv(out / "timeseries.csv")
    if result.interventions:
        result.interventions_to_csv(out / "interventions.csv")
    fed = np.asarray(session.record.fed, dtype=float).reshape(-1, 6)
    write_table_atomic(out / RECORDED_CUES, ("t",) + CUE_AXES,
                       np.column_stack([result.t, fed]), fmt="%.17g")
    write_atomic(out / REPLAY, "# The cues of a cueing live session, replayed: cueing run "
                 f"{REPLAY}\n" + yaml.safe_dump(replay_config(cfg, session.platform),
                                                sort_keys=False))
    _write_sent(out / "sent.csv", session.record.sent)
    write_atomic(out / EVENTS, "".join(json.dumps(e) + "\n" for e in session.record.events))
    if cfg.output.plots and result.t.size >= 3:
        save_run_plots(result, session.platform, cfg.dt, out, cfg.name)
    summary = result.summary()
    summary["live"] = session.stats()
    summary["live"]["phases"] = list(PHASES)
    write_atomic(out / "summary.json", json.dumps(summary, indent=2, allow_nan=False) + "\n")
    return result, out
