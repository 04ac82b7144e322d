"""The result table: a numpy structured array of ``float64`` columns, stored as CSV.

The CSV has one header line with the column names (``time``, ``plant.body.x``, ...) and one
line per communication point, comma separated, numbers with 12 significant digits. It can be
read back with :func:`read_csv` (or any CSV reader; no comment lines).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from .errors import ConfigError


def write_csv(data: np.ndarray, path: str | Path) -> Path:
    """Write a structured array (all fields numeric) as CSV; creates the parent folder."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    names = list(data.dtype.names)
    for name in names:
        if "," in name or '"' in name:
            raise ValueError(f"column name {name!r} cannot be written to CSV")
    matrix = (
        np.column_stack([np.asarray(data[n], dtype=np.float64) for n in names])
        if len(data)
        else np.zeros((0, len(names)))
    )
    with open(path, "w", encoding="utf-8", newline="\n") as f:
        f.write(",".join(names) + "\n")
        np.savetxt(f, matrix, delimiter=",", fmt="%.12g")
    return path


def read_csv(path: str | Path) -> np.ndarray:
    """Read a CSV written by :func:`write_csv` into a structured ``float64`` array."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"result file not found: {path}")
    with open(path, encoding="utf-8", newline="") as f:
        try:
            names = next(csv.reader(f))
        except StopIteration:
            raise ConfigError(f"result file {path} is empty") from None
    if not names or len(set(names)) != len(names):
        raise ConfigError(f"result file {path} has an empty or repeated column name")
    try:
        matrix = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2, dtype=np.float64)
    except ValueError as exc:
        raise ConfigError(f"result file {path} is not a numeric CSV: {exc}") from None
    if matrix.size == 0:
        matrix = np.zeros((0, len(names)))
    if matrix.shape[1] != len(names):
        raise ConfigError(f"result file {path}: {len(names)} column names but {matrix.shape[1]} values per row")
    dtype = np.dtype([(n, np.float64) for n in names])
    return np.ascontiguousarray(matrix).view(dtype).reshape(matrix.shape[0])
