"""Named signals: time histories addressed by name, with one way to save and load them.

The data part of the one result type (``docs/architecture.md``): a time vector ``t`` (N,)
and signals ``name -> (N, k)`` arrays, each with its column labels (``signal_columns``:
name -> k suffixes).  On disk it is one CSV (``timeseries.csv``): a column ``t``, then per
signal the columns ``name_suffix`` (``cmd_z``; lengths ``cmd_L1``, the ``_L`` signals'
suffix without its letter), in ``signal_columns`` order, ``%.9g``.  :meth:`to_csv` writes
it, :meth:`from_csv` reads it back (the values to 9 significant digits).  Like
python-control's ``TimeResponseData``, a signal is read by name (``r["cmd"]``, (N, 6)) or
one column by its label (``r["cmd_z"]``, (N,)).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import ConfigError
from .files import write_table_atomic

__all__ = ["NamedSignals"]


@dataclass
class NamedSignals:
    """Time histories by name (module docstring).

    Attributes
    ----------
    t : ndarray (N,)
        Time, s.
    signals : dict of str -> ndarray (N, k)
        The signals, by name.
    signal_columns : dict of str -> tuple of str
        Signal name -> its column suffixes, in the order of the CSV.
    """

    t: np.ndarray
    signals: dict
    signal_columns: dict = field(default_factory=dict)

    @staticmethod
    def _column(sig: str, suffix: str) -> str:
        return f"{sig}{suffix[1:]}" if sig.endswith("_L") else f"{sig}_{suffix}"

    def __getitem__(self, name) -> np.ndarray:
        """A column by CSV name (``"cmd_z"``, ``"meas_L3"``) or a signal by name (``"cmd"``)."""
        if name in self.signals:
            return self.signals[name]
        for sig, cols in self.signal_columns.items():
            for j, c in enumerate(cols):
                if sig in self.signals and name == self._column(sig, c):
                    return self.signals[sig][:, j]
        raise KeyError(f"no signal or column {name!r}; signals: {', '.join(self.signals)}")

    def columns(self) -> list:
        """CSV column names in order."""
        cols = ["t"]
        for sig, suffixes in self.signal_columns.items():
            if sig in self.signals:
                cols += [self._column(sig, c) for c in suffixes]
        return cols

    def to_csv(self, path):
        """Write the CSV of the module docstring to ``path`` (atomically)."""
        table = np.column_stack([self.t] + [self.signals[s] for s in self.signal_columns
                                            if s in self.signals])
        write_table_atomic(path, self.columns(), table)

    @classmethod
    def from_csv(cls, path, signal_columns: dict) -> "NamedSignals":
        """Read a CSV written by :meth:`to_csv`.  ``signal_columns`` names the signals to
        expect (name -> suffixes); the file's other columns are grouped by the name before
        their last ``_`` (``tilt_rate_theta`` -> ``tilt_rate``).  Raises ConfigError naming
        the file for a file without a ``t`` column, with a non-numeric value or with rows
        shorter or longer than the header."""
        path = Path(path)
        with path.open(newline="") as fh:
            header = next(csv.reader(fh), [])
        if not header or header[0] != "t":
            raise ConfigError(f"expected a CSV whose first column is t, found {header[:3]}",
                              file=path)
        try:
            table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        except ValueError as exc:
            raise ConfigError(f"expected numbers in every column ({exc})", file=path) from None
        if table.shape[1] != len(header):
            raise ConfigError(f"expected one value per column name, found {table.shape[1]} "
                              f"values under {len(header)} names", file=path)
        index = {name: j for j, name in enumerate(header)}
        labels, used = {}, {"t"}
        for sig, suffixes in signal_columns.items():
            names = [cls._column(sig, s) for s in suffixes]
            if all(n in index for n in names):
                labels[sig] = tuple(suffixes)
                used.update(names)
        for name in header:                     # the rest, grouped by their prefix
            if name not in used:
                sig, _, suffix = name.rpartition("_")
                labels[sig or name] = labels.get(sig or name, ()) + (suffix,)
        signals = {sig: table[:, [index[cls._column(sig, s)] for s in suf]]
                   for sig, suf in labels.items()}
        return cls(table[:, 0].copy(), signals, labels)
