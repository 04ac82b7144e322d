"""The two plant engines cross-validated by ensembles (issue 15, docs/decisions.md "Plant engines").

A single trajectory of the walking robot is chaotic at the millimetre level, so the reduced
floating-base engine (physics.engine = 1, the default) and rapier3d (2, the reference) are not
compared CSV against CSV but by the distributions of the report's metrics over an ensemble: the
three coupling schemes (Jacobi, Gauss-Seidel plant first, controller first), the same members for
both engines: unperturbed in the suite, and with 6 replicates each (18 members, the issue's
N >= 16) in `make cross-validate` (HEXAPOD_ENGINES_REPLICATES=6). The metrics, tolerances and
the criterion (written before the comparison was run) are in ``crossval.py``. Both engines run
at physics.step = 1 ms here (the same step for both; the reduced engine's convergence in the
step is the step study of docs/decisions.md).
"""

from __future__ import annotations

import crossval as cv
import pytest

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
if cv.REPLICATES not in APART:
    raise ValueError(f"HEXAPOD_ENGINES_REPLICATES: measured verdicts exist for {sorted(APART)}, not {cv.REPLICATES}")


@pytest.mark.parametrize("scenario", cv.xfail_params(cv.SCENARIOS, APART[cv.REPLICATES]))
def test_the_engines_ensembles_overlap(engine_ensembles, scenario):
    apart = cv.apart(scenario, ("reduced", engine_ensembles("reduced")), ("rapier", engine_ensembles("rapier")))
    assert not apart, f"{scenario}: the engines' ensembles do not overlap in " + "; ".join(apart)
