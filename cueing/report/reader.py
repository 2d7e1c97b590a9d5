"""Reading a run folder for the report: ``summary.json``, ``timeseries.csv``,
``config.yaml`` and ``interventions.csv`` as :func:`cueing.runs.runner.run_to_dir` writes
them (``docs/runs.md``).  The report is a reader of files: it never re-runs anything.

A folder that is not a run's, a partial one (a run stopped before its folder was renamed
into place, ``cueing/runs/folder.py``; or one whose ``summary.json`` says ``interrupted``
or ``failed``) or one written by an older cueing (columns or keys missing) raises
:class:`ReportError`, naming the folder and what is missing.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import ConfigError, CueingError
from ..runs.result import RunResult
from ..yamlio import load_yaml

__all__ = ["ReportError", "RunData", "read_run", "read_json", "REQUIRED_COLUMNS"]

_PARTIAL = re.compile(r"^\..+\.(partial|old)-\d+-[0-9a-f]+$")

#: The CSV columns every report figure needs (sim_*: runs of at least three frames).
REQUIRED_COLUMNS = tuple(["t"] + [f"{s}_{a}" for s in ("ac", "sim")
                                  for a in ("fx", "fy", "fz", "p", "q", "r")]
                         + [f"{s}_{a}" for s in ("req", "cmd", "act")
                            for a in ("x", "y", "z", "psi", "theta", "phi")]
                         + [f"{s}{i}" for s in ("cmd_L", "act_L") for i in range(1, 7)])
_SUMMARY_KEYS = ("status", "frames", "metrics", "servo", "limiter")


class ReportError(CueingError):
    """A folder the report cannot read: the message names it and what is missing."""


@dataclass
class RunData:
    """One complete run folder, read.

    Attributes
    ----------
    path : Path
    name : str
        The run's name (``config.yaml``'s ``name``, else the folder's).
    t : ndarray (N,)
        Time, s.
    signals : cueing.runs.RunResult
        ``timeseries.csv`` as the run's named signals (:meth:`RunResult.from_csv`, the one
        way a run's signals are loaded): a signal by name (``signals["cmd"]``, (N, 6)) or
        a column by its CSV name (``signals["cmd_L3"]``, ``signals["sim_fx"]``, (N,)).
    summary : dict
        ``summary.json``.
    config : dict
        ``config.yaml`` (the resolved config), and ``config_text`` its text.
    interventions : list of dict
        ``interventions.csv`` rows (t, actuator, kind, requested, limited); empty if none.
    """

    path: Path
    name: str
    t: np.ndarray
    signals: RunResult
    summary: dict
    config: dict
    config_text: str = ""
    interventions: list = field(default_factory=list)

    @property
    def dt(self) -> float:
        """Frame period, s (``config.yaml``'s ``dt``, else the CSV's median step)."""
        dt = self.config.get("dt")
        return float(dt) if dt else float(np.median(np.diff(self.t)))


def read_json(path: Path, folder: Path, expect=dict):
    """``path`` parsed (a ``dict``, or what ``expect`` says), or a :class:`ReportError`
    naming ``folder`` and the file."""
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise ReportError(f"{folder}: {path.name} cannot be read ({exc})") from None
    if not isinstance(data, expect):
        raise ReportError(f"{folder}: {path.name} holds a JSON {type(data).__name__}; "
                          f"expected {'an object' if expect is dict else 'a list'}")
    return data


def _check_folder(path: Path) -> None:
    if not path.is_dir():
        raise ReportError(f"{path}: not a folder; expected a run folder (summary.json, "
                          "timeseries.csv, config.yaml) or a comparison, sweep, tune or omct "
                          "folder")
    if _PARTIAL.match(path.name):
        raise ReportError(f"{path}: a partial run folder (the run was stopped or is still "
                          "writing; cueing renames its folder into place when complete)")
    missing = [f for f in ("summary.json", "timeseries.csv", "config.yaml")
               if not (path / f).is_file()]
    if len(missing) == 3 and (path / "tasks").is_dir():
        raise ReportError(f"{path}: a sweep that has not finished: tasks/ but no results.csv "
                          "(cueing sweep again finishes it, keeping the tasks done)")
    if missing:
        found = sorted(p.name for p in path.iterdir())
        shown = ", ".join(found[:8]) + (", ..." if len(found) > 8 else "")
        what = ("not a run folder" if len(missing) == 3 else "not a complete run folder")
        raise ReportError(f"{path}: {what}: missing {', '.join(missing)} (found: "
                          f"{shown or 'nothing'}); expected a folder written by cueing run, "
                          "compare, sweep, tune or omct")


def _check_summary(path: Path, summary: dict) -> None:
    absent = [k for k in _SUMMARY_KEYS if k not in summary]
    if absent:
        raise ReportError(f"{path}: summary.json has no {', '.join(absent)}; written by an "
                          "older cueing? (run it again to report it)")
    status = summary["status"]
    if status == "interrupted":
        raise ReportError(f"{path}: the run was interrupted ({summary.get('interrupted_by')}) "
                          f"at frame {summary.get('frames')} of {summary.get('frames_planned')}"
                          " (summary.json status 'interrupted'); the report needs a complete "
                          "run")
    if status != "complete":
        raise ReportError(f"{path}: summary.json status {status!r} ({summary.get('error')}); "
                          "the report needs a complete run")


def _read_signals(path: Path, folder: Path) -> RunResult:
    try:
        signals = RunResult.from_csv(path)
    except (OSError, ConfigError) as exc:
        raise ReportError(f"{folder}: {path.name} cannot be read as numbers ({exc})") from None
    if signals.t.size < 3:
        raise ReportError(f"{folder}: {path.name} has {signals.t.size} rows; expected at "
                          "least 3")
    return signals


def _read_interventions(path: Path, folder: Path) -> list:
    if not path.is_file():
        return []
    rows = []
    for k, line in enumerate(path.read_text().splitlines()[1:], start=2):
        cells = line.split(",")
        try:
            rows.append({"t": float(cells[0]), "actuator": int(cells[1]), "kind": cells[2],
                         "requested": float(cells[3]), "limited": float(cells[4])})
        except (IndexError, ValueError):
            raise ReportError(f"{folder}: interventions.csv line {k}: {line[:80]!r}; expected "
                              "t,actuator,kind,requested,limited") from None
    return rows


def read_run(path) -> RunData:
    """The run folder ``path`` read and checked (see the module)."""
    path = Path(path)
    _check_folder(path)
    summary = read_json(path / "summary.json", path)
    _check_summary(path, summary)
    text = (path / "config.yaml").read_text()
    try:
        config = load_yaml(path / "config.yaml") or {}
    except CueingError as exc:
        raise ReportError(f"{path}: config.yaml cannot be read ({exc})") from None
    signals = _read_signals(path / "timeseries.csv", path)
    present = set(signals.columns())
    missing = [c for c in REQUIRED_COLUMNS if c not in present]
    if missing:
        raise ReportError(f"{path}: timeseries.csv lacks the columns {', '.join(missing[:8])}"
                          f"{', ...' if len(missing) > 8 else ''}; written by an older cueing? "
                          "(run it again to report it)")
    name = str(config.get("name") or path.name) if isinstance(config, dict) else path.name
    return RunData(path, name, signals.t, signals, summary,
                   config if isinstance(config, dict) else {}, text,
                   _read_interventions(path / "interventions.csv", path))
