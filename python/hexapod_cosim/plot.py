"""PNG plots of a co-simulation result (matplotlib, Agg backend).

* ``body_6dof.png``: the six body degrees of freedom against time with their references, in the
  order of the paper's Fig. 14: CoG x and y (m), yaw (rad), height (m; the plant's ``body.height``,
  the CoG height above the ground under it, against ``ref.height``), pitch and roll (rad).
* ``leg<i>_joints.png``: rotating, thigh and shank angles of leg ``i`` against their references
  ``angle_ref`` (rad).
* ``foot_forces.png``: the contact normal force of every foot (N), when the plant recorded them.

A missing reference column is simply not drawn; a missing measured column leaves its panel empty
with a note, so that plots of partial results still work.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

import numpy as np

from .table import read_csv

#: (title, measured column, reference column, axis label)
BODY_DOF = [
    ("CoG x (lateral)", "plant.body.x", "controller.ref.x", "x [m]"),
    ("CoG y (travel direction)", "plant.body.y", "controller.ref.y", "y [m]"),
    ("Yaw angle", "plant.body.yaw", "controller.ref.yaw", "yaw [rad]"),
    ("Body height above ground", "plant.body.height", "controller.ref.height", "height [m]"),
    ("Pitch angle", "plant.body.pitch", "controller.ref.pitch", "pitch [rad]"),
    ("Roll angle", "plant.body.roll", "controller.ref.roll", "roll [rad]"),
]
JOINTS = ("rotating", "thigh", "shank")
LEG_NAMES = ("I", "II", "III", "IV", "V", "VI")


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _panel(ax, data, time, title, measured, reference, ylabel, measured_label, ref_label):
    names = data.dtype.names
    drawn = False
    if measured in names:
        ax.plot(time, data[measured], color="tab:red", label=measured_label)
        drawn = True
    if reference in names:
        ax.plot(time, data[reference], color="black", linestyle=":", label=ref_label)
        drawn = True
    if not drawn:
        ax.text(0.5, 0.5, f"no column {measured}", ha="center", va="center", transform=ax.transAxes)
    ax.set_title(title)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    if drawn:
        ax.legend(loc="best", fontsize="small")


def plot_result(
    data: np.ndarray | str | Path,
    out_dir: str | Path,
    legs: Iterable[int] = (1,),
    title: str | None = None,
) -> list[Path]:
    """Write the PNG plots of a result (a structured array or a CSV path) into ``out_dir``.

    Returns the paths of the files written.
    """
    if not isinstance(data, np.ndarray):
        source = Path(data)
        title = title or source.stem
        data = read_csv(source)
    title = title or "co-simulation"
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    plt = _pyplot()
    time = data["time"]
    written: list[Path] = []

    fig, axes = plt.subplots(3, 2, figsize=(12, 10), sharex=True, constrained_layout=True)
    for ax, (panel_title, measured, reference, ylabel) in zip(axes.flat, BODY_DOF):
        _panel(ax, data, time, panel_title, measured, reference, ylabel, "plant", "reference")
    # Each panel keeps its own y scale and labels; only the bottom row names the time axis.
    for ax in axes[:-1].flat:
        ax.set_xlabel("")
    fig.suptitle(f"{title}: body 6-DoF")
    path = out_dir / "body_6dof.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    written.append(path)

    for leg in legs:
        fig, axes = plt.subplots(3, 1, figsize=(10, 9), sharex=True, constrained_layout=True)
        for ax, joint in zip(axes, JOINTS):
            _panel(
                ax,
                data,
                time,
                f"{joint} joint",
                f"plant.leg[{leg}].{joint}.angle",
                f"controller.leg[{leg}].{joint}.angle_ref",
                "angle [rad]",
                "plant angle",
                "reference",
            )
        for ax in axes:
            ax.label_outer()
        name = LEG_NAMES[leg - 1] if 1 <= leg <= 6 else str(leg)
        fig.suptitle(f"{title}: joint angles of leg {name} (leg[{leg}])")
        path = out_dir / f"leg{leg}_joints.png"
        fig.savefig(path, dpi=100)
        plt.close(fig)
        written.append(path)

    force_cols = [f"plant.leg[{i}].foot.force" for i in range(1, 7)]
    if any(c in data.dtype.names for c in force_cols):
        fig, ax = plt.subplots(figsize=(10, 5), constrained_layout=True)
        for i, col in enumerate(force_cols, start=1):
            if col in data.dtype.names:
                ax.plot(time, data[col], label=f"leg {LEG_NAMES[i - 1]}")
        ax.set_title(f"{title}: foot contact normal forces")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("normal force [N]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize="small", ncol=3)
        path = out_dir / "foot_forces.png"
        fig.savefig(path, dpi=100)
        plt.close(fig)
        written.append(path)
    return written
