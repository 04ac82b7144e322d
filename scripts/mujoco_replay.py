#!/usr/bin/env python3
"""One closed-loop run's joint trajectories replayed through the plant and through MuJoCo's body.

The legs are self-locking: the joint angles follow the motor currents alone (Eq. 1), whatever the
body does. So the controller's currents of a recorded run (a CSV of `python -m hexapod_cosim run`)
fed into HexapodPlant.fmu and into `MuJoCoPlant` (scripts/mujoco_plant.py: the same FMU with
MuJoCo's body) move the same legs, bit for bit, and what differs is the body and its contacts
alone: the controller's response to them is taken out. The plant replay must reproduce the
recorded run: it does for a run coupled by Jacobi or by Gauss-Seidel with the plant first, where
the plant's input over a step is the controller's output at the step's start (the CSV's decimal
printing leaves about 1e-12 rad); a run that it does not reproduce to 1e-9 rad is refused.

Printed per engine, over the cross-validation's window and with its loaded soles (tests/crossval.py:
t >= 5 s, normal force above LOADED_FORCE): the loaded soles' slip speed p99, the same
over the samples at which the sole is loaded in both engines, the number of samples above
25 mm/s, and how often a loaded sole leaves the ground for 10-30 ms (one to three samples) and
lands again.

    .venv/bin/python scripts/mujoco_replay.py RUN.csv [--scenario bump_6dof] [--stick-damping]
        [--set plant.NAME=VALUE ...]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(REPO / "tests"), str(Path(__file__).resolve().parent)]

import crossval as cv  # noqa: E402  (tests/crossval.py)
import mujoco_model  # noqa: E402  (scripts/mujoco_model.py)
from hexapod_cosim import load_scenario, metrics  # noqa: E402
from hexapod_cosim.cli import add_sets  # noqa: E402
from hexapod_cosim.fmu import Fmu  # noqa: E402
from mujoco_plant import JOINTS, MuJoCoPlant  # noqa: E402

LEGS = metrics.LEGS
LOADED = cv.LOADED_FORCE
T0 = metrics.SETTLE_TIME
FAST = 0.025  # m/s


def replay(fmu: Fmu, data: np.ndarray, parameters: dict) -> np.ndarray:
    """Feeds the recorded controller currents into `fmu`; per communication point: the feet's
    force and slip speed, body x, and the 18 joint angles."""
    inputs = [f"leg[{i}].{j}.current" for i in range(1, LEGS + 1) for j in JOINTS]
    outputs = [f"leg[{i}].foot.{q}" for q in ("force", "slip_speed") for i in range(1, LEGS + 1)]
    outputs += ["body.x"] + [f"leg[{i}].{j}.angle" for i in range(1, LEGS + 1) for j in JOINTS]
    t = data["time"]
    currents = np.stack([data[f"controller.{n}"] for n in inputs], axis=1)
    try:
        fmu.instantiate()
        fmu.setup_experiment(float(t[0]), float(t[-1]))
        fmu.set(parameters)
        fmu.enter_initialization_mode()
        fmu.exit_initialization_mode()
        into, out = fmu.buffer(inputs, "Real"), fmu.buffer(outputs, "Real")
        rows = [fmu.read(out).copy()]
        for k in range(len(t) - 1):
            into.values[:] = currents[k]
            fmu.write(into)
            fmu.do_step(float(t[k]), float(t[k + 1] - t[k]))
            rows.append(fmu.read(out).copy())
    finally:
        fmu.close()
    return np.array(rows)


def flickers(force: np.ndarray) -> int:
    """How often a loaded sole is unloaded for one to three samples and loaded again."""
    return sum(
        1
        for on in (force > LOADED).T
        for start, end in metrics.runs_of(~on)
        if start > 0 and end < len(on) and end - start <= 3
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", type=Path, help="CSV of a closed-loop run (python -m hexapod_cosim run --out)")
    parser.add_argument("--scenario", default="bump_6dof", help="the run's scenario, for the plant's parameters")
    parser.add_argument("--stick-damping", action="store_true", help="MuJoCo's tangential damper = stick_damping")
    add_sets(parser, "a plant parameter the run was made with, e.g. plant.initial.yaw=1e-9 (repeatable)")
    parser.add_argument("--robot", type=Path, default=REPO / "build" / "robot.json")
    parser.add_argument("--plant", type=Path, default=REPO / "build" / "fmu" / "HexapodPlant.fmu")
    args = parser.parse_args()
    if not args.run.is_file():
        print(f"error: no such run CSV: {args.run}", file=sys.stderr)
        return 1
    data = np.genfromtxt(args.run, delimiter=",", names=True, deletechars="")
    missing = [
        n for n in ("time", "plant.body.x", "controller.leg[1].rotating.current") if n not in (data.dtype.names or ())
    ]
    if missing:
        print(f"error: {args.run} is not a run's CSV of both roles (no column {missing[0]})", file=sys.stderr)
        return 1
    parameters = dict(load_scenario(args.scenario).parameters["plant"])
    for name, value in args.sets:
        role, _, variable = name.partition(".")
        if role != "plant":
            parser.error(f"--set {name}: only the plant's parameters matter to a replay")
        parameters[variable] = value
    ours = replay(Fmu(args.plant, "plant"), data, parameters)
    angles = np.stack([data[f"plant.leg[{i}].{j}.angle"] for i in range(1, LEGS + 1) for j in JOINTS], axis=1)
    off = np.abs(ours[:, 13:] - angles).max()
    if off > 1e-9:
        print(
            f"error: the replay of {args.run} does not reproduce its joint angles ({off:.1e} rad apart): "
            "record the run with --scheme jacobi, or gauss-seidel with --order plant,controller",
            file=sys.stderr,
        )
        return 1
    print(
        f"{args.run}: the plant's replay reproduces the recorded run: joint angles within {off:.1e} rad, "
        f"body x within {np.abs(ours[:, 12] - data['plant.body.x']).max():.1e} m"
    )
    robot = mujoco_model.load_robot(args.robot)
    theirs = replay(MuJoCoPlant(args.plant, robot, stick_damping=args.stick_damping), data, parameters)
    print(f"  MuJoCo's joint angles against the plant's: within {np.abs(theirs[:, 13:] - ours[:, 13:]).max():.1e} rad")
    late = (data["time"] >= T0)[:, None]
    loaded = {name: late & (r[:, :LEGS] > LOADED) for name, r in (("plant", ours), ("MuJoCo", theirs))}
    both = loaded["plant"] & loaded["MuJoCo"]
    for name, r in (("plant", ours), ("MuJoCo", theirs)):
        slip = r[:, LEGS : 2 * LEGS]
        own = loaded[name]
        print(
            f"  {name:6s}: loaded slip p99 {np.percentile(slip[own], 99) * 1e3:5.1f} mm/s over its own {own.sum()} "
            f"loaded samples, {np.percentile(slip[both], 99) * 1e3:5.1f} mm/s over the {both.sum()} loaded in both; "
            f"{int(np.sum(slip[own] > FAST))} samples above {FAST * 1e3:.0f} mm/s; a loaded sole leaves the ground "
            f"for 10-30 ms {flickers(r[data['time'] >= T0, :LEGS])} times"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
