"""The engines' cross-validation by ensembles: the metrics, their tolerances and the criterion,
shared by ``test_engines.py`` (reduced against rapier) and ``test_engines_mujoco.py`` (reduced
against MuJoCo's body in the same closed loop).

Criterion (ours, written before the first comparison was run, issue 15): for every metric, the
two ensembles' ranges [min, max], each widened by the metric's tolerance, overlap. The
tolerances are the resolution at which the paper's claims are judged: 1 mm for positions and
heights, 1 mrad for angles, 2 mm/s (the paper's "maximum slip velocity … 0.002 m/s") for slip
speeds, 2 mm per cycle for the advance, 0.01 mm for the static sinking (a tenth of it), 0.01 mm
and 0.1 mrad for the standing robot's height and tilt.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence

import numpy as np
from hexapod_cosim import ensemble as ens
from hexapod_cosim import metrics as m

SCENARIOS = ("bump_6dof", "even_b", "walk_pd", "stand")  # longest first
#: physics.engine codes of the plant
ENGINES = {"reduced": 1, "rapier": 2}
#: the physics step of every engine in the cross-validation (the same for all; the reduced
#: engine's convergence in the step is the step study of docs/decisions.md)
PHYSICS_STEP = 1e-3
#: replicates per coupling scheme: 1 in the suite (the three schemes, unperturbed: the small
#: ensemble of CI); `make cross-validate` sets 6, the issue's N >= 16 (18 members)
REPLICATES = int(os.environ.get("HEXAPOD_ENGINES_REPLICATES", "1"))
MEMBERS = ens.members(REPLICATES)

MM, MRAD = 1e-3, 1e-3

#: scenario -> member label -> result table
Ensemble = Mapping[str, Mapping[str, np.ndarray]]


#: a sole carries load above this normal force (N)
LOADED_FORCE = 1.0


def _loaded_slip(d: np.ndarray) -> np.ndarray:
    """Slip speeds of soles that carry load (> LOADED_FORCE), t >= 5 s, all legs pooled (m/s)."""
    w = d[m.window(d)]
    speeds = [w[f"plant.leg[{i}].foot.slip_speed"][w[f"plant.leg[{i}].foot.force"] > LOADED_FORCE] for i in range(1, 7)]
    return np.concatenate(speeds)


def walk_metrics(d: np.ndarray) -> dict[str, tuple[float, float]]:
    """metric -> (value, tolerance) of a walking run."""
    w = d[m.window(d)]
    cycles = (d["time"][-1] - d["time"][0]) / m.CYCLE
    out = {
        "mean height": (float(np.mean(w["plant.body.height"])), 1 * MM),
        "advance per cycle": (float((d["plant.body.y"][-1] - d["plant.body.y"][0]) / cycles), 2 * MM),
        "slip speed p99 (loaded soles)": (float(np.percentile(_loaded_slip(d), 99)), 2 * MM),
    }
    for dof in m.DOF_NAMES:
        unit = m.DOF_UNITS[dof]
        out[f"RMS {dof} error"] = (m.dof_stats(d, dof).rms, MM if unit == "m" else MRAD)
    return out


def stand_metrics(d: np.ndarray) -> dict[str, tuple[float, float]]:
    sink = float(np.mean([d[f"plant.leg[{i}].foot.penetration"][-1] for i in range(1, 7)]))
    return {
        "static sinking (mean of the feet's deepest points)": (sink, 0.01 * MM),
        "height at 10 s": (float(d["plant.body.height"][-1]), 0.01 * MM),
        "pitch at 10 s": (float(d["plant.body.pitch"][-1]), 0.1 * MRAD),
        "roll at 10 s": (float(d["plant.body.roll"][-1]), 0.1 * MRAD),
    }


def values(runs: Mapping[str, np.ndarray], scenario: str) -> tuple[dict[str, list[float]], dict[str, float]]:
    """Per metric of ``scenario``: the values over the members' runs, and the tolerance."""
    pick = stand_metrics if scenario == "stand" else walk_metrics
    out: dict[str, list[float]] = {}
    tolerance: dict[str, float] = {}
    for d in runs.values():
        for k, (v, tol) in pick(d).items():
            out.setdefault(k, []).append(v)
            tolerance[k] = tol
    return out, tolerance


def apart(scenario: str, first: tuple[str, Ensemble], second: tuple[str, Ensemble]) -> list[str]:
    """The metrics of ``scenario`` whose widened ranges do not overlap between two named
    ensembles (an empty list: the criterion holds)."""
    (name_a, ens_a), (name_b, ens_b) = first, second
    a_values, tol = values(ens_a[scenario], scenario)
    b_values, _ = values(ens_b[scenario], scenario)
    out = []
    for k in a_values:
        a, b = np.array(a_values[k]), np.array(b_values[k])
        if ens.range_gap(a, b) > tol[k]:
            out.append(
                f"{k}: {name_a} [{a.min():.4g}, {a.max():.4g}], {name_b} [{b.min():.4g}, {b.max():.4g}] "
                f"(tolerance {tol[k]:g})"
            )
    return out


def plant_ensemble(
    engine: str, fmus: Mapping, scenarios: Sequence[str] = SCENARIOS
) -> dict[str, dict[str, np.ndarray]]:
    """Every scenario x member with the plant's engine ``engine`` at :data:`PHYSICS_STEP`."""
    from hexapod_cosim.runner import run_jobs

    overrides = [("plant.physics.engine", ENGINES[engine]), ("plant.physics.step", PHYSICS_STEP)]
    outcomes = run_jobs(ens.jobs(scenarios, MEMBERS, overrides, fmus=fmus), workers=2)
    failed = {k: o.error for k, o in outcomes.items() if not o.ok}
    assert not failed, f"{engine} runs failed: {failed}"
    return {s: {mb.label: outcomes[ens.job_name(s, mb)].data for mb in MEMBERS} for s in scenarios}


def xfail_params(cases: Sequence, known_apart: Mapping) -> list:
    """pytest params of ``cases`` (a value each, or a tuple of values for several argument
    names), those in ``known_apart`` strict xfails with its reason."""
    import pytest

    return [
        pytest.param(
            *(c if isinstance(c, tuple) else (c,)), marks=pytest.mark.xfail(strict=True, reason=known_apart[c])
        )
        if c in known_apart
        else c
        for c in cases
    ]


def _mujoco_run(
    scenario: str, scheme: str, overrides: list, stick_damping: bool, fmus: dict
) -> tuple[np.ndarray, float]:
    import mujoco_plant  # scripts/mujoco_plant.py (on sys.path: see mujoco_ensemble)

    result, tracking = mujoco_plant.run(scenario, scheme, overrides, stick_damping, fmus=fmus)
    return result.data, tracking


def mujoco_ensemble(
    fmus: Mapping, stick_damping: bool, scenarios: Sequence[str] = SCENARIOS, workers: int = 2
) -> tuple[dict[str, dict[str, np.ndarray]], float]:
    """Every scenario x member with MuJoCo's body (scripts/mujoco_plant.py) at
    :data:`PHYSICS_STEP`, and the largest servo error over all runs (rad). The runs go to
    ``workers`` spawned processes."""
    import multiprocessing
    import sys
    from concurrent.futures import ProcessPoolExecutor
    from pathlib import Path

    scripts = str(Path(__file__).resolve().parents[1] / "scripts")
    if scripts not in sys.path:
        sys.path.insert(0, scripts)  # spawned workers get the parent's sys.path
    overrides = [("plant.physics.step", PHYSICS_STEP)]
    futures = {}
    with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        for s in scenarios:
            base = ens.base_yaw(s, overrides)
            for mb in MEMBERS:
                args = (s, mb.scheme, overrides + mb.overrides(base), stick_damping, dict(fmus))
                futures[s, mb.label] = pool.submit(_mujoco_run, *args)
        out: dict[str, dict[str, np.ndarray]] = {s: {} for s in scenarios}
        worst = 0.0
        for (s, label), future in futures.items():
            out[s][label], tracking = future.result()
            worst = max(worst, tracking)
    return out, worst
