"""The plots of a sweep (matplotlib, Agg), from the rows of its results table.

* ``metrics_vs_<parameter>.png``, one per varied parameter: every metric of the table against the
  parameter. Each point of the sweep is drawn at its value as the median over its runs (the
  replicates and schemes) with a bar over their 5-95 % range, and each run as a small dot; points
  that share the values of the other grid parameters form one coloured series. Runs without the
  metric (failed runs) are not drawn; a panel says how many runs it lacks.
* ``claims_met.png``: for every point (a row) and every claim on the base scenario (a column), the
  fraction of the point's runs in which the claim is met (failed runs count as not met), with the
  verdict of :func:`hexapod_cosim.ensemble.status` (met from 90 %, fragile from 50 %); the first
  column is the fraction of runs that completed with status ok.
* ``claims_met_grid.png``, when the sweep is a grid of exactly two parameters: the same fractions as
  heat maps over the grid, one panel per claim and one for all claims together.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from . import ensemble as _ens
from .results import metric_columns, number

#: at most this many coloured series per panel; more get one colour
MAX_SERIES = 8


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _value(text: str) -> float:
    if text in ("true", "false"):
        return 1.0 if text == "true" else 0.0
    return number(text)


def _points(rows: Sequence[Mapping[str, str]]) -> dict[int, list[Mapping[str, str]]]:
    out: dict[int, list[Mapping[str, str]]] = {}
    for row in rows:
        out.setdefault(int(row["point"]), []).append(row)
    return dict(sorted(out.items()))


def _safe(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name)


def _label(point: Mapping[str, str], names: Sequence[str]) -> str:
    return ", ".join(f"{n.partition('.')[2]} = {point[n]}" for n in names)


def plot_metrics(
    out_dir: Path, rows: Sequence[Mapping[str, str]], parameter: str, grid: Sequence[str], title: str = ""
) -> Path:
    """``metrics_vs_<parameter>.png`` (see the module doc)."""
    plt = _pyplot()
    metrics = metric_columns()
    points = _points(rows)
    others = [g for g in grid if g != parameter]
    series: dict[tuple, list[int]] = {}
    for k, runs in points.items():
        series.setdefault(tuple(runs[0][g] for g in others), []).append(k)
    colours = plt.get_cmap("tab10")
    ncols = 6
    nrows = math.ceil(len(metrics) / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(3.2 * ncols, 2.5 * nrows + 0.8), squeeze=False)
    for ax, metric in zip(axes.flat, metrics):
        missing = 0
        for s, (values, ks) in enumerate(series.items()):
            colour = colours(s % 10) if len(series) <= MAX_SERIES else "tab:blue"
            xs, med, lo, hi = [], [], [], []
            for k in ks:
                x = _value(points[k][0][parameter])
                ys = np.array([number(r.get(metric, "")) for r in points[k]])
                missing += int(np.sum(~np.isfinite(ys)))
                ys = ys[np.isfinite(ys)]
                if ys.size == 0 or not math.isfinite(x):
                    continue
                ax.plot(np.full(ys.size, x), ys, ".", color=colour, markersize=3, alpha=0.5)
                xs.append(x)
                med.append(float(np.median(ys)))
                lo.append(float(np.percentile(ys, 5)))
                hi.append(float(np.percentile(ys, 95)))
            if not xs:
                continue
            order = np.argsort(xs)
            xs, med, lo, hi = (np.asarray(v)[order] for v in (xs, med, lo, hi))
            label = _label(dict(zip(others, values)), others) if others and len(series) <= MAX_SERIES else None
            ax.errorbar(
                xs,
                med,
                yerr=[med - lo, hi - med],
                fmt="o-" if parameter in grid else "o",
                color=colour,
                markersize=3,
                linewidth=1,
                capsize=2,
                label=label,
            )
        ax.set_title(metric, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, alpha=0.3)
        if missing:
            ax.text(0.02, 0.95, f"{missing} run(s) without it", transform=ax.transAxes, fontsize=6, va="top")
    for ax in list(axes.flat)[len(metrics) :]:
        ax.axis("off")
    for ax in axes[-1]:
        ax.set_xlabel(parameter, fontsize=8)
    handles, labels = axes.flat[0].get_legend_handles_labels()
    if labels:
        fig.legend(handles, labels, loc="upper right", fontsize=7)
    fig.suptitle(
        f"{title}: every metric against {parameter} (median and 5-95 % range over each point's runs; dots: runs)",
        fontsize=10,
    )
    fig.subplots_adjust(left=0.04, right=0.99, bottom=0.05, top=0.93, wspace=0.35, hspace=0.45)
    path = out_dir / f"metrics_vs_{_safe(parameter)}.png"
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path


def met_fractions(rows: Sequence[Mapping[str, str]], claims: Sequence[str]) -> dict[int, dict[str, tuple[int, int]]]:
    """point -> column -> (runs in which it holds, runs): ``"ok"`` (status ok), then each claim
    (met; a failed run counts as not met)."""
    out = {}
    for k, runs in _points(rows).items():
        cells = {"ok": (sum(r["status"] == "ok" for r in runs), len(runs))}
        for c in claims:
            cells[c] = (sum(r.get(f"claim.{c}", "") == "met" for r in runs), len(runs))
        out[k] = cells
    return out


def plot_claims(
    out_dir: Path, rows: Sequence[Mapping[str, str]], varied: Sequence[str], claims: Sequence[str], title: str = ""
) -> Path:
    """``claims_met.png`` (see the module doc)."""
    plt = _pyplot()
    fractions = met_fractions(rows, claims)
    points = _points(rows)
    columns = ["ok", *claims]
    matrix = np.array([[fractions[k][c][0] / fractions[k][c][1] for c in columns] for k in fractions])
    height = 1.5 + 0.32 * len(fractions)
    fig, ax = plt.subplots(figsize=(2.5 + 0.55 * len(columns), height))
    ax.imshow(matrix, cmap="RdYlGn", vmin=0.0, vmax=1.0, aspect="auto")
    for i, k in enumerate(fractions):
        for j, c in enumerate(columns):
            n_met, n = fractions[k][c]
            verdict = "" if c == "ok" else {"met": "", "fragile": " f", "not met": " ×"}[_ens.status(n_met, n)]
            ax.text(j, i, f"{n_met}/{n}{verdict}", ha="center", va="center", fontsize=6)
    ax.set_xticks(range(len(columns)), ["runs ok", *claims], rotation=60, ha="right", fontsize=7)
    ax.set_yticks(range(len(fractions)), [f"{k}: {_label(points[k][0], varied)}" for k in fractions], fontsize=7)
    ax.set_title(
        f"{title}: fraction of each point's runs in which each claim is met\n"
        f"(× not met: < {_ens.FRAGILE_FRACTION:.0%}; f fragile: < {_ens.MET_FRACTION:.0%}; failed runs count as not met)",
        fontsize=9,
    )
    if not claims:
        ax.text(
            0.5, -0.25, "the base scenario has no claims of its own", transform=ax.transAxes, ha="center", fontsize=8
        )
    path = out_dir / "claims_met.png"
    fig.savefig(path, dpi=90, bbox_inches="tight")
    plt.close(fig)
    return path


def plot_claims_grid(
    out_dir: Path, rows: Sequence[Mapping[str, str]], grid: Sequence[str], claims: Sequence[str], title: str = ""
) -> Path:
    """``claims_met_grid.png``: a two-parameter grid's met fractions as heat maps."""
    plt = _pyplot()
    a, b = grid
    fractions = met_fractions(rows, claims)
    points = _points(rows)
    xs = sorted({points[k][0][a] for k in points}, key=_value)
    ys = sorted({points[k][0][b] for k in points}, key=_value)
    panels = [("all claims", list(claims)), *((c, [c]) for c in claims)]
    ncols = min(4, len(panels))
    nrows = math.ceil(len(panels) / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(3.6 * ncols, 3.0 * nrows + 0.6), squeeze=False)
    for ax, (name, cs) in zip(axes.flat, panels):
        cell = np.full((len(ys), len(xs)), np.nan)
        for k in points:
            i, j = ys.index(points[k][0][b]), xs.index(points[k][0][a])
            met = sum(fractions[k][c][0] for c in cs)
            n = sum(fractions[k][c][1] for c in cs)
            cell[i, j] = met / n if n else np.nan
            ax.text(j, i, f"{cell[i, j]:.0%}", ha="center", va="center", fontsize=7)
        ax.imshow(cell, cmap="RdYlGn", vmin=0.0, vmax=1.0, origin="lower", aspect="auto")
        ax.set_xticks(range(len(xs)), xs, fontsize=7)
        ax.set_yticks(range(len(ys)), ys, fontsize=7)
        ax.set_xlabel(a, fontsize=7)
        ax.set_ylabel(b, fontsize=7)
        ax.set_title(name, fontsize=8)
    for ax in list(axes.flat)[len(panels) :]:
        ax.axis("off")
    fig.suptitle(f"{title}: fraction of the runs in which the claims are met, per grid point", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    path = out_dir / "claims_met_grid.png"
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path


def plot_sweep(
    out_dir: Path,
    rows: Sequence[Mapping[str, str]],
    varied: Sequence[str],
    claims: Sequence[str],
    grid: Sequence[str] | None = None,
    title: str = "",
) -> list[Path]:
    """Every plot of the module doc; returns the files written. ``varied``: the parameters to draw
    against; ``grid``: those of them on a grid (default: all)."""
    out_dir = Path(out_dir)
    if grid is None:
        grid = list(varied)
    files = [plot_metrics(out_dir, rows, p, grid, title) for p in varied]
    files.append(plot_claims(out_dir, rows, varied, claims, title))
    if len(grid) == 2 and len(varied) == 2 and claims:
        files.append(plot_claims_grid(out_dir, rows, grid, claims, title))
    return files
