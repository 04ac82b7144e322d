"""The report's figures: our counterparts of the paper's Figs. 14-19 and 22 (matplotlib, Agg).

Each function takes the runs to overlay (:class:`Run`: a result table, a legend label and a line
style) and writes one PNG. Line styles follow the paper: Case A red solid, Case B blue dashed,
Case C green dash-dotted, the reference black dotted; on the bump (Fig. 22) 6-DoF red solid,
posture only blue dashed.

* :func:`body_dofs` -- six body DoFs against time with their references (Figs. 14, 22); a DoF
  may be drawn zero-referenced (measured - its run's own reference, Fig. 14's height) or with
  every run's own reference (Fig. 22's height);
* :func:`body_errors` -- the same six as errors (measured - reference), with the paper's bounds;
* in both, with ``differences``, a panel whose runs overlap (their median distance is below
  :data:`OVERLAP` of the panel's range) gets a strip below it with each run minus the baseline
  run, so that overlapping runs stay distinguishable (Fig. 14's Cases A, B, C);
* :func:`support_legs` -- x-y positions of the soles of legs III and IV while they support the
  body, and of the CoG (Fig. 15);
* :func:`leg_panels` -- one signal of each leg against time, panels (a)-(c) legs I, IV, V and
  (d)-(f) legs II, III, VI (Figs. 16-19);
* :func:`placeholder` -- a figure that says why it has no data.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import metrics as m
from .claims import ANGLE_BOUND, HEIGHT_BOUND

LEG_NAMES = ("I", "II", "III", "IV", "V", "VI")
#: panels (a)-(c) and (d)-(f) of Figs. 16-19: support set A (I, IV, V), then B (II, III, VI)
LEG_PANELS = (1, 4, 5, 2, 3, 6)
STYLES = {
    "even_a": {"color": "tab:red", "linestyle": "-"},
    "even_b": {"color": "tab:blue", "linestyle": "--"},
    "even_c": {"color": "tab:green", "linestyle": "-."},
    "bump_6dof": {"color": "tab:red", "linestyle": "-"},
    "bump_posture": {"color": "tab:blue", "linestyle": "--"},
}
REFERENCE_STYLE = {"color": "black", "linestyle": ":", "linewidth": 1.4}
DPI = 110
#: runs whose median distance is below this fraction of the panel's range are drawn over each
#: other (about 10 px of a panel's 220): such a panel gets a difference strip
OVERLAP = 0.05


@dataclass
class Run:
    """One result to draw.

    Attributes:
        name: run name (selects the style in :data:`STYLES`).
        data: the result table.
        label: legend label.
        style: matplotlib line keywords (default from :data:`STYLES`).
    """

    name: str
    data: np.ndarray
    label: str
    style: dict = field(default_factory=dict)

    def __post_init__(self):
        if not self.style:
            self.style = dict(STYLES.get(self.name, {"color": "tab:gray", "linestyle": "-"}))

    @property
    def time(self) -> np.ndarray:
        return self.data["time"]

    def has(self, column: str) -> bool:
        return column in self.data.dtype.names


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update({"font.size": 10, "axes.titlesize": 11, "legend.fontsize": 9})
    return plt


def _save(fig, path: Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    import matplotlib.pyplot as plt

    plt.close(fig)
    return path


def _title(title: str, note: str | None) -> str:
    return f"{title}\n{note}" if note else title


def _shade(ax, span: tuple[float, float, str] | None) -> None:
    """Grey band ``(t0, t1, label)``, e.g. while the CoG is over the bump."""
    if span is not None:
        ax.axvspan(span[0], span[1], color="0.85", alpha=0.5, zorder=0, label=span[2])


def _finish(fig, axes, title: str, note: str | None, path: Path) -> Path:
    """The common end of every figure: one legend, the title, saved as PNG."""
    _decorate(fig, axes, title, note)
    return _save(fig, path)


def _decorate(fig, axes, title: str, note: str | None) -> None:
    _figure_legend(fig, axes)
    fig.suptitle(_title(title, note), fontsize=13)


def _figure_legend(fig, axes) -> None:
    """One legend for the figure, below the panels, from the labels of all axes (no repeats)."""
    handles, labels = [], []
    for ax in np.ravel(axes):
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels and not lab.startswith("_"):
                handles.append(h)
                labels.append(lab)
    if handles:
        ncol = min(len(labels), 2 if max(len(lab) for lab in labels) > 40 else 4)
        fig.legend(handles, labels, loc="outside lower center", ncol=ncol, frameon=False)


def placeholder(path: Path, title: str, message: str) -> Path:
    """A PNG with a title and a message instead of data (e.g. "needs --all")."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(8, 3), layout="constrained")
    ax.axis("off")
    ax.set_title(title)
    ax.text(0.5, 0.5, message, ha="center", va="center", wrap=True, transform=ax.transAxes, fontsize=12)
    return _save(fig, path)


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and bool(np.allclose(a, b, rtol=0, atol=1e-9))


def _short(label: str) -> str:
    """A run's legend label up to its first parenthesis ("Case B (6-DoF)" -> "Case B")."""
    return label.split(" (", 1)[0]


def _on(run: Run, base: Run, values: np.ndarray) -> np.ndarray:
    """``values`` (a column of ``base``) at the times of ``run``."""
    if _same(run.time, base.time):
        return values
    return np.interp(run.time, base.time, values)


def _difference(dof: str, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = a - b
    return np.angle(np.exp(1j * d)) if dof == "yaw" else d


def _overlapping(runs: Sequence[Run], curves: Sequence[np.ndarray], dof: str) -> bool:
    """Whether the runs' curves of one panel lie over each other: the largest median distance
    of two runs is below :data:`OVERLAP` of the range they span together."""
    if len(runs) < 2:
        return False
    finite = np.concatenate([c[np.isfinite(c)] for c in curves])
    span = float(finite.max() - finite.min()) if finite.size else 0.0
    widest = 0.0
    for i in range(len(runs)):
        for j in range(i + 1, len(runs)):
            gap = np.abs(_difference(dof, curves[j], _on(runs[j], runs[i], curves[i])))
            widest = max(widest, float(np.nanmedian(gap)))
    return widest <= OVERLAP * span


def _baseline(runs: Sequence[Run], name: str | None) -> int:
    """Index of the run named ``name`` (the first run if there is none)."""
    return next((k for k, run in enumerate(runs) if run.name == name), 0)


def _six_panels(plt, strips: Sequence[bool]):
    """Figure with the six DoF panels (3 x 2, one time axis); panel ``k`` with ``strips[k]``
    has a difference strip below it. Returns (fig, panels, strips or None, bottom axes)."""
    fig = plt.figure(figsize=(14, 11.5 if any(strips) else 11), layout="constrained")
    grid = fig.add_gridspec(3, 2)
    panels, below, bottom = [], [], []
    shared = None
    for k, strip in enumerate(strips):
        cell = grid[k // 2, k % 2]
        if strip:
            sub = cell.subgridspec(2, 1, height_ratios=(3, 1), hspace=0.0)
            ax = fig.add_subplot(sub[0], sharex=shared)
            shared = shared or ax
            extra = fig.add_subplot(sub[1], sharex=shared)
            ax.tick_params(labelbottom=False)
        else:
            ax = fig.add_subplot(cell, sharex=shared)
            shared = shared or ax
            extra = None
        lowest = extra if extra is not None else ax
        if k < 4:
            lowest.tick_params(labelbottom=False)
        else:
            bottom.append(lowest)
        panels.append(ax)
        below.append(extra)
    return fig, panels, below, bottom


def _difference_strip(ax, runs: Sequence[Run], curves: Sequence[np.ndarray], dof: str, unit: str, base: int) -> None:
    """Each run's curve minus the baseline run's (the baseline is the zero line)."""
    ref = runs[base]
    ax.axhline(0.0, **{**ref.style, "linewidth": 1.0})
    for k, (run, curve) in enumerate(zip(runs, curves)):
        if k != base:
            diff = _difference(dof, curve, _on(run, ref, curves[base]))
            ax.plot(run.time, diff, linewidth=1.0, label="_difference", **run.style)
    ax.set_ylabel(f"Δ [{unit}]", fontsize=9)
    ax.text(
        0.995,
        0.93,
        f"each run − {_short(ref.label)}",
        transform=ax.transAxes,
        ha="right",
        va="top",
        fontsize=8,
        color="0.25",
        bbox={"facecolor": "white", "edgecolor": "none", "alpha": 0.7, "pad": 1},
    )
    ax.tick_params(labelsize=8)
    ax.grid(True, alpha=0.3)


def body_dofs(runs: Sequence[Run], path: Path, title: str, **options) -> Path:
    """Six panels (a)-(f): CoG x, y, yaw, height, pitch, roll against time, every run overlaid,
    with the reference; written to ``path``. ``options``: those of :func:`draw_body_dofs`."""
    fig, _, _ = draw_body_dofs(runs, title, **options)
    return _save(fig, path)


def draw_body_dofs(
    runs: Sequence[Run],
    title: str,
    own_references: Collection[str] = (),
    zero_referenced: Collection[str] = (),
    differences: bool = False,
    baseline: str | None = None,
    shade: tuple[float, float, str] | None = None,
    note: str | None = None,
):
    """The figure of :func:`body_dofs`, not saved: returns (figure, the six panels, their
    difference strips or ``None``). Every run is overlaid, with the reference (black dotted:
    one, and another only where a run's differs).

    ``own_references``: DoFs whose panel draws every run's own reference, in the run's colour
    (Fig. 22(d): each bump run's height reference); if they coincide the panel says so.
    ``zero_referenced``: DoFs drawn as measured minus the run's own reference, around the zero
    line (Fig. 14(d): the height's sub-millimetre ripple, which 0.312 m of offset hides).
    ``differences``: a panel whose runs overlap gets a strip of each run minus the ``baseline``
    run (a run name; default the first run).
    """
    plt = _pyplot()
    curves_of = {}
    for dof, _unit, _label in m.DOFS:
        f = m.error if dof in zero_referenced else m.measured
        curves_of[dof] = [f(run.data, dof) for run in runs]
    strips = [differences and _overlapping(runs, curves_of[dof], dof) for dof, _, _ in m.DOFS]
    fig, axes, below, bottom = _six_panels(plt, strips)
    base = _baseline(runs, baseline)
    for k, (ax, (dof, unit, label)) in enumerate(zip(axes, m.DOFS)):
        _shade(ax, shade)
        curves = curves_of[dof]
        for run, curve in zip(runs, curves):
            ax.plot(run.time, curve, label=run.label, linewidth=1.2, **run.style)
        if dof in zero_referenced:
            ax.axhline(0.0, label="reference", **REFERENCE_STYLE)
            ax.set_title(f"({'abcdef'[k]}) {label} − its run's reference")
            ax.set_ylabel(f"{dof} − reference [{unit}]")
        else:
            _references(ax, runs, dof, own=dof in own_references)
            ax.set_title(f"({'abcdef'[k]}) {label}")
            ax.set_ylabel(f"{dof} [{unit}]")
        ax.grid(True, alpha=0.3)
        if below[k] is not None:
            _shade(below[k], shade[:2] + ("_band",) if shade else None)
            _difference_strip(below[k], runs, curves, dof, unit, base)
    for ax in bottom:
        ax.set_xlabel("time [s]")
    _decorate(fig, axes, title, note)
    return fig, axes, below


def _references(ax, runs: Sequence[Run], dof: str, own: bool) -> None:
    """The reference(s) of one panel: with ``own`` every run's own, in its colour (the first
    drawn widest, so that coinciding ones stay visible, and a note if they all coincide);
    otherwise one black dotted reference and another only where a run's differs."""
    refs = [m.reference(run.data, dof) for run in runs]
    if own:
        for k, (run, ref) in enumerate(zip(runs, refs)):
            width = 1.4 + 0.8 * (len(runs) - 1 - k)
            ax.plot(
                run.time,
                ref,
                color=run.style.get("color", "black"),
                linestyle=":",
                linewidth=width,
                label=f"reference ({run.label})",
            )
        if len(runs) > 1 and all(_same(ref, refs[0]) for ref in refs[1:]):
            both = "both runs'" if len(runs) == 2 else f"the {len(runs)} runs'"
            ax.text(
                0.01,
                0.97,
                f"{both} references coincide",
                transform=ax.transAxes,
                ha="left",
                va="top",
                fontsize=9,
                bbox={"facecolor": "white", "edgecolor": "0.7", "alpha": 0.9},
            )
        return
    first_ref = None
    for run, ref in zip(runs, refs):
        if first_ref is None:
            ax.plot(run.time, ref, label="reference", **REFERENCE_STYLE)
            first_ref = ref
        elif not _same(ref, first_ref):
            ax.plot(
                run.time,
                ref,
                color=run.style.get("color", "black"),
                linestyle=":",
                linewidth=1.4,
                label=f"reference ({run.label})",
            )


def body_errors(runs: Sequence[Run], path: Path, title: str, **options) -> Path:
    """Six panels: the error (measured - reference) of each DoF against time, every run overlaid,
    with the paper's bounds of Sec. 5.1 (±0.01 m height, ±0.02 rad pitch and roll) and t = 5 s;
    written to ``path``. ``options``: those of :func:`draw_body_errors`."""
    fig, _, _ = draw_body_errors(runs, title, **options)
    return _save(fig, path)


def draw_body_errors(
    runs: Sequence[Run],
    title: str,
    differences: bool = False,
    baseline: str | None = None,
    shade: tuple[float, float, str] | None = None,
    note: str | None = None,
):
    """The figure of :func:`body_errors`, not saved: (figure, panels, difference strips or
    ``None``). ``differences``, ``baseline``: as for :func:`draw_body_dofs`."""
    plt = _pyplot()
    bounds = {"height": HEIGHT_BOUND, "pitch": ANGLE_BOUND, "roll": ANGLE_BOUND}
    curves_of = {dof: [m.error(run.data, dof) for run in runs] for dof, _, _ in m.DOFS}
    strips = [differences and _overlapping(runs, curves_of[dof], dof) for dof, _, _ in m.DOFS]
    fig, axes, below, bottom = _six_panels(plt, strips)
    base = _baseline(runs, baseline)
    for k, (ax, (dof, unit, label)) in enumerate(zip(axes, m.DOFS)):
        _shade(ax, shade)
        for run, curve in zip(runs, curves_of[dof]):
            ax.plot(run.time, curve, label=run.label, linewidth=1.1, **run.style)
        if dof in bounds:
            for sign in (1, -1):
                ax.axhline(
                    sign * bounds[dof],
                    color="0.3",
                    linestyle="--",
                    linewidth=0.9,
                    label="paper's bound (Sec. 5.1, Case B)",
                )
        ax.axhline(0.0, color="black", linestyle=":", linewidth=1.0)
        ax.axvline(m.SETTLE_TIME, color="0.5", linestyle="-.", linewidth=0.8, label="t = 5 s: statistics start")
        ax.set_title(f"({'abcdef'[k]}) {label} error")
        ax.set_ylabel(f"{dof} - reference [{unit}]")
        ax.grid(True, alpha=0.3)
        if below[k] is not None:
            _shade(below[k], shade[:2] + ("_band",) if shade else None)
            _difference_strip(below[k], runs, curves_of[dof], dof, unit, base)
    for ax in bottom:
        ax.set_xlabel("time [s]")
    _decorate(fig, axes, title, note)
    return fig, axes, below


def _support_only(run: Run, leg: int, column: str) -> np.ndarray:
    """The column with NaN where the leg's sole carries less than 1 % of the weight
    (:data:`hexapod_cosim.metrics.LOADED_FORCE`): the support phase taken from the contact, not
    from the controller's swing flag, so that a foot still travelling in the air is not drawn as
    slip (issue 9). The line breaks between footholds."""
    from .metrics import LOADED_FORCE

    values = np.array(run.data[column], dtype=float)
    force = f"plant.leg[{leg}].foot.force"
    if run.has(force):
        values[np.asarray(run.data[force]) < LOADED_FORCE] = np.nan
    return values


def support_legs(runs: Sequence[Run], path: Path, title: str, note: str | None = None) -> Path:
    """Three panels, like Fig. 15: (a) the sole of leg III while it carries load, (b) the CoG with
    its reference, (c) the sole of leg IV while it carries load; x (mm, lateral) against y (m,
    travel)."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(15, 7.5), layout="constrained")
    panels = (
        (axes[0], 3, "(a) sole of leg III (left), while loaded"),
        (axes[1], None, "(b) CoG"),
        (axes[2], 4, "(c) sole of leg IV (right), while loaded"),
    )
    for ax, leg, panel_title in panels:
        for run in runs:
            if leg is None:
                x, y = run.data["plant.body.x"], run.data["plant.body.y"]
            else:
                x = _support_only(run, leg, f"plant.leg[{leg}].foot.x")
                y = _support_only(run, leg, f"plant.leg[{leg}].foot.y")
            ax.plot(np.asarray(x) * 1e3, y, label=run.label, linewidth=1.3, **run.style)
        if leg is None and runs:
            ax.plot(
                np.asarray(runs[0].data["controller.ref.x"]) * 1e3,
                runs[0].data["controller.ref.y"],
                label="reference",
                **REFERENCE_STYLE,
            )
        ax.set_title(panel_title)
        ax.set_xlabel("x [mm] (lateral, + to the right)")
        ax.set_ylabel("y [m] (travel direction)")
        ax.grid(True, alpha=0.3)
        ax.ticklabel_format(axis="x", useOffset=False)
    return _finish(fig, axes, title, note, path)


def leg_panels(
    runs: Sequence[Run],
    path: Path,
    title: str,
    column: str,
    ylabel: str,
    reference: str | None = None,
    reference_run: Run | None = None,
    note: str | None = None,
) -> Path:
    """Six panels of one per-leg signal against time, every run overlaid: (a)-(c) legs I, IV, V,
    (d)-(f) legs II, III, VI. ``column`` and ``reference`` are templates with ``{i}`` (the leg);
    the reference is drawn from ``reference_run`` (default: the first run)."""
    plt = _pyplot()
    fig, axes = plt.subplots(2, 3, figsize=(16, 8.5), sharex=True, layout="constrained")
    ref_run = reference_run or (runs[0] if runs else None)
    for k, (ax, leg) in enumerate(zip(axes.flat, LEG_PANELS)):
        for run in runs:
            ax.plot(run.time, run.data[column.format(i=leg)], label=run.label, linewidth=1.1, **run.style)
        if reference is not None and ref_run is not None and ref_run.has(reference.format(i=leg)):
            ax.plot(
                ref_run.time,
                ref_run.data[reference.format(i=leg)],
                label=f"reference ({ref_run.label})",
                **REFERENCE_STYLE,
            )
        ax.set_title(f"({'abcdef'[k]}) leg {LEG_NAMES[leg - 1]}")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    return _finish(fig, axes, title, note, path)
