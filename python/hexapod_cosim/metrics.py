"""Tracking errors of the body's six degrees of freedom in a result table.

The error of a DoF is *measured - reference*: the plant's ``body.<dof>`` against the controller's
``ref.<dof>`` (``body.height`` is the ideal height sensor, referenced to the starting ground
level z = 0, see docs/decisions.md). Yaw errors are wrapped to (-pi, pi].

Statistics are taken over a window, by default t >= :data:`SETTLE_TIME` = 5 s: the first support
switch (tripod B swings for 4 s, then all six feet stand for 1 s) is over at 5 s, and the
paper's figures are read after it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: The six body DoFs in the order of Figs. 14 and 22: (name, unit, label)
DOFS = (
    ("x", "m", "CoG x (lateral)"),
    ("y", "m", "CoG y (travel direction)"),
    ("yaw", "rad", "yaw angle"),
    ("height", "m", "body height"),
    ("pitch", "rad", "pitch angle"),
    ("roll", "rad", "roll angle"),
)
DOF_NAMES = tuple(d[0] for d in DOFS)
DOF_UNITS = {d[0]: d[1] for d in DOFS}
#: s, statistics start here: after the first support switch
SETTLE_TIME = 5.0
#: s, the walking cycle T of the scenarios (gait.period)
CYCLE = 10.0


def measured(data: np.ndarray, dof: str) -> np.ndarray:
    """The plant's value of a DoF (m or rad)."""
    return np.asarray(data[f"plant.body.{dof}"], dtype=float)


def reference(data: np.ndarray, dof: str) -> np.ndarray:
    """The controller's reference of a DoF (m or rad)."""
    return np.asarray(data[f"controller.ref.{dof}"], dtype=float)


def error(data: np.ndarray, dof: str) -> np.ndarray:
    """measured - reference of a DoF (m or rad; yaw wrapped to (-pi, pi])."""
    e = measured(data, dof) - reference(data, dof)
    if dof == "yaw":
        e = np.angle(np.exp(1j * e))
    return e


def window(data: np.ndarray, t0: float = SETTLE_TIME, t1: float | None = None) -> np.ndarray:
    """Boolean mask of the rows with t0 <= t (< t1)."""
    t = np.asarray(data["time"], dtype=float)
    mask = t >= t0 - 1e-9
    if t1 is not None:
        mask &= t < t1 - 1e-9
    if not mask.any():
        raise ValueError(f"no samples in the window t >= {t0} s" + (f", t < {t1} s" if t1 is not None else ""))
    return mask


@dataclass(frozen=True)
class DofStats:
    """Error statistics of one DoF over a window (m or rad)."""

    dof: str
    max_abs: float
    rms: float
    mean: float
    final: float

    @property
    def unit(self) -> str:
        return DOF_UNITS[self.dof]


def dof_stats(data: np.ndarray, dof: str, t0: float = SETTLE_TIME, t1: float | None = None) -> DofStats:
    """max |e|, RMS e, mean e and the last e of a DoF over t0 <= t (< t1)."""
    e = error(data, dof)[window(data, t0, t1)]
    return DofStats(dof, float(np.max(np.abs(e))), float(np.sqrt(np.mean(e**2))), float(np.mean(e)), float(e[-1]))


def all_stats(data: np.ndarray, t0: float = SETTLE_TIME, t1: float | None = None) -> dict[str, DofStats]:
    """:func:`dof_stats` of every DoF of :data:`DOFS`."""
    return {dof: dof_stats(data, dof, t0, t1) for dof in DOF_NAMES}


def mean_abs_error(data: np.ndarray, dof: str, t0: float, t1: float | None = None) -> float:
    """Mean |e| of a DoF over t0 <= t (< t1)."""
    return float(np.mean(np.abs(error(data, dof)[window(data, t0, t1)])))


def final_mean(data: np.ndarray, column: str, span: float = 1.0) -> float:
    """Mean of a column over the last ``span`` seconds (smooths the gait's ripple)."""
    t = np.asarray(data["time"], dtype=float)
    return float(np.mean(np.asarray(data[column], dtype=float)[t >= t[-1] - span - 1e-9]))


def over_interval(data: np.ndarray, start_y: float, length: float) -> tuple[float, float] | None:
    """First and last time (s) at which the CoG (``plant.body.y``) is over [start_y, start_y +
    length], or ``None`` if it never is."""
    y = np.asarray(data["plant.body.y"], dtype=float)
    inside = (y >= start_y) & (y <= start_y + length)
    if not inside.any():
        return None
    t = np.asarray(data["time"], dtype=float)[inside]
    return float(t[0]), float(t[-1])
