"""The results table of many runs: one row per run, as CSV (``results.csv`` of a sweep,
``ensemble.csv`` of the report).

Columns, in this order:

* ``key`` -- the run's key (:attr:`hexapod_cosim.runner.RunSpec.key`, a hash of everything the run
  is made of); a table holds each key once;
* the labels that say what the run is: for a sweep ``scenario``, ``point`` (index of the grid
  point or random draw), ``scheme`` (coupling, :data:`hexapod_cosim.ensemble.SCHEMES`),
  ``replicate``, ``perturbation [rad]`` (the initial-yaw offset of the replicate,
  :func:`hexapod_cosim.ensemble.perturbation`) and every varied parameter by its name
  (``plant.contact.friction``, in the FMU's unit); for the report ``run`` instead of ``point``;
* ``status`` (:data:`STATUSES`), ``message`` (why a run failed or fell; empty when ok),
  ``wall_time [s]``, ``simulated [s]``, ``worker`` (the Dask worker, or host:pid);
* every metric of the report (:func:`hexapod_cosim.metrics.summary`, t >= 5 s), e.g.
  ``x.max_abs_error [m]``, ``yaw.rms_error [rad]``, ``foot.max_slip_speed [m/s]``;
* for every claim of :mod:`hexapod_cosim.claims` on the scenario alone: ``claim.<key>`` (``met``,
  ``not met`` or ``not evaluated: why``), ``claim.<key>.value`` (the compared quantity) and
  ``claim.<key>.measured`` (the measurement in words, as metrics.md gives it).

Numbers are written with Python's shortest round-trip ``repr`` (a value read back is the same
double), missing values as empty cells. The file is appended to as runs finish, so an interrupted
sweep keeps what it did; :class:`ResultsTable` reads it back for resuming.
"""

from __future__ import annotations

import csv
import math
import os
import sys
import warnings
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from . import metrics as m
from .errors import ConfigError

#: what a row's status says: ok; the robot fell (metrics and claims are still measured); a
#: non-finite output; an FMU call failed; bad input (e.g. a parameter outside its range); the
#: metrics could not be computed; the run killed every worker it was given
STATUSES = ("ok", "fell", "non-finite", "fmu-error", "bad-input", "error", "crashed")
#: the columns every row has after its labels
BASE = ("status", "message", "wall_time [s]", "simulated [s]", "worker")
#: ours: a run "fell" when the body tilts more than this (|roll| or |pitch|, rad) ...
FALL_TILT = 0.5
#: ... or its height drops this far (m) below the controller's height reference
FALL_DROP = 0.1


def metric_columns() -> list[str]:
    """The metric columns, ``"<name> [<unit>]"``."""
    return [f"{name} [{unit}]" for name, unit in m.summary_names()]


def claim_keys(scenario: str) -> list[str]:
    """Keys of the claims that need the run ``scenario`` alone (none for a scenario the claims do
    not name)."""
    from .claims import CLAIMS

    return [c.key for c in CLAIMS if c.runs == (scenario,)]


def claim_columns(keys: Iterable[str]) -> list[str]:
    """``claim.<key>`` (the verdict), ``claim.<key>.value`` (the compared quantity) and
    ``claim.<key>.measured`` (the measurement as text) of every claim key."""
    out = []
    for key in keys:
        out += [f"claim.{key}", f"claim.{key}.value", f"claim.{key}.measured"]
    return out


def known_verdicts(row: Mapping[str, Any] | None) -> dict[str, Any]:
    """claim key -> :class:`~hexapod_cosim.claims.Verdict` of the claims measured in a row of
    :func:`hexapod_cosim.runner.execute` (values as computed, not as text)."""
    from .claims import CLAIMS, Verdict

    out = {}
    for claim in CLAIMS if row else ():
        status = row.get(f"claim.{claim.key}")
        if isinstance(status, str) and status:
            value = row.get(f"claim.{claim.key}.value")
            out[claim.key] = Verdict(claim, row.get(f"claim.{claim.key}.measured") or "-", status, value)
    return out


def columns(labels: Sequence[str], claims: Sequence[str]) -> list[str]:
    """The header of a table with these label columns and claim keys."""
    return ["key", *labels, *BASE, *metric_columns(), *claim_columns(claims)]


def fall(data: np.ndarray) -> str | None:
    """Why the robot fell (the first instant), or None: |roll| or |pitch| above :data:`FALL_TILT`,
    or the body :data:`FALL_DROP` below its height reference."""
    t = np.asarray(data["time"], dtype=float)
    tilt = np.maximum(np.abs(data["plant.body.roll"]), np.abs(data["plant.body.pitch"]))
    drop = m.reference(data, "height") - m.measured(data, "height")
    bad = (tilt > FALL_TILT) | (drop > FALL_DROP)
    if not bad.any():
        return None
    k = int(np.flatnonzero(bad)[0])
    if tilt[k] > FALL_TILT:
        return f"fell at t = {t[k]:.3f} s: body tilted {tilt[k]:.3f} rad (more than {FALL_TILT:g} rad)"
    return f"fell at t = {t[k]:.3f} s: body {drop[k]:.3f} m below its height reference (more than {FALL_DROP:g} m)"


def summarise(
    data: np.ndarray,
    scenario: str,
    claims: Sequence[str],
    bump_edges: tuple[float, float] | None = None,
    parameter: Callable[[str], Any] | None = None,
) -> dict[str, Any]:
    """The metric and claim cells of a completed run (plus ``status``/``message`` when it fell or
    its metrics cannot be computed); ``parameter``: "role.name" -> the run's value of it."""
    with warnings.catch_warnings():  # short or odd runs: a mean of no samples is nan, and says so
        warnings.simplefilter("ignore", RuntimeWarning)
        return _summarise(data, scenario, claims, bump_edges, parameter)


def _summarise(data, scenario, claims, bump_edges, parameter) -> dict[str, Any]:
    from . import claims as _claims

    out: dict[str, Any] = {}
    why = fall(data)
    if why is not None:
        out.update(status="fell", message=why)
    try:
        values = m.summary(data)
    except (KeyError, ValueError) as exc:
        out.update(status="error", message=f"metrics: {' '.join(str(exc).split())}")
        return out
    for name, unit in m.summary_names():
        out[f"{name} [{unit}]"] = values[name]
    if claims:
        wanted = set(claims)
        edges = None
        if bump_edges is not None and all(isinstance(v, (int, float)) for v in bump_edges):
            edges = (float(bump_edges[0]), float(bump_edges[1]))
        for verdict in _claims.evaluate({scenario: data}, bump_edges=edges, parameter=parameter):
            if verdict.claim.key in wanted:
                out[f"claim.{verdict.claim.key}"] = verdict.status
                out[f"claim.{verdict.claim.key}.value"] = verdict.value
                out[f"claim.{verdict.claim.key}.measured"] = verdict.measured
    return out


# ------------------------------------------------------------------------------------------------
# The CSV file
# ------------------------------------------------------------------------------------------------


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    return " ".join(str(value).split())


def number(text: str) -> float:
    """A numeric cell -> float (nan for an empty or non-numeric cell)."""
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def read_table(path: str | Path) -> tuple[list[str], list[dict[str, str]], int]:
    """(header, rows as column -> text, number of incomplete lines dropped) of a results CSV.
    A line with fewer cells than the header (an interrupted write) is dropped; a repeated key is
    an error."""
    path = Path(path)
    with open(path, encoding="utf-8", newline="") as f:
        reader = csv.reader(f)
        try:
            header = next(reader)
        except StopIteration:
            return [], [], 0
        if "key" not in header:
            raise ConfigError(f"{path} is not a results table (no 'key' column)")
        rows, dropped, seen = [], 0, set()
        for cells in reader:
            if len(cells) != len(header):
                dropped += 1
                continue
            row = dict(zip(header, cells))
            if row["key"] in seen:
                raise ConfigError(f"{path} holds the run {row['key']} twice; a results table holds each run once")
            seen.add(row["key"])
            rows.append(row)
    return header, rows, dropped


class ResultsTable:
    """A results CSV that rows are appended to as runs finish (a context manager).

    Opening an existing file reads its rows (:attr:`rows`, key -> row). With ``keep`` (a
    predicate on keys), only the rows it accepts are kept; the others are dropped from the file.
    When the file's header differs from ``header`` (another version of the package, another
    sweep), the file is rewritten with ``header`` followed by the file's other columns. Each key is
    written once: :meth:`add` of a key already in the table raises.
    """

    def __init__(self, path: str | Path, header: Sequence[str], keep=None, log=None):
        self.path = Path(path)
        self.header = list(header)
        self.rows: dict[str, dict[str, str]] = {}
        self._file = None
        self._writer = None
        self._keep = keep
        self._log = log or (lambda s: print(s, file=sys.stderr))

    def __enter__(self) -> ResultsTable:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        old_header, rows, dropped = read_table(self.path) if self.path.is_file() else ([], [], 0)
        kept = [r for r in rows if self._keep is None or self._keep(r["key"])]
        if dropped:
            self._log(f"{self.path}: dropped {dropped} incomplete line(s) (an interrupted write); they run again")
        header = self.header + [c for c in old_header if c not in self.header]
        if old_header != header or dropped or len(kept) != len(rows):
            tmp = self.path.with_name(self.path.name + ".tmp")
            with open(tmp, "w", encoding="utf-8", newline="") as f:
                w = csv.writer(f, lineterminator="\n")
                w.writerow(header)
                for r in kept:
                    w.writerow([r.get(c, "") for c in header])
            os.replace(tmp, self.path)
        self.header = header
        self.rows = {r["key"]: r for r in kept}
        self._file = open(self.path, "a", encoding="utf-8", newline="")
        self._writer = csv.writer(self._file, lineterminator="\n")
        return self

    def __exit__(self, *exc) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None

    def __contains__(self, key: str) -> bool:
        return key in self.rows

    def add(self, row: Mapping[str, Any]) -> None:
        """Append one row (it must have a ``key`` not yet in the table, and no unknown column)."""
        key = row["key"]
        if key in self.rows:
            raise ConfigError(f"{self.path}: the run {key} is in the table already")
        unknown = set(row) - set(self.header)
        if unknown:
            raise ConfigError(
                f"{self.path}: a row has column(s) the table does not know: {', '.join(sorted(unknown))} "
                "(do the workers run another version of hexapod_cosim than this client?)"
            )
        cells = [_cell(row.get(c)) for c in self.header]
        self._writer.writerow(cells)
        self._file.flush()
        self.rows[key] = dict(zip(self.header, cells))
