"""The Sec. 5 report machinery: scenario files, the bump check, metrics, claims, figures, the
parallel runner and ``python -m hexapod_cosim report`` end to end (a short run on the real FMUs).

Most tests use small synthetic result tables, so they are fast and independent of the
controller's performance; test_paper_claims.py holds the claims on full co-simulations.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from conftest import REPO
from hexapod_cosim import ConfigError, load_scenario
from hexapod_cosim import claims as cl
from hexapod_cosim import ensemble as ens
from hexapod_cosim import figures as fg
from hexapod_cosim import metrics as m
from hexapod_cosim import report as rp
from hexapod_cosim.results import read_table
from hexapod_cosim.runner import Job, Outcome, run_jobs
from hexapod_cosim.scenario import check_bump_in_run, parse_scenario
from hexapod_cosim.table import read_csv

#: the scenario files (scenarios/sweep_*.toml are sweep specs, tests/test_sweep.py)
SCENARIOS = sorted(p.stem for p in (REPO / "scenarios").glob("*.toml") if not p.stem.startswith("sweep_"))


# ------------------------------------------------------------------------------------------------
# Scenario files and the bump check
# ------------------------------------------------------------------------------------------------


def test_the_report_scenarios_exist():
    assert {"even_a", "even_b", "even_c", "bump_6dof", "bump_posture", "walk_pd", "stand"} <= set(SCENARIOS)


@pytest.mark.parametrize("name", SCENARIOS)
def test_scenario_parses_and_says_what_it_is(name):
    s = load_scenario(name)
    assert s.description and s.stop > 0


def test_scenario_with_two_different_bumps_is_refused():
    data = {
        "stop": 1.0,
        "parameters": {
            "plant": {"terrain.bump.enabled": True, "terrain.bump.start_y": 0.4},
            "controller": {"terrain.bump.enabled": True, "terrain.bump.start_y": 0.5},
        },
    }
    with pytest.raises(ConfigError, match="terrain.bump.start_y"):
        parse_scenario(data, "two_bumps")


class _FakeFmu:
    """What check_bump_in_run reads of an Fmu: variables, start values, path."""

    def __init__(self, starts: dict):
        self.variables = dict.fromkeys(starts)
        self._starts = starts
        self.path = Path("fake.fmu")

    def start_value(self, name):
        return self._starts[name]


PLANT_STARTS = {
    "terrain.bump.enabled": False,
    "terrain.bump.height": 0.05,
    "terrain.bump.start_y": 0.425,
    "terrain.bump.length": 0.7,
    "terrain.bump.width": 2.0,
}
CONTROLLER_STARTS = {"terrain.bump.enabled": False, "terrain.bump.start_y": 0.425, "terrain.bump.length": 0.7}


def _master(plant: dict, controller: dict, controller_starts=CONTROLLER_STARTS):
    return SimpleNamespace(
        fmus={"plant": _FakeFmu(PLANT_STARTS), "controller": _FakeFmu(controller_starts)},
        parameters={"plant": plant, "controller": controller},
    )


def test_bump_check_accepts_the_same_bump_on_both():
    check_bump_in_run(
        _master({"terrain.bump.enabled": True, "terrain.bump.height": 0.05}, {"terrain.bump.enabled": True})
    )
    check_bump_in_run(_master({}, {}))  # no bump at all


def test_bump_check_refuses_a_bump_the_controller_does_not_know():
    with pytest.raises(ConfigError, match="terrain.bump.enabled"):
        check_bump_in_run(_master({"terrain.bump.enabled": True}, {}))


def test_bump_check_compares_start_values_too():
    with pytest.raises(ConfigError, match="terrain.bump.start_y"):
        check_bump_in_run(
            _master({"terrain.bump.enabled": True, "terrain.bump.start_y": 0.5}, {"terrain.bump.enabled": True})
        )


def test_bump_check_refuses_a_controller_without_bump_parameters():
    with pytest.raises(ConfigError, match="has no parameter terrain.bump.enabled"):
        check_bump_in_run(_master({"terrain.bump.enabled": True}, {}, controller_starts={}))


# ------------------------------------------------------------------------------------------------
# Synthetic result tables
# ------------------------------------------------------------------------------------------------

T_END = 40.0
DT = 0.1


def synthetic(
    errors: dict | None = None,
    t_end: float = T_END,
    y_speed: float = 0.01,
    bump: bool = False,
    right_range: float = 1.0,
    fb_offset: dict | None = None,
    delay: dict | None = None,
) -> np.ndarray:
    """A result table with the columns the report reads; body = reference + errors[dof](t). The
    soles carry 60 N while not swinging and land as their swing ends, slipping at 1.5 mm/s;
    ``bump``: the height reference steps by 0.04 m while the measured CoG is over the bump;
    ``right_range``: the right legs' rotating amplitude over the left's; ``fb_offset``: leg ->
    offset of its rotating FB torque (N m); ``delay``: leg -> time shift of its rotating angle (s).
    The support legs' posture FB current peaks at each support switch and decays within 0.3 s,
    minus the walking control's interference current (Eq. 19), which it cancels."""
    t = np.round(np.arange(0.0, t_end + DT / 2, DT), 10)
    cols = {"time": t}
    refs = {"x": 0 * t, "y": y_speed * t, "yaw": 0 * t, "height": 0.312 + 0 * t, "pitch": 0 * t, "roll": 0 * t}
    for dof, ref in refs.items():
        e = (errors or {}).get(dof, lambda t: 0 * t)(t)
        cols[f"controller.ref.{dof}"] = ref
        cols[f"plant.body.{dof}"] = ref + e
    if bump:
        y = cols["plant.body.y"]
        step = 0.04 * ((y >= 0.425) & (y < 0.425 + 0.7))
        cols["controller.ref.height"] = cols["controller.ref.height"] + step
        cols["plant.body.height"] = cols["plant.body.height"] + step
    cols["controller.gait.support_set"] = np.where((t // 5).astype(int) % 2 == 0, 1.0, 2.0)
    for i in range(1, 7):
        swinging = ((t // 5).astype(int) % 2 == (0 if i in (2, 3, 6) else 1)) & (t % 5 < 4)
        support = cols["controller.gait.support_set"] == (1.0 if i in (1, 4, 5) else 2.0)
        cols[f"controller.leg[{i}].swinging"] = swinging.astype(float)
        cols[f"plant.leg[{i}].foot.x"] = (0.355 if i % 2 == 0 else -0.355) + 0.001 * np.sin(t)
        cols[f"plant.leg[{i}].foot.y"] = cols["plant.body.y"] + (0.3, 0.3, 0.0, 0.0, -0.3, -0.3)[i - 1]
        cols[f"plant.leg[{i}].foot.force"] = np.where(swinging, 0.0, 60.0)
        cols[f"plant.leg[{i}].foot.slip_speed"] = np.where(swinging, 0.0, 0.0015)
        cols[f"plant.leg[{i}].foot.penetration"] = 0 * t + 0.001
        amplitude = 0.2 * (right_range if i % 2 == 0 else 1.0)
        shifted = 2 * np.pi * (t - (delay or {}).get(i, 0.0)) / 10
        cols[f"plant.leg[{i}].rotating.angle"] = amplitude * np.sin(shifted)
        cols[f"plant.leg[{i}].rotating.rate"] = amplitude * 2 * np.pi / 10 * np.cos(shifted)
        cols[f"plant.leg[{i}].thigh.angle"] = 0 * t
        cols[f"plant.leg[{i}].shank.angle"] = 0 * t
        cols[f"controller.leg[{i}].rotating.angle_ref"] = 0.2 * np.sin(2 * np.pi * t / 10 + 0.05)
        cols[f"controller.leg[{i}].rotating.fb_torque"] = 0.1 * np.sin(t + i) + (fb_offset or {}).get(i, 0.0)
        force = (0.03 if i == 3 else 0.02) * np.sin(0.5 * t + i)
        cols[f"controller.leg[{i}].fb_force_xy"] = force
        interference = (1.0 if i % 2 == 0 else -1.0) * (m.L3 + m.L4) * force  # -s J_11 F / K_t, K_t = 1
        cols[f"controller.leg[{i}].thigh.fb_current"] = np.where(
            support, 0.5 * np.exp(-(t % 5) / 0.3) - interference, 0
        )
    data = np.zeros(len(t), dtype=[(k, np.float64) for k in cols])
    for k, v in cols.items():
        data[k] = v
    return data


def noise(amplitude):
    return lambda t: amplitude * np.sin(3.1 * t)


GOOD = {  # data sets that meet every claim
    "even_a": synthetic(
        {d: noise(0.001) for d in m.DOF_NAMES},
        right_range=0.85,
        fb_offset={2: -0.01, 4: -0.01, 6: -0.01, 1: 0.01, 5: 0.01},
        delay={1: 0.05, 5: 0.05, 2: -0.05, 6: -0.05},
    ),
    "even_b": synthetic({d: noise(0.001) for d in m.DOF_NAMES}),
    "even_c": synthetic(
        {
            "y": lambda t: -0.0005 * t - 0.001,
            "yaw": lambda t: -0.0005 * t,
            "x": lambda t: 0.0001 * t,
            "height": noise(0.0008),
        }
    ),
    "even_c_equal": synthetic({"y": lambda t: -0.0005 * t - 0.001, "height": noise(0.001)}),
    "even_c_loaded": synthetic({"yaw": lambda t: -0.0005 * t}),
    "even_c_equal_loaded": synthetic({"height": noise(0.001)}),
    "even_pd_c": synthetic({"height": noise(0.002), "pitch": noise(0.002), "roll": noise(0.002)}),
    "even_b_no_kc3": synthetic({d: noise(0.002 if d == "x" else 0.001) for d in m.DOF_NAMES}),
    "bump_6dof": synthetic({"height": noise(0.01), "pitch": noise(0.02), "x": noise(0.005)}, 150.0, bump=True),
    "bump_posture": synthetic(
        {
            "height": noise(0.012),
            "pitch": noise(0.018),
            "x": lambda t: np.where(t < 50.0, 0.01, 0.03) * np.sin(3.1 * t),
            "y": lambda t: -0.001 * t,
            "yaw": lambda t: -0.002 * t,
        },
        150.0,
        bump=True,
    ),
}


def test_errors_are_measured_minus_reference_after_5_s():
    d = synthetic({"x": lambda t: np.where(t < 5, 1.0, 0.002)})
    s = m.dof_stats(d, "x")
    assert s.max_abs == pytest.approx(0.002) and s.rms == pytest.approx(0.002) and s.final == pytest.approx(0.002)
    assert m.dof_stats(d, "x", t0=0.0).max_abs == pytest.approx(1.0)


def test_yaw_error_is_wrapped():
    d = synthetic()
    d["plant.body.yaw"] = np.pi - 0.01
    d["controller.ref.yaw"] = -np.pi + 0.01
    assert m.dof_stats(d, "yaw").max_abs == pytest.approx(0.02)


def test_window_without_samples_is_an_error():
    with pytest.raises(ValueError, match="no samples"):
        m.dof_stats(synthetic(t_end=2.0), "x")


def test_over_interval():
    d = synthetic()  # y = 0.01 t
    t0, t1 = m.over_interval(d, 0.1, 0.2)
    assert t0 == pytest.approx(10.0) and t1 == pytest.approx(30.0)
    assert m.over_interval(d, 5.0, 1.0) is None


def test_every_claim_is_met_by_data_that_meets_it():
    verdicts = cl.evaluate(GOOD)
    assert len(verdicts) == len(cl.CLAIMS)
    bad = [(v.claim.key, v.measured, v.status) for v in verdicts if v.status != "met"]
    assert not bad


def test_claims_fail_on_data_that_breaks_them():
    broken = dict(GOOD)
    broken["even_b"] = synthetic({"height": noise(0.011), "y": noise(0.03)})
    status = {v.claim.key: v.status for v in cl.evaluate(broken)}
    assert status["B.height"] == "not met"
    assert status["B.follows.y"] == "not met"
    assert status["B.y_improved"] == "not met"
    assert status["B.pitch"] == "met"
    # Case C's turn is the control run's too: not caused by the halved gains
    same = dict(GOOD, even_c_equal=GOOD["even_c"])
    status = {v.claim.key: v.status for v in cl.evaluate(same)}
    assert status["C.turn_from_gains"] == "not met" and status["C.turns_right"] == "met"


def test_the_walks_conditions_fail_on_a_walk_that_breaks_them():
    late = synthetic({d: noise(0.001) for d in m.DOF_NAMES})
    t = late["time"]
    for i in range(1, 7):
        swing = late[f"controller.leg[{i}].swinging"] > 0.5
        after = np.concatenate(([False], swing[:-1])) | swing
        landing = np.zeros(len(t), dtype=bool)
        for k in np.flatnonzero(swing[:-1] & ~swing[1:]):  # 1.5 s with no load after each swing
            landing[k + 1 : k + 16] = True
        late[f"plant.leg[{i}].foot.force"] = np.where(after | landing, 0.0, 60.0)
        late[f"plant.leg[{i}].foot.slip_speed"] = np.where(swing, 0.0, 0.003)
    assert m.touchdown_delays(late).min() == pytest.approx(1.5)
    status = {v.claim.key: v.status for v in cl.evaluate(dict(GOOD, even_b=late))}
    assert status["gait.lands_firmly.even_b"] == "not met"
    assert status["gait.touches_down.even_b"] == "not met"
    assert status["gait.six_loaded.even_b"] == "not met"
    assert status["slip.speed"] == "not met"
    assert status["gait.lands_firmly.bump_6dof"] == "met"


def test_fig16_fig18_and_the_interference_claims_fail_on_data_that_breaks_them():
    # Case A's legs I and V advanced instead of delayed; the posture FB current does not decay and does
    # not answer the interference
    a = synthetic(right_range=0.85, delay={1: -0.05, 5: 0.005, 2: -0.05, 6: -0.05})
    b = synthetic({d: noise(0.001) for d in m.DOF_NAMES})
    for i in range(1, 7):
        b[f"controller.leg[{i}].thigh.fb_current"] = 0.05 * np.cos(b["time"]) + 0.05
    status = {v.claim.key: v.status for v in cl.evaluate(dict(GOOD, even_a=a, even_b=b))}
    assert status["A.fig16.leg1"] == "not met" and status["A.fig16.leg5"] == "not met"  # 5 ms: below the floor
    assert status["A.fig16.leg2"] == "met"
    assert status["B.fig18"] == "not met" and status["C.fig18"] == "met"
    assert status["B.cancels_interference"] == "not met"
    assert m.support_delay(GOOD["even_a"], GOOD["even_b"], 1) == pytest.approx(0.05, rel=0.05)


def test_the_support_margin_is_signed():
    feet = np.array([[-0.3, 0.3], [0.3, 0.0], [-0.3, -0.3]])
    assert m.support_margin(np.array([0.0, 0.0]), feet) > 0.1
    assert m.support_margin(np.array([0.5, 0.0]), feet) == pytest.approx(-0.2)
    assert m.support_margin(np.array([0.0, 0.0]), feet[:2]) < 0  # two feet have no inside


def test_the_vectorised_support_margins_are_the_scalar_ones():
    rng = np.random.default_rng(1)
    k = 3000
    feet, loaded, points = rng.normal(size=(k, 6, 2)), rng.random((k, 6)) < 0.6, rng.normal(size=(k, 2))
    feet[:50, 1] = feet[:50, 0]  # two feet at one place
    feet[50:100, 2] = 0.5 * (feet[50:100, 0] + feet[50:100, 1])  # three collinear feet: no inside
    loaded[50:100] = [True, True, True, False, False, False]
    scalar = np.array([m.support_margin(points[i], feet[i][loaded[i]]) for i in range(k)])
    assert np.allclose(m.support_margins(points, feet, loaded), scalar, rtol=0, atol=1e-12)


def test_claims_without_their_runs_are_not_evaluated():
    verdicts = cl.evaluate({"bump_6dof": GOOD["bump_6dof"]}, {"bump_posture": "failed (no mode 2)"})
    by_key = {v.claim.key: v.status for v in verdicts}
    assert by_key["bump.6dof_tracks.x"] == "met"
    assert by_key["bump.alike.height"].startswith("not evaluated") and "no mode 2" in by_key["bump.alike.height"]


def _squash(text: str) -> str:
    """Text without LaTeX dollars and without any white space (``$\\pm 0.01$`` -> ``±0.01``)."""
    return "".join(text.replace("$", "").replace("\\pm", "±").split())


def test_every_claim_quotes_the_paper():
    paper = Path("/work/shared/paper/six-dof-hexapod-control.md")  # not in the repository
    text = _squash(paper.read_text(encoding="utf-8")) if paper.is_file() else None
    for claim in cl.CLAIMS:
        assert claim.quote.endswith(".") and len(claim.quote) > 40, claim.key
        if text is not None:
            assert _squash(claim.quote) in text, claim.key


# ------------------------------------------------------------------------------------------------
# Figures and metrics.md from synthetic outcomes
# ------------------------------------------------------------------------------------------------


def _outcomes(names, failed=()):
    out = {}
    for name in names:
        if name in failed:
            out[name] = Outcome(name, name, error="controller (HexapodController): mode 3 refused")
            continue
        mode = rp.EXPECTED_MODE[name]
        scale = 0.5 if name in ("even_a", "even_c", "even_c_loaded", "even_pd_c") else 1.0
        out[name] = Outcome(
            name,
            name,
            ok=True,
            data=GOOD[name],
            wall_time=1.0,
            stop_time=float(GOOD[name]["time"][-1]),
            parameters={
                "controller": {"control.mode": mode, "pd.case_a_scale": scale, "posture.Kt": 1.0},
                "plant": {"terrain.bump.enabled": name.startswith("bump")},
            },
            start_values={"plant": {"terrain.bump.start_y": 0.425, "terrain.bump.length": 0.7}},
        )
    return out


def _design_json(path: Path) -> Path:
    from scipy.linalg import solve_continuous_are

    A = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [0.0, -2.0, -3.0]])
    B = np.array([[0.0], [0.0], [1.0]])
    Q, R = np.diag([100.0, 0.0, 0.0]), np.eye(1)
    P = solve_continuous_are(A, B, Q, R)
    F = np.linalg.solve(R, B.T @ P)
    ev = np.linalg.eigvals(A - B @ F)
    entry = {
        "name": "toy",
        "support_set": 1,
        "legs": [1, 4, 5],
        "A": A.tolist(),
        "B": B.tolist(),
        "F": F.tolist(),
        "eigenvalues": [[z.real, z.imag] for z in ev],
        "riccati_residual": 1e-13,
        "Kt": 1.0,
    }
    path.write_text(json.dumps({"posture": [entry], "walking": []}))
    return path


@pytest.fixture(scope="module")
def full_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report_all")
    outcomes = _outcomes(list(rp.EVEN) + list(rp.CONTROL) + list(rp.BUMP))
    figures = rp.even_figures(out, outcomes) + rp.bump_figures(out, outcomes)
    text = rp.metrics_markdown(outcomes, True, _design_json(out / "design.json"), figures, 1.0, 2)
    return out, figures, text


def test_report_writes_every_figure(full_report):
    out, figures, _ = full_report
    assert [p.name for p in figures] == list(rp.EVEN_FIGURES) + list(rp.BUMP_FIGURES)
    for p in figures:
        assert p.stat().st_size > 20_000, p


def _close(fig):
    import matplotlib.pyplot as plt

    plt.close(fig)


def test_fig14_height_is_zero_referenced_and_overlapping_cases_get_a_difference_strip():
    """Cases whose height errors differ by 1 µm overlap: the panel shows height - reference and
    a strip of each case minus Case B; x errors 10 mm apart need no strip."""
    runs = [
        fg.Run(name, synthetic({"height": noise(0.001 + 1e-6 * k), "x": lambda t, k=k: 0.01 * k * np.sin(t)}), name)
        for k, name in enumerate(rp.EVEN)
    ]
    fig, panels, strips = fg.draw_body_dofs(
        runs, "Fig. 14", zero_referenced=("height",), differences=True, baseline="even_b"
    )
    try:
        dofs = list(m.DOF_NAMES)
        height, x = dofs.index("height"), dofs.index("x")
        assert strips[x] is None and strips[height] is not None
        drawn = {line.get_label(): line.get_ydata() for line in panels[height].get_lines()}
        for run in runs:  # zero-referenced: measured - the run's own reference, not 0.312 m
            assert np.array_equal(drawn[run.name], m.error(run.data, "height"))
        assert np.all(np.asarray(drawn["reference"]) == 0.0)
        assert "reference" in panels[height].get_title()
        differences = [line.get_ydata() for line in strips[height].get_lines() if line.get_label() == "_difference"]
        base = m.error(runs[1].data, "height")
        assert len(differences) == 2
        assert np.allclose(differences[0], m.error(runs[0].data, "height") - base, rtol=0, atol=1e-15)
        assert np.allclose(differences[1], m.error(runs[2].data, "height") - base, rtol=0, atol=1e-15)
        assert np.max(np.abs(differences[1])) == pytest.approx(1e-6, rel=0.01)
    finally:
        _close(fig)


def test_fig22_draws_each_runs_own_height_reference():
    six, posture = GOOD["bump_6dof"], GOOD["bump_posture"]  # the posture run's CoG lags: later steps
    assert not np.array_equal(six["controller.ref.height"], posture["controller.ref.height"])
    runs = [fg.Run("bump_6dof", six, "6-DoF"), fg.Run("bump_posture", posture, "posture only")]
    fig, panels, _ = fg.draw_body_dofs(runs, "Fig. 22", own_references=("height",))
    try:
        height = panels[list(m.DOF_NAMES).index("height")]
        refs = {
            line.get_label(): line.get_ydata()
            for line in height.get_lines()
            if line.get_label().startswith("reference")
        }
        assert np.array_equal(refs["reference (6-DoF)"], six["controller.ref.height"])
        assert np.array_equal(refs["reference (posture only)"], posture["controller.ref.height"])
        assert len(refs) == 2 and not any("coincide" in t.get_text() for t in height.texts)
        for k, panel in enumerate(panels):  # the other DoFs: one (black) reference
            if k != list(m.DOF_NAMES).index("height"):
                labels = [line.get_label() for line in panel.get_lines()]
                assert [label for label in labels if "reference" in label] == ["reference"]
    finally:
        _close(fig)
    same = fg.Run("bump_posture", six, "posture only")
    fig, panels, _ = fg.draw_body_dofs([runs[0], same], "Fig. 22", own_references=("height",))
    try:
        height = panels[list(m.DOF_NAMES).index("height")]
        assert sum(line.get_label().startswith("reference") for line in height.get_lines()) == 2
        assert any("references coincide" in t.get_text() for t in height.texts)
    finally:
        _close(fig)


def test_metrics_tabulate_errors_claims_and_designs(full_report):
    _, _, text = full_report
    for name in list(rp.EVEN) + list(rp.CONTROL) + list(rp.BUMP):
        assert f"### {name}:" in text
    assert "max \\|e\\|" in text and "RMS e" in text
    assert f"**{len(cl.CLAIMS)} met, 0 fragile, 0 not met, 0 not evaluated** (ensemble of 1)." in text
    assert cl.QUOTE_B_POSTURE in text
    # the walk's conditions, measured from the contact: the synthetic soles land as their swing ends
    assert "## The walk's conditions (Sec. 2, 3, 4.4)" in text
    assert "| even_b | +0.00 / +0.00 | +0.00 / +0.00 | 100% |" in text
    assert "| posture | toy | 1 |" in text and "| yes |" in text


def test_report_without_all_skips_the_even_terrain(tmp_path):
    outcomes = _outcomes(rp.BUMP, failed=("bump_6dof",))
    figures = rp.even_figures(tmp_path, None) + rp.bump_figures(tmp_path, outcomes)
    text = rp.metrics_markdown(outcomes, False, tmp_path / "no_design.json", figures, 1.0, 2)
    assert "Even terrain (Sec. 5.1, Cases A, B, C) skipped" in text
    assert "need `--all`" in text
    assert "FAILED: controller (HexapodController): mode 3 refused" in text
    assert "not evaluated: bump, 6-DoF failed" in text
    assert "No design JSON" in text
    assert all(p.is_file() for p in figures)


# ------------------------------------------------------------------------------------------------
# The runner and the command line
# ------------------------------------------------------------------------------------------------


def test_runner_reports_a_failing_job_and_goes_on(tmp_path):
    outcomes = run_jobs([Job("missing", "no_such_scenario_xyz"), Job("also", str(tmp_path / "x.toml"))], workers=1)
    assert list(outcomes) == ["missing", "also"]
    assert not outcomes["missing"].ok and "no_such_scenario_xyz" in outcomes["missing"].error
    assert not outcomes["also"].ok


def test_runner_refuses_repeated_names():
    with pytest.raises(ConfigError, match="unique"):
        run_jobs([Job("a", "stand"), Job("a", "walk_pd")], workers=1)


def test_report_command_end_to_end(fmus, tmp_path):
    """Both bump runs, cut to 6 s, on two dask workers, through the real FMUs."""
    out = tmp_path / "report"
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "hexapod_cosim",
            "report",
            "--out",
            out,
            "--stop",
            "6",
            "--workers",
            "2",
            "--plant",
            fmus["plant"],
            "--controller",
            fmus["controller"],
            "--design",
            _design_json(tmp_path / "design.json"),
        ],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    for name in rp.BUMP:
        assert (out / f"{name}.csv").is_file()
    for name in rp.EVEN_FIGURES + rp.BUMP_FIGURES:
        assert (out / name).stat().st_size > 5_000, name
    text = (out / "metrics.md").read_text()
    assert "| bump_6dof | bump, 6-DoF | 3 |" in text and "| bump_posture | bump, posture only | 2 |" in text
    assert text.count("| ok |") == 2
    runs = json.loads((out / "runs.json").read_text())
    assert runs["bump_6dof"]["ok"] and runs["bump_6dof"]["parameters"]["controller"]["control.mode"] == 3
    # the ensemble's results table: one row per run and member, as a sweep writes it
    _, rows, _ = read_table(out / "ensemble.csv")
    members = ens.members(ens.SMALL)
    assert sorted((r["run"], r["scheme"], int(r["replicate"])) for r in rows) == sorted(
        (run, mb.scheme, mb.replicate) for run in rp.BUMP for mb in members
    )
    assert all(r["status"] == "ok" and r["claim.bump.6dof_tracks.x"] for r in rows if r["run"] == "bump_6dof")
    nominal = next(r for r in rows if r["run"] == "bump_6dof" and r["scheme"] == "jacobi" and r["replicate"] == "0")
    from_csv = m.dof_stats(read_csv(out / "bump_6dof.csv"), "y").max_abs
    assert float(nominal["y.max_abs_error [m]"]) == pytest.approx(from_csv, rel=1e-9)


def test_report_command_bad_workers():
    done = subprocess.run(
        [sys.executable, "-m", "hexapod_cosim", "report", "--workers", "0"],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=60,
    )
    assert done.returncode == 2 and done.stderr.startswith("error: --workers")
