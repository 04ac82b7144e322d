"""The reduced engine beside a third engine: MuJoCo, with an exact (elliptic) friction cone.

Two checks: the open-loop PD walk (MuJoCo along the plant's joint trajectories), and the closed
loop (MuJoCo's body under the controller in every scenario of the cross-validation).

The open loop.

``tests/test_engines.py`` cross-validates the plant's two engines by ensembles. On walk_pd (PD
joint control only: nothing corrects x and yaw, so their drift is the contacts' open-loop
response to the gait) the reduced engine and rapier disagree, a strict xfail there
(docs/decisions.md, "Plant engines"). This test asks the same question of an engine whose
friction law is exact: MuJoCo (requirements.txt) on the model of ``scripts/mujoco_model.py``,
generated from ``cargo xtask robot``'s description of our robot (``build/robot.json``), its
joints driven along the joint trajectories of each ensemble member's plant run by servos that
follow them within 1e-4 rad (the issue's bound; checked here), exactly as
``scripts/bench_mujoco.py`` drives it.

MuJoCo's friction rows have a damper but no spring: a sticking point is held by a tangential
damper. The model's default takes MuJoCo's impratio 1 (the damper is the normal one, c); the
variant "stick damper" sets impratio = stick_damping / c, which gives the plant's stick damper
(``contact.stick_damping``). The paper gives neither, so both are tested, which shows the
sensitivity to that choice.

Criterion (ours, the same as tests/test_engines.py's, written before this test was first run):
over the three coupling schemes (unperturbed members), the ranges of RMS (x - x(0)) and of
RMS (yaw - yaw(0)) over the 40 s walk, each widened by 1 mm and 1 mrad, overlap between the
reduced engine and each MuJoCo variant. Both engines at the plant's default physics step (MuJoCo's timestep
is robot.json's physics_step).

The closed loop. ``scripts/mujoco_plant.py`` is HexapodPlant.fmu under the master with MuJoCo
moving the body: the FMU's actuators (Eq. 1) give the joint angles, MuJoCo's servos follow them
(within 1e-4 rad, checked) and every output that depends on the body is MuJoCo's. The
controller FMU closes the loop as with the plant's own engines. The ensembles are those of
``tests/test_engines.py`` (the same scenarios, members, physics step of 1 ms and metrics), and
the criterion is its own (``crossval.py``, written before the comparison with rapier was first
run, and before this one): for each MuJoCo variant and scenario, every metric's widened ranges
overlap between the reduced engine and MuJoCo. The suite runs the variant with the plant's stick
damper (``CLOSED_VARIANTS``); ``make cross-validate`` runs both.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import crossval as cv
import numpy as np
import pytest
from hexapod_cosim import ensemble as ens
from hexapod_cosim.runner import run_jobs

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "scripts"))

import bench_mujoco  # noqa: E402  (scripts/bench_mujoco.py: the MuJoCo driver of the benchmark)
import mujoco_model  # noqa: E402  (scripts/mujoco_model.py: the model)
import mujoco_plant  # noqa: E402  (scripts/mujoco_plant.py: the plant FMU with MuJoCo's body)
from hexapod_cosim import ConfigError, CosimError, run_cosimulation  # noqa: E402

ROBOT_JSON = REPO / "build" / "robot.json"
MEMBERS = ens.members(1)
MM, MRAD = 1e-3, 1e-3
#: the issue's bound on the servos' tracking of the trajectories, rad
TRACKING = 1e-4


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x))))


@pytest.fixture(scope="module")
def robot() -> dict:
    if not ROBOT_JSON.is_file():
        pytest.fail(f"{ROBOT_JSON} is missing: make robot (cargo xtask robot) writes it", pytrace=False)
    return mujoco_model.load_robot(ROBOT_JSON)


#: MuJoCo variants: label -> the model's options (mujoco_model.build_model) from robot.json
VARIANTS = {
    "impratio 1": lambda robot: {},
    "stick damper": lambda robot: {"stick_damping": robot["contact"]["stick_damping_per_point"]},
}


@pytest.fixture(scope="module")
def plant_walks(fmus, robot) -> dict[str, np.ndarray]:
    """Per member: the reduced engine's walk_pd at robot.json's physics step."""
    overrides = [("plant.physics.engine", 1), ("plant.physics.step", robot["physics_step"])]
    outcomes = run_jobs(ens.jobs(["walk_pd"], MEMBERS, overrides, fmus=fmus), workers=2)
    failed = {k: o.error for k, o in outcomes.items() if not o.ok}
    assert not failed, f"runs failed: {failed}"
    return {m.label: outcomes[ens.job_name("walk_pd", m)].data for m in MEMBERS}


@pytest.fixture(scope="module", params=list(VARIANTS))
def walks(request, plant_walks, robot) -> dict[str, dict]:
    """Per member: the reduced engine's drift, MuJoCo's along the same joint angles (every
    10 ms) and MuJoCo's tracking error of them."""
    sim = bench_mujoco.MuJoCo(robot, **VARIANTS[request.param](robot))
    out = {}
    for label, d in plant_walks.items():
        t = np.asarray(d["time"], dtype=float)
        assert np.allclose(np.diff(t), bench_mujoco.STEP), "the walk is not on the 10 ms grid MuJoCo replays"
        angles = np.stack(
            [d[f"plant.leg[{i}].{j}.angle"] for i in range(1, 7) for j in bench_mujoco.JOINTS], axis=1
        ).astype(float)
        mj = sim.run("sparse Jacobian", angles)
        out[label] = {
            "reduced": (
                _rms(d["plant.body.x"] - d["plant.body.x"][0]),
                _rms(d["plant.body.yaw"] - d["plant.body.yaw"][0]),
            ),
            "mujoco": (_rms(mj["x"] - mj["x"][0]), _rms(mj["rot"][:, 2] - mj["rot"][0, 2])),
            "tracking": mj["error"],
        }
    return out


def test_mujoco_follows_the_plant_s_joint_trajectories(walks):
    worst = max(w["tracking"] for w in walks.values())
    assert worst < TRACKING, f"MuJoCo's servos miss the joint angles by {worst:.2e} rad (bound {TRACKING:g} rad)"


def test_the_reduced_engine_s_open_loop_drift_overlaps_mujoco_s(walks):
    apart = []
    for k, (name, tol) in enumerate([("RMS x - x(0)", MM), ("RMS yaw - yaw(0)", MRAD)]):
        a = np.array([w["reduced"][k] for w in walks.values()])
        b = np.array([w["mujoco"][k] for w in walks.values()])
        if ens.range_gap(a, b) > tol:
            apart.append(f"{name}: reduced [{a.min():.4g}, {a.max():.4g}], MuJoCo [{b.min():.4g}, {b.max():.4g}]")
    assert not apart, "walk_pd: the reduced engine's and MuJoCo's ensembles do not overlap in " + "; ".join(apart)


# --- the closed loop: MuJoCo's body under the controller ----------------------------------------

#: (variant, scenario) pairs whose ensembles do not overlap, per ensemble size, with the measured
#: reason: strict xfails. Measured 2026-12-24 (docs/decisions.md, "Plant engines", the table of
#: scripts/engines_table.py).
_BUMP_SLIP = (
    "on the bump the loaded soles' slip speed p99 is %s with the reduced engine (rapier, the same contact law: "
    "%s) and %s with MuJoCo's soft contact, at every MuJoCo step (22.5-22.9 mm/s at 1, 0.5 and 0.25 ms): "
    "apart by about 9 mm/s against 2 mm/s. Diagnosed 2026-12-25 (scripts/mujoco_replay.py: the reduced runs' "
    "joint trajectories replayed through both bodies): MuJoCo's loaded soles leave the ground for 10-30 ms "
    "239-291 times per run (the plant's 25-43) during the height-reference steps, so its loaded samples drop those "
    "where the plant's soles slip most; over the samples loaded in both the p99 is 27.0-28.2 against "
    "25.5-26.4 mm/s, and the closed loop adds the walking control's response%s"
)
_RMS_X = "; and RMS x %s against 3.45-3.50 mm (with the stick damper it overlaps)"
_REST = "; every other metric overlaps"
#: the closed loop's MuJoCo variants: in the suite the one whose tangential damper is the plant's
#: own (contact.stick_damping), `make cross-validate` both (impratio 1 with the three members:
#: the bump's slip p99 22.2-23.1 mm/s and RMS x 3.45-3.50 mm apart, docs/decisions.md)
CLOSED_VARIANTS = ["stick damper"] if cv.REPLICATES == 1 else list(VARIANTS)
CLOSED_APART: dict[int, dict[tuple[str, str], str]] = {
    1: {("stick damper", "bump_6dof"): _BUMP_SLIP % ("34.1-34.6", "30.6-35.0", "22.6-23.2", _REST)},
    6: {
        ("impratio 1", "bump_6dof"): _BUMP_SLIP % ("34.1-35.1", "27.1-65.1", "22.2-23.1", _RMS_X % "4.93-5.40 mm"),
        ("stick damper", "bump_6dof"): _BUMP_SLIP % ("34.1-35.1", "27.1-65.1", "22.6-23.2", _REST),
    },
}
if cv.REPLICATES not in CLOSED_APART:
    raise ValueError(
        f"HEXAPOD_ENGINES_REPLICATES: measured verdicts exist for {sorted(CLOSED_APART)}, not {cv.REPLICATES}"
    )


@pytest.fixture(scope="module")
def mujoco_closed(fmus, robot):
    """variant -> (its ensemble, the largest servo error), each run once."""
    cache: dict[str, tuple[dict, float]] = {}

    def get(variant: str):
        if variant not in cache:
            cache[variant] = cv.mujoco_ensemble(fmus, stick_damping=variant == "stick damper")
        return cache[variant]

    return get


CLOSED = cv.xfail_params([(v, s) for v in CLOSED_VARIANTS for s in cv.SCENARIOS], CLOSED_APART[cv.REPLICATES])


@pytest.mark.parametrize("variant", CLOSED_VARIANTS)
def test_mujoco_follows_the_closed_loop_s_joint_angles(mujoco_closed, variant):
    _, worst = mujoco_closed(variant)
    assert worst < TRACKING, f"MuJoCo's servos miss the FMU's joint angles by {worst:.2e} rad (bound {TRACKING:g} rad)"


@pytest.mark.parametrize(("variant", "scenario"), CLOSED)
def test_the_reduced_engine_s_closed_loop_overlaps_mujoco_s(mujoco_closed, engine_ensembles, variant, scenario):
    mujoco, _ = mujoco_closed(variant)
    apart = cv.apart(scenario, ("reduced", engine_ensembles("reduced")), (f"MuJoCo ({variant})", mujoco))
    assert not apart, f"{scenario}: the reduced engine's and MuJoCo's ensembles do not overlap in " + "; ".join(apart)


# --- the MuJoCo plant itself -----------------------------------------------------------------

#: the outputs the MuJoCo plant takes from MuJoCo that are fixed by the pose (not by the forces)
POSE_OUTPUTS = ["body.x", "body.y", "body.z", "body.yaw", "body.pitch", "body.roll"] + [
    f"leg[{i}].foot.{c}" for i in range(1, 7) for c in ("x", "y", "z", "penetration")
]


def _one_step(plant, fmus, parameters, stop=0.01, step=0.01):
    return run_cosimulation(
        {"plant": plant, "controller": fmus["controller"]},
        stop_time=stop,
        step=step,
        parameters=parameters,
        progress=False,
    )


def test_the_mujoco_plant_starts_where_the_plant_starts(fmus, robot):
    """A start moved and turned (initial.x, y, yaw) on a softer ground: at t = 0 MuJoCo's body
    pose, soles and sinkings are the plant's own to 1e-9 m / rad (the conventions of
    docs/conventions.md, the same robot, MuJoCo's contacts where the plant's are)."""
    parameters = {
        "plant": {
            "initial.x": 0.2,
            "initial.y": -0.1,
            "initial.yaw": 0.3,
            "physics.step": 1e-3,
            "contact.stiffness": 5e4,
        },
        "controller": {"control.mode": 1, "gait.cycles": 0},
    }
    own = _one_step(fmus["plant"], fmus, parameters)
    mj = _one_step(mujoco_plant.MuJoCoPlant(fmus["plant"], robot), fmus, parameters)
    off = {n: abs(mj[f"plant.{n}"][0] - own[f"plant.{n}"][0]) for n in POSE_OUTPUTS}
    worst = max(off, key=off.get)
    assert off[worst] < 1e-9, f"{worst}: MuJoCo {mj[f'plant.{worst}'][0]!r}, the plant {own[f'plant.{worst}'][0]!r}"
    assert mj["plant.body.yaw"][0] == pytest.approx(0.3, abs=1e-12)


@pytest.mark.parametrize(
    ("parameter", "value"),
    [
        ("payload.mass", 2.0),
        ("actuator.rotating_load", True),
        ("contact.damping_depth", 1e-6),
        ("geometry.l1", 0.09),
        ("leg[1].thigh.initial_angle", 0.1),
    ],
)
def test_the_mujoco_plant_refuses_what_it_does_not_model(fmus, robot, parameter, value):
    plant = mujoco_plant.MuJoCoPlant(fmus["plant"], robot)
    with pytest.raises(ConfigError, match=re.escape(f"'{parameter}' = ") + ".* is not modelled by MuJoCo"):
        _one_step(plant, fmus, {"plant": {parameter: value}})


def test_the_mujoco_plant_refuses_a_step_off_its_physics_grid(fmus, robot):
    plant = mujoco_plant.MuJoCoPlant(fmus["plant"], robot)
    with pytest.raises(CosimError, match="not a multiple of 0.001 s"):
        _one_step(plant, fmus, {"plant": {"physics.step": 1e-3}}, stop=0.021, step=0.0105)


class _Poisoned(mujoco_plant.MuJoCoPlant):
    """A MuJoCo plant whose body velocity is NaN after initialisation (fault injection)."""

    def exit_initialization_mode(self) -> None:
        super().exit_initialization_mode()
        self.data.qvel[0] = np.nan


def test_a_mujoco_reset_stops_the_run(fmus, robot, tmp_path, monkeypatch):
    """MuJoCo answers a bad state by resetting its data with a warning; the plant refuses to go
    on from the reset state (CosimError naming the warning)."""
    monkeypatch.chdir(tmp_path)  # MuJoCo writes its warning to MUJOCO_LOG.TXT in the working directory
    with pytest.raises(CosimError, match="MuJoCo warned: mjWARN_BADQVEL"):
        _one_step(_Poisoned(fmus["plant"], robot), fmus, {"plant": {"physics.step": 1e-3}})
