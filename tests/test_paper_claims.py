"""The paper's Sec. 5 claims, asserted over an ensemble of full co-simulations of the scenarios.

Runs (module-scoped, on two worker processes, or HEXAPOD_TEST_WORKERS; hexapod_cosim.runner),
each under every member of the small ensemble of CI (hexapod_cosim.ensemble: the coupling schemes
Jacobi, Gauss-Seidel plant first and controller first, x ensemble.SMALL replicates with the
initial yaw moved by nrad):

* Sec. 5.1, even terrain, 4 cycles (40 s), K_t = 1 N m/A: ``even_a`` (Case A: 6-DoF, K_p1/K_v1
  of legs II, IV, VI halved), ``even_b`` (Case B: 6-DoF), ``even_c`` (Case C: posture only,
  gains as in Case A), and the control run ``even_c_equal`` (Case C with the nominal gains, ours),
  both also on a plant whose load slows the rotating links (``even_c_loaded``,
  ``even_c_equal_loaded``), and the control runs ``even_pd_c`` (PD only, Case C's gains) and
  ``even_b_no_kc3`` (Case B without the shank correction, K_c3 = 0), ours;
* Sec. 5.2, a 50 mm bump, 15 cycles (150 s): ``bump_6dof`` and ``bump_posture``.

Errors are measured - reference (plant ``body.*`` - controller ``ref.*``) after the first support
switch, t >= 5 s (hexapod_cosim.metrics). The claims, each with the sentence of the paper it comes
from and its criterion (the paper's number, or ours and why), are hexapod_cosim.claims.CLAIMS,
the one table the report (``python -m hexapod_cosim report --all``, a larger ensemble) uses too.
A claim passes when its ensemble verdict is "met" (it holds in >= 90 % of the members).
"""

from __future__ import annotations

import os

import numpy as np
import pytest
from hexapod_cosim import claims, load_scenario
from hexapod_cosim import ensemble as ens
from hexapod_cosim import metrics as m
from hexapod_cosim.runner import run_jobs

#: Claims whose ensemble verdict is not "met" (docs/reproduction.md), with the measured reason
#: (the CI ensemble: 3 coupling schemes x 2 replicates, reduced engine at the default 1 ms step,
#: re-measured 2026-12-25 when the default step moved from 0.5 ms: every verdict and every member count
#: is the same at both steps; 40 met, 2 fragile, 32 not met of 74). The tests stay and are expected to
#: fail (strict: one that starts passing fails the suite, so this table and the docs get updated).
_LAG = (
    "the joints lag their ramp references by a/(b K_p) = 0.35-0.54 s (Eq. 22 on Table 1's G(s)), "
    "and the swing reference reaches the ground as the swing phase ends (docs/decisions.md)"
)
_EQUAL = "0 of 6: Case B's and Case C's RMS posture errors are equal to 1 %"
NOT_REPRODUCED: dict[str, str] = {
    "C.turns_right": "fragile, 4 of 6 members: mean yaw over the last cycle -4.8 to -5.7 mrad against -5 mrad",
    "C.turn_from_gains": "0 of 6: posture-only walking turns right with the nominal gains too (-2.4 mrad); the "
    "halved gains add -2.5 to -3.2 mrad, less than 5 mrad: self-locking joints are delayed, not shortened, by "
    "a halved gain. On the loaded-rotating-link plant the claim is met",
    "C.y_grows": "0 of 6: Case C's mean |y error| grows 1.16-1.17x (6.2-6.3 -> 7.2-7.4 mm), not 1.5x",
    "C.x_grows": "0 of 6: Case C's mean |x error| falls from 1.0 to 0.63-0.76 mm after the start-up transient",
    "C.yaw_grows": "0 of 6: Case C's mean |yaw error| goes from 5.6-5.8 to 4.8-5.7 mrad (ratio 0.87-0.99): the "
    "turn is made in the first support phase",
    "B.oscillates_more.height": _EQUAL,
    "B.oscillates_more.pitch": _EQUAL,
    "B.oscillates_more.roll": _EQUAL,
    "B.fig19": "0 of 6: leg III's RMS F_xy is 0.92 of leg IV's (0.023-0.024 vs 0.025-0.027 N)",
    "A.fig17.leg4": "0 of 6: tau_41 is +0.033 to +0.049 N m above Case B's, not below",
    "A.fig17.leg6": "0 of 6: tau_61 is +0.055 to +0.065 N m above Case B's, not below",
    "A.fig17.leg5": "0 of 6: tau_51 is -0.013 to -0.016 N m below Case B's, not above",
    "gait.touches_down.even_b": "0 of 6: first contact (> 1 N) 1.15-1.17 s (median) after the swing phase, latest "
    "1.28-1.29 s: the sole is still 33 mm above the ground when its swing phase ends and touches down as the other "
    "tripod lifts; " + _LAG,
    "gait.touches_down.bump_6dof": "0 of 6: median first contact 0.18-0.19 s before the phase ends, latest 1.32-1.33 "
    "s after: " + _LAG,
    "gait.touches_down.bump_posture": "0 of 6: median first contact 0.18-0.19 s before the phase ends, latest "
    "1.31-1.32 s after: " + _LAG,
    "A.fig16.leg1": "0 of 6: leg I's rotating angle in Case A leads Case B's by 51-58 ms (advanced, not delayed)",
    "A.fig16.leg5": "fragile, 4 of 6: leg V's rotating angle in Case A follows Case B's by 9.8-11.9 ms, at the 10 ms "
    "floor",
    "A.fig16.leg2": "0 of 6: leg II is delayed by 315-329 ms, not advanced: its halved K_p1 doubles the ramp lag "
    "a/(b K_p1) from 0.35 s to 0.70 s, and the walking control's correction takes back only 0.03 s",
    "A.fig16.leg6": "0 of 6: leg VI is delayed by 246-255 ms, not advanced (the halved K_p1's ramp lag, as leg II)",
    "C.posture_reduced.roll": "0 of 6: PD only with Case C's gains has 1.08x Case C's RMS roll error (0.435-0.438 vs "
    "0.402-0.404 mrad), below our 1.1x; height (1.63-1.75x) and pitch (1.15-1.16x) are reduced",
    "B.shank_reduces_x": "0 of 6: without the shank correction the RMS x error is 1.08-1.09x Case B's (0.736-0.758 "
    "vs 0.683-0.698 mm): reduced in every member, but by less than our 10 %",
    "gait.lands_firmly.even_b": "0 of 6: soles land 1.15-1.17 s (median) after the swing phase, latest 1.28-1.29 s: "
    + _LAG,
    "gait.lands_firmly.bump_6dof": "0 of 6: median landing 0.18-0.19 s before the phase ends, latest 1.32-1.33 s "
    "after: " + _LAG,
    "gait.lands_firmly.bump_posture": "0 of 6: median landing 0.18-0.19 s before the phase ends, latest 1.31-1.32 s "
    "after: " + _LAG,
    "gait.six_loaded.even_b": "0 of 6: the six soles are never loaded together; stiff contacts (4e5 N/m per sole) "
    "and mm-level leg-length differences let the landing tripod lift the other",
    "gait.six_loaded.bump_6dof": "0 of 6: the six soles are loaded together for less than 1 % of the intervals",
    "gait.six_loaded.bump_posture": "0 of 6: the six soles are loaded together for less than 1 % of the intervals",
    "gait.static_stability.bump_6dof": "0 of 6: outside the loaded soles' polygon 13 % of the time (down to -0.19 to "
    "-0.49 m): two feet carry the robot while a third stands on the bump's edge or in the air",
    "gait.static_stability.bump_posture": "0 of 6: outside the loaded soles' polygon 13-15 % of the time (down to "
    "-0.13 to -0.51 m)",
    "slip.speed": "0 of 6: loaded soles slip at up to 6.7-8.7 mm/s (99th percentile 4.2-4.4 mm/s), 3-4x the paper's "
    "2 mm/s",
    "slip.per_phase": "0 of 6: 2.8-3.0 mm per support phase (median), below the paper's approximately 10 mm",
    "A.same.yaw": "0 of 6: Case A's RMS yaw error is 2.09-2.20x Case B's against 2x (1.66-1.68 vs 0.75-0.80 mrad); "
    "fragile at 1.89-2.02x before the contact solve's line search (2026-12-20) solved the landings it had left "
    "unconverged: the verdict sits at the threshold",
    "bump.steady.bump_6dof.x": "0 of 6: the 6-DoF x error grows 4.6-5.1x from the bump on (3 -> 14-15 mm), peaking "
    "just after the height-reference steps",
    "bump.steady.bump_6dof.yaw": "0 of 6: the 6-DoF yaw error grows 2.2-2.4x from the bump on (5.4 -> 12-13 mrad)",
}

RUNS = (  # longest first
    "bump_6dof",
    "bump_posture",
    "even_c_loaded",
    "even_c_equal_loaded",
    "even_a",
    "even_b",
    "even_c",
    "even_c_equal",
    "even_pd_c",
    "even_b_no_kc3",
)
T_SETTLE = m.SETTLE_TIME  # s, after the first support switch
HEIGHT_BOUND = claims.HEIGHT_BOUND  # m, Sec. 5.1: "the body height amplitude remains within ±0.01 m"
MEMBERS = ens.members(ens.SMALL)
#: worker processes for the ensemble (HEXAPOD_TEST_WORKERS, default 2: the CI machine's cores)
WORKERS = int(os.environ.get("HEXAPOD_TEST_WORKERS", "2"))


@pytest.fixture(scope="module")
def ensemble(fmus):
    outcomes = run_jobs(ens.jobs(RUNS, MEMBERS, fmus=fmus), workers=WORKERS)
    failed = {k: o.error for k, o in outcomes.items() if not o.ok}
    assert not failed, f"co-simulations failed: {failed}"
    return ens.by_member(outcomes, RUNS, MEMBERS)


@pytest.fixture(scope="module")
def runs(ensemble):
    """The nominal member's runs (Jacobi, unperturbed)."""
    return ensemble[ens.Member("jacobi", 0)]


@pytest.fixture(scope="module")
def verdicts(ensemble):
    members = [{r: o.data for r, o in runs.items()} for runs in ensemble.values()]
    return {v.claim.key: v for v in claims.evaluate_ensemble(members)}


def data(runs, name: str) -> np.ndarray:
    outcome = runs[name]
    if not outcome.ok:
        pytest.fail(f"the {name} co-simulation failed: {outcome.error}", pytrace=False)
    return outcome.data


# ------------------------------------------------------------------------------------------------
# The scenarios are the paper's
# ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "name, mode, scale, cycles, stop",
    [
        # "The red solid lines (Case A) indicate the results of 6-DoF control in a situation where
        # PD gains (K_p1, K_v1) of the rotating links in Legs II, IV, and VI change to 0.5 times"
        ("even_a", 3, 0.5, 4, 40.0),
        # "the blue dashed lines (Case B) indicate the results for 6-DoF control"
        ("even_b", 3, 1.0, 4, 40.0),
        # "The green dash-dotted lines (Case C) indicate the results of the posture control with
        # PD gain changes as in Case A. For case C, we do not apply the walking directional control."
        ("even_c", 2, 0.5, 4, 40.0),
        # ours: the control run for Case C's explanation, Case C with the nominal gains
        ("even_c_equal", 2, 1.0, 4, 40.0),
        # ours: both again on a plant whose load slows the rotating links
        ("even_c_loaded", 2, 0.5, 4, 40.0),
        ("even_c_equal_loaded", 2, 1.0, 4, 40.0),
        # ours: PD only with Case C's gains (Case C's posture "is reduced" against it), and Case B
        # without the shank correction (its x error "is reduced by the FB control input of the shank")
        ("even_pd_c", 1, 0.5, 4, 40.0),
        ("even_b_no_kc3", 3, 1.0, 4, 40.0),
        # "the total walking cycle is 15 cycles, and the total walking time is 150 s"
        ("bump_6dof", 3, 1.0, 15, 150.0),
        ("bump_posture", 2, 1.0, 15, 150.0),
    ],
)
def test_scenario_is_the_papers(name, mode, scale, cycles, stop):
    s = load_scenario(name)
    c, p = s.parameters["controller"], s.parameters["plant"]
    assert c["control.mode"] == mode
    assert c.get("pd.case_a_scale", 1.0) == scale
    # Sec. 5: "the influence of the interference was increased to K_t = 1 Nm/A"
    assert c["posture.Kt"] == 1.0
    assert c["gait.cycles"] == cycles and s.stop == stop
    # Table 2's K_c3 but in the control run without the shank correction
    kc3 = c.get("correction.Kc3", 0.035)
    assert kc3 < 1e-6 if name == "even_b_no_kc3" else kc3 == 0.035
    # the loaded-rotating-link plant only where the name says so
    assert p.get("actuator.rotating_load", False) is name.endswith("_loaded")
    bump = name.startswith("bump")
    assert p["terrain.bump.enabled"] is bump
    if bump:
        # "The bump height is 50 mm."; the same bump on both FMUs
        assert p["terrain.bump.height"] == 0.05
        for key in ("terrain.bump.enabled", "terrain.bump.start_y", "terrain.bump.length"):
            assert c[key] == p[key], key
        # "when the robot's CoG travels over the bump, 0.04 m is added to the reference of the body height"
        assert c["gait.bump_height_offset"] == 0.04


def test_runs_cover_the_whole_time(runs):
    for name in RUNS:
        d = data(runs, name)
        assert d["time"][-1] == pytest.approx(load_scenario(name).stop), name
        bad = [c for c in d.dtype.names if not np.all(np.isfinite(d[c]))]
        assert not bad, f"{name}: non-finite values in {bad[:5]}"


def test_every_member_ran_every_scenario(ensemble):
    assert len(ensemble) == len(ens.SCHEMES) * ens.SMALL
    for member, runs in ensemble.items():
        assert set(runs) == set(RUNS), member


# ------------------------------------------------------------------------------------------------
# Sec. 5.1 and 5.2: every claim of hexapod_cosim.claims, judged over the ensemble
# ------------------------------------------------------------------------------------------------


def _claim_param(claim):
    marks = [pytest.mark.xfail(strict=True, reason=NOT_REPRODUCED[claim.key])] if claim.key in NOT_REPRODUCED else []
    return pytest.param(claim.key, marks=marks, id=claim.key)


@pytest.mark.parametrize("key", [_claim_param(c) for c in claims.CLAIMS])
def test_claim_is_met_over_the_ensemble(verdicts, key):
    v = verdicts[key]
    assert v.status == "met", (
        f"{v.claim.criterion}: holds in {v.n_met} of {v.n} members ({v.status}); value median and 5-95 %: "
        f"{v.spread.text()}; nominal run: {v.nominal.measured}"
    )


# ------------------------------------------------------------------------------------------------
# Sec. 5.2: the height reference over the bump
# ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["bump_6dof", "bump_posture"])
def test_bump_raises_the_height_reference_and_the_body_follows(runs, name):
    # "when the robot's CoG travels over the bump, 0.04 m is added to the reference of the body
    # height" and "the robot is controlled in accordance with the reference signals, both when
    # climbing up and coming down from the bump"  -> ours: while the CoG is well inside the bump
    # (y from start + 0.15 m to end - 0.15 m), ref.height = start value + 0.04 m and the mean
    # height error is within the 0.01 m of Sec. 5.1
    d = data(runs, name)
    start, length = 0.425, 0.7  # m, scenarios/bump_*.toml
    y = d["plant.body.y"]
    inside = (y >= start + 0.15) & (y <= start + length - 0.15)
    assert inside.any(), f"{name}: the CoG never got over the bump (final y {y[-1]:.3f} m)"
    ref0 = d["controller.ref.height"][0]
    assert np.allclose(d["controller.ref.height"][inside], ref0 + 0.04, atol=1e-6), f"{name}: ref.height on the bump"
    mean_error = float(np.mean(m.error(d, "height")[inside]))
    assert abs(mean_error) <= HEIGHT_BOUND, f"{name}: mean height error on the bump {mean_error:+.4g} m"
