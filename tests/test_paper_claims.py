"""The paper's Sec. 5 claims, asserted on full co-simulations of the scenarios in scenarios/.

Runs (module-scoped, all eight at once on two worker processes, hexapod_cosim.runner):

* Sec. 5.1, even terrain, 4 cycles (40 s), K_t = 1 N m/A: ``even_a`` (Case A: 6-DoF, K_p1/K_v1
  of legs II, IV, VI halved), ``even_b`` (Case B: 6-DoF), ``even_c`` (Case C: posture only,
  gains as in Case A), and the control run ``even_c_equal`` (Case C with the nominal gains, ours),
  both also on a plant whose load slows the rotating links (``even_c_loaded``,
  ``even_c_equal_loaded``);
* Sec. 5.2, a 50 mm bump, 15 cycles (150 s): ``bump_6dof`` and ``bump_posture``.

Errors are measured - reference (plant ``body.*`` - controller ``ref.*``) after the first support
switch, t >= 5 s (hexapod_cosim.metrics). Each threshold stands next to the sentence of the paper
it comes from; where the paper gives no number the threshold is ours and says so. The report
(``python -m hexapod_cosim report --all``) tabulates the same criteria in metrics.md.
"""

from __future__ import annotations

import numpy as np
import pytest

from hexapod_cosim import load_scenario
from hexapod_cosim import metrics as m
from hexapod_cosim.runner import Job, run_jobs

#: Claims of the paper that our reproduction does not meet (docs/reproduction.md). The tests stay
#: and are expected to fail (strict: one that starts passing fails the suite, so this list and the
#: docs get updated).
NOT_REPRODUCED = {
    "case_c_turn_from_gains": "posture-only walking turns right by about 0.01 rad with the nominal gains too "
    "(a start-up transient that follows the tripod order); halving the right legs' rotating PD gains turns our "
    "robot slightly left of that. On a plant whose load slows the rotating links they do turn it right (below)",
}

RUNS = (  # longest first
    "bump_6dof", "bump_posture", "even_a", "even_b", "even_c", "even_c_equal", "even_c_loaded", "even_c_equal_loaded",
)
T_SETTLE = m.SETTLE_TIME  # s, after the first support switch

# Sec. 5.1: "the body height amplitude remains within ±0.01 m, and the pitch and roll angles are
# within ±0.02 rad."
HEIGHT_BOUND = 0.01  # m
ANGLE_BOUND = 0.02  # rad
# Sec. 5.1, Case B: "the body control values follow the reference signals" -- no number in the
# paper; ours: the same 2 cm / 0.02 rad scale as its posture bounds.
POSITION_BOUND = 0.02  # m, |x - x_ref| and |y - y_ref|
YAW_BOUND = 0.02  # rad, |yaw - yaw_ref|


@pytest.fixture(scope="module")
def runs(fmus):
    jobs = [Job(name, name, fmus=fmus) for name in RUNS]
    return run_jobs(jobs, workers=2)


def data(runs, name: str) -> np.ndarray:
    outcome = runs[name]
    if not outcome.ok:
        pytest.fail(f"the {name} co-simulation failed: {outcome.error}", pytrace=False)
    return outcome.data


def stats(runs, name: str, dof: str) -> m.DofStats:
    return m.dof_stats(data(runs, name), dof, T_SETTLE)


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


# ------------------------------------------------------------------------------------------------
# Sec. 5.1, Case B: 6-DoF control
# ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("dof, bound", [("height", HEIGHT_BOUND), ("pitch", ANGLE_BOUND), ("roll", ANGLE_BOUND)])
def test_case_b_posture_stays_within_the_papers_bounds(runs, dof, bound):
    # "However, even though the body posture in terms of height, and pitch and roll angles
    # oscillates, the body height amplitude remains within ±0.01 m, and the pitch and roll angles
    # are within ±0.02 rad."  -> max |e| <= 0.01 m (height), 0.02 rad (pitch, roll), t >= 5 s
    s = stats(runs, "even_b", dof)
    assert s.max_abs <= bound, f"Case B: max |{dof} error| = {s.max_abs:.4g} {s.unit} (limit {bound})"


@pytest.mark.parametrize("dof, bound", [("x", POSITION_BOUND), ("y", POSITION_BOUND), ("yaw", YAW_BOUND)])
def test_case_b_follows_the_trajectory(runs, dof, bound):
    # "Next, we will consider Case B, in which it can be seen that the body control values follow
    # the reference signals due to the influence of the posture and walking directional controls."
    # -> ours: max |e| <= 0.02 m (x, y), 0.02 rad (yaw), t >= 5 s
    s = stats(runs, "even_b", dof)
    assert s.max_abs <= bound, f"Case B: max |{dof} error| = {s.max_abs:.4g} {s.unit} (limit {bound})"


# ------------------------------------------------------------------------------------------------
# Sec. 5.1, Case C: posture control only
# ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("dof, bound", [("height", HEIGHT_BOUND), ("pitch", ANGLE_BOUND), ("roll", ANGLE_BOUND)])
def test_case_c_holds_the_posture(runs, dof, bound):
    # "In Fig. 14, where the body height and the pitch and roll angles are controlled by the
    # posture control, posture variation is reduced."  -> Case B's bounds: max |e| <= 0.01 m
    # (height), 0.02 rad (pitch, roll), t >= 5 s
    s = stats(runs, "even_c", dof)
    assert s.max_abs <= bound, f"Case C: max |{dof} error| = {s.max_abs:.4g} {s.unit} (limit {bound})"


def test_case_c_turns_right(runs):
    # "However, the body turns rightward because the tracking performance of the rotating links
    # in the three right legs of the robot declines in comparison with that of the three left
    # legs."  -> ours: the mean yaw over the last cycle < -0.005 rad, a quarter of the 0.02 rad
    # scale (Cases A and B stay within ±0.0025 rad on average); yaw is positive counter-clockwise
    # seen from above, so a right turn is negative (docs/conventions.md)
    yaw_end = m.final_mean(data(runs, "even_c"), "plant.body.yaw", span=m.CYCLE)
    assert yaw_end < -0.005, f"Case C: mean yaw over the last cycle = {yaw_end:+.4g} rad, expected < -0.005 (a right turn)"


def _turn_against_control(runs, run: str, control: str) -> tuple[float, float]:
    return tuple(m.final_mean(data(runs, r), "plant.body.yaw", span=m.CYCLE) for r in (run, control))


@pytest.mark.xfail(strict=True, reason=NOT_REPRODUCED["case_c_turn_from_gains"])
def test_case_c_turn_comes_from_the_right_legs(runs):
    # "However, the body turns rightward because the tracking performance of the rotating links
    # in the three right legs of the robot declines in comparison with that of the three left
    # legs."  -> ours: against the control run (posture only, nominal gains on every leg), Case
    # C's mean yaw over the last cycle is further right by more than 0.005 rad
    yaw_c, yaw_equal = _turn_against_control(runs, "even_c", "even_c_equal")
    assert yaw_c - yaw_equal < -0.005, (
        f"mean yaw over the last cycle: Case C {yaw_c:+.4g} rad, nominal gains {yaw_equal:+.4g} rad: "
        "the halved gains do not turn the robot further right"
    )


def test_case_c_turn_comes_from_the_right_legs_when_the_load_slows_them(runs):
    # The same sentence, on a plant whose rotating links the ground's torque slows
    # (actuator.rotating_load, actuator.Kt = 1 N m/A as the motor constant of Sec. 5; not the
    # default plant): there the halved gains do turn the robot right.
    yaw_c, yaw_equal = _turn_against_control(runs, "even_c_loaded", "even_c_equal_loaded")
    assert yaw_c - yaw_equal < -0.005, (
        f"mean yaw over the last cycle, loaded rotating links: Case C {yaw_c:+.4g} rad, nominal gains "
        f"{yaw_equal:+.4g} rad"
    )


def test_case_c_y_error_grows(runs):
    # "Furthermore, the y-position error increases significantly because of the error of the
    # position to land the swing leg and due to support leg slippage."  -> ours: mean |y error|
    # over the last cycle > 1.5 x over the first cycle after the support switch (5-15 s)
    d = data(runs, "even_c")
    end = float(d["time"][-1])
    first = m.mean_abs_error(d, "y", T_SETTLE, T_SETTLE + m.CYCLE)
    last = m.mean_abs_error(d, "y", end - m.CYCLE)
    assert last > 1.5 * first, (
        f"Case C: mean |y error| {first:.4g} m (5-15 s), {last:.4g} m (last cycle): less than 1.5 x"
    )


def test_case_b_tracks_y_much_better_than_case_c(runs):
    # "Note that the tracking performance of the y-position is especially improved."
    # -> ours: RMS y error of Case B < 0.5 x Case C's, t >= 5 s
    b, c = stats(runs, "even_b", "y").rms, stats(runs, "even_c", "y").rms
    assert b < 0.5 * c, f"RMS y error: Case B {b:.4g} m, Case C {c:.4g} m (ratio {b / c:.2f}, limit 0.5)"


# ------------------------------------------------------------------------------------------------
# Sec. 5.1, Case A: 6-DoF control with the PD gains of the right rotating links halved
# ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("dof", m.DOF_NAMES)
def test_case_a_tracks_as_well_as_case_b(runs, dof):
    # "Finally, we will consider Case A, where it can be seen that the 6-DoF control shows the
    # same trajectory tracking performance as Case B."  -> ours: RMS error of Case A <= 2 x
    # Case B's, t >= 5 s; RMS errors below 0.5 mm / 0.5 mrad count as equally good
    a, b = stats(runs, "even_a", dof), stats(runs, "even_b", dof)
    limit = max(2.0 * b.rms, 0.0005)
    assert a.rms <= limit, f"RMS {dof} error: Case A {a.rms:.4g} {a.unit}, Case B {b.rms:.4g} {b.unit} (limit {limit:.4g})"


# ------------------------------------------------------------------------------------------------
# Sec. 5.2: over the bump, 6-DoF control vs posture control only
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


@pytest.mark.parametrize(
    "dof",
    ["height", "pitch", "roll"],
)
def test_bump_posture_alike_with_and_without_walking_control(runs, dof):
    # "From these figures, it can be seen that results of the body height, and pitch and roll
    # angles in the 6-DoF control are almost the same as the results for posture control alone."
    # -> ours: the RMS errors (t >= 5 s) within a factor 2 of each other, or closer than 1 mm /
    # 1 mrad
    six, posture = stats(runs, "bump_6dof", dof).rms, stats(runs, "bump_posture", dof).rms
    lo, hi = sorted((six, posture))
    assert hi <= 2.0 * lo or hi - lo <= 0.001, (
        f"RMS {dof} error on the bump: 6-DoF {six:.4g}, posture only {posture:.4g} (not within a factor 2)"
    )


@pytest.mark.parametrize("dof", ["x", "y", "yaw"])
def test_bump_deviation_grows_only_with_posture_control_alone(runs, dof):
    # "Regarding the robot's CoG position and yaw angle, it can be seen that the deviation from
    # the reference signal caused by the bump and slippage only increase in cases when posture
    # control alone is used."  -> max |e| (t >= 5 s) larger with posture only than with 6-DoF
    six, posture = stats(runs, "bump_6dof", dof), stats(runs, "bump_posture", dof)
    assert posture.max_abs > six.max_abs, (
        f"max |{dof} error| on the bump: posture only {posture.max_abs:.4g}, 6-DoF {six.max_abs:.4g} {six.unit}"
    )


@pytest.mark.parametrize(
    "dof, bound",
    [
        ("x", POSITION_BOUND),
        ("y", POSITION_BOUND),
        ("yaw", YAW_BOUND),
    ],
)
def test_bump_6dof_tracks_the_trajectory(runs, dof, bound):
    # "When 6-DoF control is utilized, the robot shows good trajectory tracking performance under
    # walking directional control."  -> ours: Case B's bounds, max |e| <= 0.02 m (x, y),
    # 0.02 rad (yaw), t >= 5 s
    s = stats(runs, "bump_6dof", dof)
    assert s.max_abs <= bound, f"bump, 6-DoF: max |{dof} error| = {s.max_abs:.4g} {s.unit} (limit {bound})"
