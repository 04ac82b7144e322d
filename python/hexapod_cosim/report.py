"""The Sec. 5 report: ``python -m hexapod_cosim report [--all] [--out report/] [--design FILE]``.

It runs the scenarios of the paper's Sec. 5 through the co-simulation master, each under every
member of an ensemble (:mod:`hexapod_cosim.ensemble`: coupling schemes x replicates), in parallel
worker processes -- a sweep with replicates only, through the sweep's runner
(:mod:`hexapod_cosim.runner`; ``--workers 1`` runs them one after the other):

* always the bump pair of Sec. 5.2: ``bump_6dof`` and ``bump_posture`` (150 s each);
* with ``--all`` also Cases A, B and C of Sec. 5.1: ``even_a``, ``even_b``, ``even_c`` (40 s), and
  the control run ``even_c_equal`` (Case C with the nominal gains), and both again on a plant
  whose load slows the rotating links (``even_c_loaded``, ``even_c_equal_loaded``), PD only with
  Case C's gains (``even_pd_c``) and Case B without the shank correction (``even_b_no_kc3``); these
  control runs are in the claims and the tables, not in the figures.

It writes into the output folder (default ``report/``):

* ``<run>.csv`` -- each run's result table (the nominal member: Jacobi, unperturbed), and
  ``runs.json`` -- each run's scenario, parameters, wall time and, for a failed run, the reason;
* ``ensemble.csv`` -- the results table of every run of the ensemble, one row per run
  (:mod:`hexapod_cosim.results`: the member, status, every metric, the claims on the run alone),
  the table a sweep writes;
* ``fig14_even_6dof.png`` (+ ``fig14_even_errors.png``), ``fig15_support_legs.png``,
  ``fig16_rotating_angles.png``, ``fig17_fb_torques.png``, ``fig18_thigh_fb_currents.png``,
  ``fig19_fb_forces.png`` -- Cases A, B, C overlaid (without ``--all`` these say they need it);
  in Fig. 14 the height is drawn zero-referenced (minus each run's own reference), and a panel
  where the cases overlap gets a strip of each case minus Case B;
* ``fig22_bump_6dof.png`` (+ ``fig22_bump_errors.png``) -- the bump pair; panel (d) draws each
  run's own height reference (``controller.ref.height`` of its table);
* per run that ran (the figures' runs: the bump pair, and with ``--all`` Cases A, B, C):
  ``fig23_<run>.png`` (side and top views at the paper's 42.5 s and 112.5 s; 12.5 s and 32.5 s
  in a 40 s run), ``fig20_21_<run>.png`` (terrain and start position), ``<run>.mp4`` (``.webp``
  without ffmpeg; 10x real time) and ``<run>.rrd`` (a Rerun recording: ``rerun report/<run>.rrd``),
  drawn by :mod:`hexapod_cosim.visualize`;
* ``metrics.md`` -- per run and DoF the max |error| and RMS error (t >= 5 s), the walk's conditions
  of Sec. 2, 3, 4.4 measured from the contact (touchdown, six soles loaded, static stability, slip), the paper's claims
  (:mod:`hexapod_cosim.claims`) with the measured values and "met"/"not met", and, when the design
  JSON of ``cargo xtask design`` exists, each LQI design's largest closed-loop real part.

A run that fails (e.g. a controller without the mode it asks for) does not stop the report: its
figures and claims say so, and the command exits with status 1 after writing everything else.
"""

from __future__ import annotations

import datetime as _dt
import json
import sys
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from . import claims as _claims
from . import ensemble as _ens
from . import figures as _fig
from . import metrics as m
from .errors import ConfigError
from .runner import Outcome, default_workers, run_jobs
from .visualize import Job, draw_all

EVEN = ("even_a", "even_b", "even_c")
#: control runs: not cases of the paper, in the claims and the tables but not in the figures
CONTROL = ("even_c_equal", "even_c_loaded", "even_c_equal_loaded", "even_pd_c", "even_b_no_kc3")
BUMP = ("bump_6dof", "bump_posture")
#: the control.mode each run is meant to have
EXPECTED_MODE = {
    "even_a": 3,
    "even_b": 3,
    "even_c": 2,
    "even_c_equal": 2,
    "even_c_loaded": 2,
    "even_c_equal_loaded": 2,
    "even_pd_c": 1,
    "even_b_no_kc3": 3,
    "bump_6dof": 3,
    "bump_posture": 2,
}
MODE_NAMES = {1: "PD only", 2: "posture only", 3: "6-DoF"}
NICE = {
    "even_a": "Case A (6-DoF, K_p1, K_v1 × {scale:g} on legs II, IV, VI)",
    "even_b": "Case B (6-DoF)",
    "even_c": "Case C (posture only, K_p1, K_v1 × {scale:g} on legs II, IV, VI)",
    "even_c_equal": "control run for Case C (posture only, nominal gains)",
    "even_c_loaded": "Case C on a plant with loaded rotating links",
    "even_c_equal_loaded": "control run for Case C on a plant with loaded rotating links",
    "even_pd_c": "control run for Case C (PD only, K_p1, K_v1 × {scale:g} on legs II, IV, VI)",
    "even_b_no_kc3": "control run for Case B (6-DoF without the shank correction, K_c3 = 0)",
    "bump_6dof": "6-DoF control",
    "bump_posture": "posture control only",
}
EVEN_FIGURES = (
    "fig14_even_6dof.png",
    "fig14_even_errors.png",
    "fig15_support_legs.png",
    "fig16_rotating_angles.png",
    "fig17_fb_torques.png",
    "fig18_thigh_fb_currents.png",
    "fig19_fb_forces.png",
)
BUMP_FIGURES = ("fig22_bump_6dof.png", "fig22_bump_errors.png")
DEFAULT_DESIGN = Path("report/design.json")


def run_label(name: str, outcome: Outcome) -> str:
    """Legend label of a run; says so when its control.mode is not the one the case is about."""
    scale = outcome.parameter("controller.pd.case_a_scale", 1.0)
    label = NICE.get(name, name).format(scale=scale if scale is not None else 1.0)
    mode = outcome.parameter("controller.control.mode")
    if mode is not None and mode != EXPECTED_MODE.get(name, mode):
        label += f" -- run with control.mode = {mode} ({MODE_NAMES.get(mode, '?')})"
    return label


# ------------------------------------------------------------------------------------------------
# Runs
# ------------------------------------------------------------------------------------------------


def _json_value(value: Any) -> Any:
    if isinstance(value, (bool, int, float, str)) or value is None:
        return value
    if isinstance(value, np.generic):
        return value.item()
    return str(value)


def _outcome_record(o: Outcome) -> dict:
    return {
        "scenario": o.scenario,
        "description": o.description,
        "ok": o.ok,
        "status": o.status,
        "error": o.error,
        "csv": str(o.csv) if o.csv else None,
        "wall_time": o.wall_time,
        "stop_time": o.stop_time,
        "parameters": {r: {k: _json_value(v) for k, v in p.items()} for r, p in o.parameters.items()},
        "start_values": {r: {k: _json_value(v) for k, v in p.items()} for r, p in o.start_values.items()},
    }


def _outcome_from_record(name: str, rec: Mapping, data: np.ndarray | None) -> Outcome:
    return Outcome(
        name=name,
        scenario=rec.get("scenario", name),
        description=rec.get("description", ""),
        ok=bool(rec.get("ok")) and data is not None,
        status=rec.get("status", "ok" if rec.get("ok") else "not run"),
        error=rec.get("error"),
        data=data,
        csv=Path(rec["csv"]) if rec.get("csv") else None,
        parameters=rec.get("parameters", {}),
        start_values=rec.get("start_values", {}),
        wall_time=float(rec.get("wall_time", 0.0)),
        stop_time=rec.get("stop_time"),
    )


ENSEMBLE_TABLE = "ensemble.csv"
#: the label columns of the report's results table
ENSEMBLE_LABELS = ("run", "scenario", "scheme", "replicate", "perturbation [rad]")


def run_ensemble(
    names: Sequence[str],
    out_dir: Path,
    replicates: int,
    workers: int | None = None,
    fmus: Mapping[str, str | Path | None] | None = None,
    overrides: Iterable[tuple[str, Any]] = (),
    reuse: bool = False,
    stop: float | None = None,
    log: Callable[[str], None] = lambda s: None,
) -> tuple[dict[str, Outcome], list[dict[str, np.ndarray]], list[dict[str, Any]]]:
    """The report's runs: ``names`` under every member of the ensemble
    (:mod:`hexapod_cosim.ensemble`) -- a sweep with replicates only, through the sweep's runner
    (:mod:`hexapod_cosim.runner`), every run a row of ``out_dir/ensemble.csv``
    (:mod:`hexapod_cosim.results`).

    The nominal member (Jacobi, unperturbed) writes each run's CSV into ``out_dir`` and
    ``runs.json``; with ``reuse``, the nominal runs recorded there as successful are read back
    from their CSVs instead of being run (their rows stay in ``ensemble.csv``). Returns the
    nominal outcomes (run name -> :class:`Outcome`), one run name -> data mapping per member, the
    nominal one first (failed runs are left out of their member, and logged), and per member the
    verdicts of the claims on one run that the runner measured in the workers (the rows' claim
    cells, :func:`hexapod_cosim.results.known_verdicts`)."""
    from .results import ResultsTable, claim_keys, columns, known_verdicts
    from .runner import FmuStore, prepare
    from .table import read_csv

    out_dir.mkdir(parents=True, exist_ok=True)
    index_path = out_dir / "runs.json"
    index: dict = {}
    if index_path.is_file():
        try:
            index = json.loads(index_path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            index = {}
    members = _ens.members(replicates)
    nominal_member = _ens.Member("jacobi", 0)
    fmus = {k: v for k, v in (fmus or {}).items() if v is not None} or None
    overrides = list(overrides)
    jobs = _ens.jobs(names, members, overrides, fmus=fmus, stop=stop)
    which = {job.name: (run, member) for job, (run, member) in zip(jobs, [(r, mb) for r in names for mb in members])}
    nominal: dict[str, Outcome] = {}
    todo, reused_keys = [], set()
    store = FmuStore()
    for job in jobs:
        run, member = which[job.name]
        if member == nominal_member:
            job.csv = out_dir / f"{run}.csv"
            rec = index.get(run)
            if reuse and rec and rec.get("ok") and job.csv.is_file():
                log(f"report: {run}: reusing {job.csv}")
                nominal[run] = _outcome_from_record(run, rec, read_csv(job.csv))
                try:
                    reused_keys.add(prepare(job, store).key)
                except ConfigError:
                    pass
                continue
        todo.append(job)
    n_workers = default_workers(len(todo)) if workers is None else workers
    t0 = time.perf_counter()
    if todo:
        log(
            f"report: {len(names)} run(s) x {len(members)} members ({len(_ens.SCHEMES)} coupling schemes x "
            f"{replicates} replicate(s)): {len(todo)} co-simulations on {min(n_workers, len(todo))} worker(s)"
        )

    def done(o: Outcome) -> None:
        run, member = which[o.name]
        if not o.ok:
            log(f"report: {o.name} FAILED: {o.error}")
        elif member == nominal_member:
            log(f"report: {run}: {o.stop_time:g} s simulated in {o.wall_time:.1f} s wall time")

    header = columns(ENSEMBLE_LABELS, [k for run in names for k in claim_keys(run)])
    with ResultsTable(out_dir / ENSEMBLE_TABLE, header, keep=reused_keys.__contains__, log=log) as table:
        outcomes = run_jobs(todo, workers=n_workers, on_done=done, table=table) if todo else {}
    if todo:
        log(f"report: {len(todo)} co-simulations done in {time.perf_counter() - t0:.0f} s")
    for name, o in outcomes.items():
        run, member = which[name]
        if member == nominal_member:
            o.name = run
            nominal[run] = o
    for run in names:
        o = nominal[run]
        if not o.ok and o.csv is None:
            stale = out_dir / f"{run}.csv"
            if stale.is_file():
                stale.unlink()  # a CSV of an earlier run must not pass for this one's
        index[run] = _outcome_record(o)
    index_path.write_text(json.dumps(index, indent=1, default=str) + "\n", encoding="utf-8")

    def verdicts(runs: Iterable[Outcome]) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for o in runs:
            if o.ok:
                out.update(known_verdicts(o.row))
        return out

    data = [{run: nominal[run].data for run in names if nominal[run].ok}]
    known = [verdicts(nominal.values())]
    for member in members:
        if member == nominal_member:
            continue
        runs = {r: outcomes[_ens.job_name(r, member)] for r in names if _ens.job_name(r, member) in outcomes}
        data.append({r: o.data for r, o in runs.items() if o.ok})
        known.append(verdicts(runs.values()))
    return {run: nominal[run] for run in names}, data, known


# ------------------------------------------------------------------------------------------------
# Figures
# ------------------------------------------------------------------------------------------------


def _runs(names: Sequence[str], outcomes: Mapping[str, Outcome]) -> tuple[list[_fig.Run], str | None]:
    runs = [_fig.Run(n, outcomes[n].data, run_label(n, outcomes[n])) for n in names if n in outcomes and outcomes[n].ok]
    missing = [f"{_claims.RUN_LABELS[n]} failed" for n in names if n in outcomes and not outcomes[n].ok]
    return runs, ("missing: " + ", ".join(missing)) if missing else None


def _bump_span(outcomes: Mapping[str, Outcome]) -> tuple[float, float, str] | None:
    for name in BUMP:
        o = outcomes.get(name)
        if o is None or not o.ok or not o.parameter("plant.terrain.bump.enabled", False):
            continue
        start = o.parameter("plant.terrain.bump.start_y")
        length = o.parameter("plant.terrain.bump.length")
        if start is not None and length is not None:
            span = m.over_interval(o.data, float(start), float(length))
            if span is not None:
                return span[0], span[1], f"CoG over the bump ({NICE[name]} run)"
    return None


def even_figures(out_dir: Path, outcomes: Mapping[str, Outcome] | None) -> list[Path]:
    """Figs. 14-19 of Cases A, B, C; placeholders when they were not run (``outcomes`` None) or
    all failed."""
    if outcomes is None:
        return [
            _fig.placeholder(
                out_dir / f,
                f,
                "Even-terrain Cases A, B, C (Sec. 5.1) were not run:\n"
                "python -m hexapod_cosim report --all (make report-all)",
            )
            for f in EVEN_FIGURES
        ]
    runs, note = _runs(EVEN, outcomes)
    if not runs:
        why = "; ".join(f"{n}: {outcomes[n].error}" for n in EVEN)
        return [_fig.placeholder(out_dir / f, f, "No even-terrain run succeeded.\n" + _wrap(why)) for f in EVEN_FIGURES]
    reference_run = next((r for r in runs if r.name == "even_c"), runs[0])
    written = [
        _fig.body_dofs(
            runs,
            out_dir / "fig14_even_6dof.png",
            "Fig. 14: body 6-DoF walking on even terrain (4 cycles)",
            zero_referenced=("height",),
            differences=True,
            baseline="even_b",
            note=note,
        ),
        _fig.body_errors(
            runs,
            out_dir / "fig14_even_errors.png",
            "Fig. 14, as errors: body 6-DoF minus reference on even terrain",
            differences=True,
            baseline="even_b",
            note=note,
        ),
        _fig.support_legs(
            runs,
            out_dir / "fig15_support_legs.png",
            "Fig. 15: soles of legs III and IV in support phase, and the CoG",
            note=note,
        ),
        _fig.leg_panels(
            runs,
            out_dir / "fig16_rotating_angles.png",
            "Fig. 16: rotating angles θ_i1 on even terrain",
            "plant.leg[{i}].rotating.angle",
            "θ_i1 [rad]",
            reference="controller.leg[{i}].rotating.angle_ref",
            reference_run=reference_run,
            note=note,
        ),
        _fig.leg_panels(
            runs,
            out_dir / "fig17_fb_torques.png",
            "Fig. 17: FB torques τ_i1 of the rotating links (walking-directional control)",
            "controller.leg[{i}].rotating.fb_torque",
            "τ_i1 [N m]",
            note=note,
        ),
        _fig.leg_panels(
            runs,
            out_dir / "fig18_thigh_fb_currents.png",
            "Fig. 18: FB inputs i_ai2 of the thigh links (posture control)",
            "controller.leg[{i}].thigh.fb_current",
            "i_ai2 [A]",
            note=note,
        ),
        _fig.leg_panels(
            runs,
            out_dir / "fig19_fb_forces.png",
            "Fig. 19: FB forces F_ixy (walking-directional control)",
            "controller.leg[{i}].fb_force_xy",
            "F_ixy [N]",
            note=note,
        ),
    ]
    return written


def bump_figures(out_dir: Path, outcomes: Mapping[str, Outcome]) -> list[Path]:
    """Fig. 22 (and its error view) of the bump pair."""
    runs, note = _runs(BUMP, outcomes)
    if not runs:
        why = "; ".join(f"{n}: {outcomes[n].error}" for n in BUMP)
        return [_fig.placeholder(out_dir / f, f, "No bump run succeeded.\n" + _wrap(why)) for f in BUMP_FIGURES]
    span = _bump_span(outcomes)
    return [
        _fig.body_dofs(
            runs,
            out_dir / "fig22_bump_6dof.png",
            "Fig. 22: body 6-DoF walking over a 50 mm bump (15 cycles)",
            own_references=("height",),
            shade=span,
            note=note,
        ),
        _fig.body_errors(
            runs,
            out_dir / "fig22_bump_errors.png",
            "Fig. 22, as errors: body 6-DoF minus reference over the bump",
            shade=span,
            note=note,
        ),
    ]


def _wrap(text: str, width: int = 90) -> str:
    import textwrap

    return "\n".join(textwrap.wrap(text, width)) or text


# ------------------------------------------------------------------------------------------------
# metrics.md
# ------------------------------------------------------------------------------------------------


def _md(text: Any) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def _table(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(_md(c) for c in row) + " |" for row in rows]
    return lines


def design_section(path: Path | None) -> list[str]:
    """The closed-loop eigenvalues of every LQI design of the design JSON (`cargo xtask design`)."""
    lines = ["## LQI designs (`cargo xtask design`)", ""]
    if path is None or not path.is_file():
        lines.append(
            f"No design JSON at `{path}`: `make demo` writes it with `cargo xtask design > report/design.json`."
        )
        return lines
    try:
        design = json.loads(path.read_text(encoding="utf-8"))
        entries = [("posture", e) for e in design.get("posture", [])] + [
            ("walking", e) for e in design.get("walking", [])
        ]
    except (OSError, ValueError, AttributeError) as exc:
        lines.append(f"The design JSON `{path}` is unreadable: {exc}")
        return lines
    rows = []
    for kind, e in entries:
        try:
            eig = np.array(e["eigenvalues"], dtype=float)
            max_json = float(eig[:, 0].max())
            A, B, F = (np.array(e[k], dtype=float) for k in ("A", "B", "F"))
            max_ours = float(np.linalg.eigvals(A - B @ F).real.max())
            detail = (
                f"Kt {e['Kt']:g} N m/A"
                if "Kt" in e
                else (f"middle legs {np.degrees(e['middle_angle']):+.1f} deg" if "middle_angle" in e else "")
            )
            rows.append(
                [
                    kind,
                    e.get("name", "?"),
                    e.get("support_set", "?"),
                    detail,
                    f"{max_json:.4g}",
                    f"{max_ours:.4g}",
                    f"{e.get('riccati_residual', float('nan')):.2g}",
                    "yes" if max_json < 0 and max_ours < 0 else "NO",
                ]
            )
        except (KeyError, ValueError, IndexError, TypeError) as exc:
            rows.append(
                [kind, e.get("name", "?") if isinstance(e, dict) else "?", "", "", "-", "-", "-", f"bad entry: {exc}"]
            )
    lines.append(
        f"From `{path}`. max Re(λ): the largest real part of the closed-loop eigenvalues of "
        "A − B F, as the JSON lists them and as recomputed here from its A, B, F."
    )
    lines.append("")
    lines += _table(
        [
            "loop",
            "design",
            "support set",
            "variant",
            "max Re(λ), JSON [1/s]",
            "max Re(λ), recomputed [1/s]",
            "Riccati residual",
            "stable",
        ],
        rows,
    )
    return lines


def _extras(data: np.ndarray) -> list[tuple[str, str]]:
    """The quantities of :data:`hexapod_cosim.metrics.EXTRAS` that the table has columns for."""
    out = []
    for _, label, unit, fn in m.EXTRAS:
        value = fn(data)
        if value is not None:
            out.append((label, _claims.fmt(value, unit)))
    return out


def _number(value: float, spec: str, scale: float = 1.0) -> str:
    """``value * scale`` formatted with ``spec``, or "-" when it is not finite (nothing to measure)."""
    return format(value * scale, spec) if np.isfinite(value) else "-"


def walk_section(outcomes: Mapping[str, Outcome]) -> list[str]:
    """The walk's conditions the paper states (Sec. 2, 3, 4.4), measured from the contact in every run
    (:func:`hexapod_cosim.metrics.walk_conditions`; the nominal run, the claims give the ensemble)."""
    L = [
        "## The walk's conditions (Sec. 2, 3, 4.4)",
        "",
        "Measured from the contact (the plant's sole forces), t ≥ 5 s, nominal run. *touchdown*: a sole first "
        f"carries > {m.TOUCH_FORCE:g} N, *firm*: ≥ {m.LANDED_FORCE:g} N, in s after its swing phase ends (median / "
        f'latest; the paper: within the {m.SWITCH_INTERVAL:g} s switching interval, "after the three swinging legs '
        'land firmly"); *six loaded*: mean share of the switching intervals with all six soles firm; *3 / ≤ 2 '
        f"loaded*: share of the time with exactly three / at most two soles carrying ≥ {m.LOADED_FORCE:.3g} N (1 % "
        "of the weight); *on two*: time the two most loaded soles carry ≥ 99 % of the load; *margin*: the least "
        "signed distance of the CoG's ground projection inside the loaded soles' polygon and the share of time "
        'outside it (the paper: "certain to remain within"); *slip*: the loaded soles\' largest and 99th-percentile '
        "speed (the paper: at most 2 mm/s) and the median and largest slip per support phase (the paper: about "
        '10 mm per 5-s phase). Analysis: `docs/decisions.md`, "The walk\'s stated conditions".',
        "",
    ]
    rows = []
    for name, o in outcomes.items():
        if not o.ok:
            continue
        try:
            c = m.walk_conditions(o.data)
        except (KeyError, ValueError) as exc:
            rows.append([name, f"not measured: {exc}"] + [""] * 7)
            continue
        rows.append(
            [
                name,
                f"{_number(c['touch_median'], '+.2f')} / {_number(c['touch_latest'], '+.2f')}",
                f"{_number(c['firm_median'], '+.2f')} / {_number(c['firm_latest'], '+.2f')}",
                _number(c["six_loaded"], ".0%"),
                f"{_number(c['three_loaded'], '.0%')} / {_number(c['two_or_fewer'], '.1%')}",
                f"{_number(c['two_feet_time'], '.1f')} s",
                f"{_number(c['least_margin'], '+.1f', 1e3)} mm, {_number(c['outside'], '.1%')}",
                f"{_number(c['slip_max'], '.1f', 1e3)} / {_number(c['slip_p99'], '.1f', 1e3)}",
                f"{_number(c['slip_phase_median'], '.1f', 1e3)} / {_number(c['slip_phase_max'], '.1f', 1e3)}",
            ]
        )
    L += _table(
        [
            "run",
            "touchdown [s]",
            "firm [s]",
            "six loaded",
            "3 / ≤ 2 loaded",
            "on two",
            "margin, outside",
            "slip [mm/s] max / p99",
            "slip per phase [mm] median / max",
        ],
        rows,
    )
    return L


def _status(name: str, o: Outcome) -> str:
    if not o.ok:
        return f"FAILED: {o.error}"
    if o.status == "fell":
        return f"ran to the end, but it {o.error or 'fell'}"
    mode = o.parameter("controller.control.mode")
    if mode is not None and mode != EXPECTED_MODE.get(name, mode):
        return f"ok, but run with control.mode = {mode}: the case needs {EXPECTED_MODE[name]}"
    return "ok"


def claims_section(
    outcomes: Mapping[str, Outcome],
    members: Sequence[Mapping[str, np.ndarray]],
    known: Sequence[Mapping[str, Any]] | None = None,
) -> list[str]:
    """The claims over the ensemble ``members`` (see :func:`run_ensemble`; ``known``: the verdicts
    the runner measured, per member)."""
    n = len(members)
    L = [
        "## The paper's claims",
        "",
        "Each row quotes the paper and states the criterion (the paper gives numbers only for Case B's posture; "
        "the other thresholds are ours and say so). The closed loop is chaotic at the millimetre level, so each "
        f"claim is judged over an ensemble of {n} member(s): the coupling schemes Jacobi, Gauss-Seidel plant "
        "first and controller first, each unperturbed and with the initial yaw moved by ±1, ±2, … nrad "
        f"(`hexapod_cosim.ensemble`). **met**: it holds in at least {_ens.MET_FRACTION:.0%} of the members, "
        f"**fragile**: in {_ens.FRAGILE_FRACTION:.0%} or more, **not met**: fewer (our fractions). *measured* is "
        "the nominal run (Jacobi, unperturbed); *value* is the compared quantity's median and 5-95 % range over "
        "the ensemble.",
        "",
    ]
    missing = {n: (f"failed ({o.error})" if not o.ok else "") for n, o in outcomes.items()}
    verdicts = [
        v for v in _claims.evaluate_ensemble(members, missing, known) if all(r in outcomes for r in v.claim.runs)
    ]
    skipped = [c for c in _claims.CLAIMS if not all(r in outcomes for r in c.runs)]
    if skipped:
        L.append(
            f"The {len(skipped)} checks on the even-terrain Cases A, B, C (Sec. 5.1) are skipped: they need `--all`."
        )
        L.append("")
    counts = {s: sum(v.status == s for v in verdicts) for s in ("met", "fragile", "not met")}
    L.append(
        f"**{counts['met']} met, {counts['fragile']} fragile, {counts['not met']} not met, "
        f"{len(verdicts) - sum(counts.values())} not evaluated** (ensemble of {n})."
    )
    L.append("")
    groups: dict[str, list] = {}
    for v in verdicts:
        groups.setdefault(v.claim.quote, []).append(v)
    for quote, group in groups.items():
        L.append(
            f"### Sec. {group[0].claim.section}: {' vs '.join(_claims.RUN_LABELS[r] for r in group[0].claim.runs)}"
        )
        L.append("")
        L.append(f"> “{quote}”")
        L.append("")
        L += _table(
            ["criterion", "measured (nominal run)", "holds in", "value: median [5 %, 95 %]", "verdict"],
            [
                [
                    v.claim.criterion,
                    v.nominal.measured,
                    f"{v.n_met} of {v.n}",
                    v.spread.text(),
                    f"**{v.status}**" if v.n else v.nominal.status,
                ]
                for v in group
            ],
        )
        L.append("")
    return L


def metrics_markdown(
    outcomes: Mapping[str, Outcome],
    include_even: bool,
    design: Path | None,
    figures: Sequence[Path],
    total_wall: float,
    workers: int,
    members: Sequence[Mapping[str, np.ndarray]] | None = None,
    known: Sequence[Mapping[str, Any]] | None = None,
) -> str:
    L: list[str] = ["# Sec. 5 report: 6-DoF control of the hexapod, co-simulated", ""]
    L.append(
        f"Generated {_dt.datetime.now().isoformat(timespec='seconds')} by `python -m hexapod_cosim report"
        f"{' --all' if include_even else ''}` in {total_wall:.0f} s wall time ({workers} worker process(es))."
    )
    L.append("")
    if not include_even:
        L.append(
            "**Even terrain (Sec. 5.1, Cases A, B, C) skipped**: run `python -m hexapod_cosim report --all` "
            "(`make report-all`); figures 14-19 say so."
        )
        L.append("")
    L += ["## Runs", ""]
    rows = []
    for name, o in outcomes.items():
        rows.append(
            [
                name,
                _claims.RUN_LABELS[name],
                o.parameter("controller.control.mode", "?"),
                o.parameter("controller.pd.case_a_scale", "?"),
                o.parameter("controller.posture.Kt", "?"),
                f"{o.stop_time:g} s" if o.stop_time else "-",
                f"{o.wall_time:.1f} s",
                f"{o.stop_time / o.wall_time:.1f}x" if o.ok and o.wall_time > 0 else "-",
                _status(name, o),
            ]
        )
    L += _table(
        [
            "run",
            "case",
            "control.mode",
            "pd.case_a_scale",
            "posture.Kt [N m/A]",
            "simulated",
            "wall time",
            "real-time factor",
            "status",
        ],
        rows,
    )
    L.append("")

    L += [
        "## Tracking errors",
        "",
        f"Error = measured − reference (plant `body.*` − controller `ref.*`), over t ≥ {m.SETTLE_TIME:g} s "
        "(after the first support switch). Height is the ideal height sensor, referenced to z = 0.",
        "",
    ]
    for name, o in outcomes.items():
        L.append(f"### {name}: {run_label(name, o)}")
        L.append("")
        if not o.ok:
            L.append(f"Not available: the run failed: {o.error}")
            L.append("")
            continue
        try:
            stats = m.all_stats(o.data)
        except ValueError as exc:  # a run shorter than the settling time
            L.append(f"No statistics: {exc}.")
            L.append("")
            continue
        L += _table(
            ["DoF", "unit", "max \\|e\\|", "RMS e", "mean e", "final e"],
            [
                [d, s.unit, f"{s.max_abs:.4g}", f"{s.rms:.4g}", f"{s.mean:+.4g}", f"{s.final:+.4g}"]
                for d, s in stats.items()
            ],
        )
        L.append("")
        L += _table(["quantity", "value"], _extras(o.data))
        L.append("")

    L += walk_section(outcomes)
    L.append("")

    if members is None:
        members, known = [{n: o.data for n, o in outcomes.items() if o.ok}], None
    L += claims_section(outcomes, members, known)

    L += design_section(design)
    L.append("")
    L += ["## Files", ""]
    L += [
        f"- `{p.name}`" + ("" if include_even or p.name not in EVEN_FIGURES else " (placeholder: needs --all)")
        for p in figures
    ]
    L += [f"- `{name}.csv`" for name, o in outcomes.items() if o.ok]
    L.append("- `runs.json`: every run's scenario, parameters, start values and wall time")
    L.append(
        f"- `{ENSEMBLE_TABLE}`: one row per run of the ensemble (member, status, wall time, every metric above, "
        "the claims on the run alone), the results table of `python -m hexapod_cosim sweep`"
    )
    return "\n".join(L) + "\n"


# ------------------------------------------------------------------------------------------------
# Entry point
# ------------------------------------------------------------------------------------------------


def make_report(
    out_dir: str | Path = "report",
    include_even: bool = False,
    design: str | Path | None = None,
    workers: int | None = None,
    fmus: Mapping[str, str | Path | None] | None = None,
    overrides: Iterable[tuple[str, Any]] = (),
    reuse: bool = False,
    stop: float | None = None,
    log: Callable[[str], None] | None = None,
    replicates: int = 1,
) -> tuple[dict[str, Outcome], list[Path]]:
    """Run the cases and write CSVs, figures and ``metrics.md`` into ``out_dir``.

    The claims are judged over an ensemble of the three coupling schemes x ``replicates``
    (:mod:`hexapod_cosim.ensemble`); the CSVs and figures are the nominal run's.

    ``design``: the design JSON (default ``report/design.json``; an explicitly given file must
    exist). Returns the outcomes and the files written (figures, ``metrics.md``).
    """
    t0 = time.perf_counter()
    log = log or (lambda s: print(s, file=sys.stderr))
    out_dir = Path(out_dir)
    if design is not None and not Path(design).is_file():
        raise ConfigError(f"design JSON not found: {design} (write it with: cargo xtask design > {design})")
    design_path = Path(design) if design is not None else DEFAULT_DESIGN
    even = list(EVEN + CONTROL) if include_even else []
    names = list(BUMP) + even  # longest runs first
    n_workers = default_workers(len(names)) if workers is None else workers
    outcomes, members, known = run_ensemble(names, out_dir, replicates, workers, fmus, overrides, reuse, stop, log)
    ordered = {n: outcomes[n] for n in even + list(BUMP)}
    figures = even_figures(out_dir, ordered if include_even else None) + bump_figures(out_dir, ordered)
    pictures, failed = draw_all(picture_jobs(out_dir, ordered, list(BUMP) + list(EVEN)), n_workers, log)
    figures += [p for p in pictures if p.suffix == ".png"]
    movies = [p for p in pictures if p.suffix != ".png"]
    metrics = out_dir / "metrics.md"
    metrics.write_text(
        metrics_markdown(
            ordered, include_even, design_path, figures, time.perf_counter() - t0, n_workers, members, known
        )
        + pictures_section(movies, failed),
        encoding="utf-8",
    )
    log(f"report: wrote {metrics} and {len(figures)} figures in {time.perf_counter() - t0:.0f} s")
    return ordered, figures + movies + [metrics]


def picture_jobs(out_dir: Path, outcomes: Mapping[str, Outcome], names: Iterable[str]) -> list[Job]:
    """The stills, set-up view, animation and recording of each of ``names`` that ran."""
    jobs = []
    for name in names:
        o = outcomes.get(name)
        if o is None or not o.ok or not o.csv:
            continue
        plant = {**o.start_values.get("plant", {}), **o.parameters.get("plant", {})}
        jobs.append(
            Job(
                name,
                Path(o.csv),
                plant,
                stills=out_dir / f"fig23_{name}.png",
                setup=out_dir / f"fig20_21_{name}.png",
                animation=out_dir / f"{name}.mp4",
                recording=out_dir / f"{name}.rrd",
            )
        )
    return jobs


def pictures_section(movies: Sequence[Path], failed: Mapping[str, str]) -> str:
    lines = [f"- `{p.name}`" + (" (open with `rerun`)" if p.suffix == ".rrd" else "") for p in movies]
    lines += [f"- pictures of {name} FAILED: {why}" for name, why in failed.items()]
    return "\n".join(lines) + ("\n" if lines else "")
