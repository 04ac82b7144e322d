"""The two plant engines cross-validated by ensembles (issue 15, docs/decisions.md "Plant engines").

A single trajectory of the walking robot is chaotic at the millimetre level, so the reduced
floating-base engine (physics.engine = 1, the default) and rapier3d (2, the reference) are not
compared CSV against CSV but by the distributions of the report's metrics over an ensemble: the
three coupling schemes (Jacobi, Gauss-Seidel plant first, controller first), the same members for
both engines: unperturbed in the suite, and with 6 replicates each (18 members, the issue's
N >= 16) in `make cross-validate` (HEXAPOD_ENGINES_REPLICATES=6). Criterion (ours, written
before the comparison was run): for every metric, the two
ensembles' ranges [min, max], each widened by the metric's tolerance, overlap. The tolerances are
the resolution at which the paper's claims are judged: 1 mm for positions and heights, 1 mrad for
angles, 2 mm/s (the paper's "maximum slip velocity … 0.002 m/s") for slip speeds, 2 mm per cycle
for the advance, 0.01 mm for the static sinking (a tenth of it). Both engines run at
physics.step = 1 ms here (the same step for both; the reduced engine's convergence in the step is
the step study of docs/decisions.md).
"""

from __future__ import annotations

import os

import numpy as np
import pytest
from hexapod_cosim import ensemble as ens
from hexapod_cosim import metrics as m
from hexapod_cosim.runner import run_jobs

SCENARIOS = ("bump_6dof", "even_b", "walk_pd", "stand")  # longest first
ENGINES = {"reduced": 1, "rapier": 2}
#: replicates per coupling scheme: 1 in the suite (the three schemes, unperturbed: the small
#: ensemble of CI); `make cross-validate` sets 6, the issue's N >= 16 (18 members)
REPLICATES = int(os.environ.get("HEXAPOD_ENGINES_REPLICATES", "1"))
MEMBERS = ens.members(REPLICATES)

MM, MRAD = 1e-3, 1e-3


def _loaded_slip(d: np.ndarray) -> np.ndarray:
    """Slip speeds of soles that carry load (> 1 N), t >= 5 s, all legs pooled (m/s)."""
    w = d[m.window(d)]
    speeds = [w[f"plant.leg[{i}].foot.slip_speed"][w[f"plant.leg[{i}].foot.force"] > 1.0] for i in range(1, 7)]
    return np.concatenate(speeds)


def _walk_metrics(d: np.ndarray) -> dict[str, tuple[float, float]]:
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


def _stand_metrics(d: np.ndarray) -> dict[str, tuple[float, float]]:
    sink = float(np.mean([d[f"plant.leg[{i}].foot.penetration"][-1] for i in range(1, 7)]))
    return {
        "static sinking (mean of the feet's deepest points)": (sink, 0.01 * MM),
        "height at 10 s": (float(d["plant.body.height"][-1]), 0.01 * MM),
        "pitch at 10 s": (float(d["plant.body.pitch"][-1]), 0.1 * MRAD),
        "roll at 10 s": (float(d["plant.body.roll"][-1]), 0.1 * MRAD),
    }


@pytest.fixture(scope="module")
def ensembles(fmus):
    jobs = []
    for engine, code in ENGINES.items():
        for job in ens.jobs(
            SCENARIOS, MEMBERS, [("plant.physics.engine", code), ("plant.physics.step", 1e-3)], fmus=fmus
        ):
            job.name = f"{engine}:{job.name}"
            jobs.append(job)
    outcomes = run_jobs(jobs, workers=2)
    failed = {k: o.error for k, o in outcomes.items() if not o.ok}
    assert not failed, f"runs failed: {failed}"
    return outcomes


def _values(ensembles, engine: str, scenario: str) -> tuple[dict[str, list[float]], dict[str, float]]:
    pick = _stand_metrics if scenario == "stand" else _walk_metrics
    values: dict[str, list[float]] = {}
    tolerance: dict[str, float] = {}
    for member in MEMBERS:
        d = ensembles[f"{engine}:{ens.job_name(scenario, member)}"].data
        for k, (v, tol) in pick(d).items():
            values.setdefault(k, []).append(v)
            tolerance[k] = tol
    return values, tolerance


#: Scenarios whose ensembles do not overlap, per ensemble size, with the measured reason: strict
#: xfails. Measured 2026-12-24 with the reference's reaction to the joints' rates (free flight:
#: hexapod-plant/tests/free_flight.rs); docs/decisions.md, "Plant engines".
_WALK_PD = (
    "PD walking has no feedback on x and yaw, so their drift is the contact's open-loop response: RMS yaw "
    "reduced 2.53-2.57 mrad vs rapier 7.6-8.7 mrad over the three unperturbed members (rapier's per-axis PGS friction and its unconverged solve, "
    "each measured; its walk_pd moves by more than the tolerances with its own solver settings); MuJoCo, with "
    "an exact friction cone, overlaps the reduced engine on the same trajectories (tests/test_engines_mujoco.py)"
)
_BUMP = (
    "on the bump the reference's RMS y error is %s, the reduced engine's 2.11-2.20 mm: apart by 1.1 mm against "
    "the 1 mm tolerance, every other metric overlapping"
)
APART = {
    1: {
        "walk_pd": _WALK_PD,
        "bump_6dof": _BUMP % "3.3-5.0 mm",
        "even_b": "RMS yaw error reduced 0.75-0.80 mrad vs rapier 1.90-2.61 mrad: apart by 1.10 mrad against the "
        "1 mrad tolerance over the three unperturbed members (the 18-member ensemble overlaps)",
    },
    6: {"walk_pd": _WALK_PD, "bump_6dof": _BUMP % "3.3-18.4 mm (one member far off)"},
}
if REPLICATES not in APART:
    raise ValueError(f"HEXAPOD_ENGINES_REPLICATES: measured verdicts exist for {sorted(APART)}, not {REPLICATES}")


@pytest.mark.parametrize(
    "scenario",
    [
        pytest.param(s, marks=pytest.mark.xfail(strict=True, reason=APART[REPLICATES][s]))
        if s in APART[REPLICATES]
        else s
        for s in SCENARIOS
    ],
)
def test_the_engines_ensembles_overlap(ensembles, scenario):
    reduced, tol = _values(ensembles, "reduced", scenario)
    rapier, _ = _values(ensembles, "rapier", scenario)
    apart = []
    for k in reduced:
        a, b = np.array(reduced[k]), np.array(rapier[k])
        if ens.range_gap(a, b) > tol[k]:
            apart.append(
                f"{k}: reduced [{a.min():.4g}, {a.max():.4g}], rapier [{b.min():.4g}, {b.max():.4g}] (tolerance {tol[k]:g})"
            )
    assert not apart, f"{scenario}: the engines' ensembles do not overlap in " + "; ".join(apart)
