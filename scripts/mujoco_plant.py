#!/usr/bin/env python3
"""The plant with MuJoCo moving the body: a third engine in the closed loop.

`MuJoCoPlant` is HexapodPlant.fmu under the master (the same model description, variables,
parameters and FMI calls) whose body and contacts are MuJoCo's (scripts/mujoco_model.py, the
model generated from `cargo xtask robot`'s robot.json). What each part does:

- The joints. The plant FMU's actuators (Eq. 1, exact ZOH) turn the controller's currents into
  the joint angles, as in every engine: the legs are self-locking, so the angles do not depend
  on the body. Each communication step is cut into physics steps; per physics step the FMU is
  stepped by one physics step, its 18 joint angles are read, and MuJoCo's servos follow the
  ramp from the previous angles to these (the integrator actuator of scripts/bench_mujoco.py:
  act = the step's start angle, ctrl = its slope) over one mj_step. The largest servo error
  |q - target| at a step's end is kept (`tracking_error`, rad).
- The body. MuJoCo's free body, with the 24 sole points' contacts (the paper's spring and
  damper per point in solref's direct form, mu, elliptic cone) against the floor and the bump.
  The FMU's own engine still runs (its body is never read); every output that depends on the
  body is MuJoCo's: body.x/y/z/height (the body link's CoM), yaw/pitch/roll
  (R = Rz(yaw) Rx(pitch) Ry(-roll), docs/conventions.md), the body-frame rates, body.vx/vy/vz,
  and per leg foot.force (sum of its contacts' normal forces), foot.penetration (its deepest
  contact), foot.x/y/z (the sole-centre site) and foot.slip_speed (the site's speed along the
  surface, the normal of its deepest contact, when the foot carries load). The joint angles and
  rates are the FMU's (the actuators'; MuJoCo follows them within `tracking_error`).
- The parameters, read from the FMU after its initialisation (as set by the master, else their
  start values), so that a scenario means the same run: physics.step (MuJoCo's timestep),
  contact.stiffness / damping / friction (and contact.stick_damping in the variant that uses
  it) and terrain.bump.*; MuJoCo's body starts where the FMU's engine starts it (its pose at
  t = 0, from initial.x / y / yaw, at rest on the ground). Those MuJoCo does not model are
  refused with a ConfigError unless at their start values: actuator.rotating_load (the
  contact's load on the rotating joints), contact.damping_depth (MuJoCo's soft contact has its
  own law at the surface), payload.*, geometry.* and the initial joint angles
  (the model is built from robot.json, i.e. from the defaults). physics.engine chooses the
  FMU's own (unused) body.

    .venv/bin/python scripts/mujoco_plant.py SCENARIO [--scheme jacobi|gs-plant-first|
        gs-controller-first] [--stick-damping] [--set role.name=value ...] [-o run.csv]

runs one scenario with MuJoCo as the body and prints its RMS posture errors (and writes the
result table as CSV).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))

import mujoco_model  # noqa: E402  (scripts/mujoco_model.py)
from hexapod_cosim.errors import ConfigError, CosimError  # noqa: E402
from hexapod_cosim.fmu import Fmu, ValueBuffer  # noqa: E402
from hexapod_cosim.master import CosimResult  # noqa: E402

JOINTS = ("rotating", "thigh", "shank")
#: parameters MuJoCo does not model: refused unless at their start values
UNMODELLED = (
    "actuator.rotating_load",
    "contact.damping_depth",
    "payload.mass",
    "payload.x",
    "payload.y",
    "payload.z",
)
UNMODELLED_PREFIXES = ("geometry.",)


def _warnings():
    import mujoco

    w = mujoco.mjtWarning
    return (w.mjWARN_BADQACC, w.mjWARN_BADQVEL, w.mjWARN_BADQPOS, w.mjWARN_CONTACTFULL, w.mjWARN_CNSTRFULL)


def angles_of(r: np.ndarray) -> tuple[float, float, float]:
    """(yaw, pitch, roll) of a rotation matrix, R = Rz(yaw) Rx(pitch) Ry(-roll)
    (docs/conventions.md; the plant's hexapod_model::gait::BodyPose::angles_of)."""
    pitch = math.asin(min(1.0, max(-1.0, r[2, 1])))
    return math.atan2(-r[0, 1], r[1, 1]), pitch, math.atan2(r[2, 0], r[2, 2])


def rotation(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """R = Rz(yaw) Rx(pitch) Ry(-roll), the inverse of :func:`angles_of`."""
    cy, sy, cp, sp, cr, sr = (
        math.cos(yaw),
        math.sin(yaw),
        math.cos(pitch),
        math.sin(pitch),
        math.cos(roll),
        math.sin(roll),
    )
    rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    rx = np.array([[1.0, 0.0, 0.0], [0.0, cp, -sp], [0.0, sp, cp]])
    ry = np.array([[cr, 0.0, -sr], [0.0, 1.0, 0.0], [sr, 0.0, cr]])  # Ry(-roll)
    return rz @ rx @ ry


class MuJoCoPlant(Fmu):
    """HexapodPlant.fmu with MuJoCo's body (see the module docstring).

    Args:
        path: HexapodPlant.fmu.
        robot: robot.json's content (mujoco_model.load_robot), from the same build as the FMU.
        role: the role under the master.
        stick_damping: True: MuJoCo's tangential damper is the plant's contact.stick_damping
            (impratio = stick_damping / damping); False: MuJoCo's impratio 1 (the damper c).
    """

    def __init__(self, path: str | Path, robot: dict, role: str = "plant", stick_damping: bool = False):
        super().__init__(path, role)
        self.label = f"{role} ({self.model_description.modelName}, body by MuJoCo)"
        self.robot = robot
        self.use_stick_damping = stick_damping
        self.angle_names = [f"leg[{i}].{j}.angle" for i in range(1, len(robot["legs"]) + 1) for j in JOINTS]
        self._angles = self.buffer(self.angle_names, "Real")
        #: the outputs MuJoCo gives: name -> index into self._out
        self._slot = {}
        for name in ("x", "y", "z", "height", "yaw", "pitch", "roll", "pitch_rate", "roll_rate", "yaw_rate"):
            self._slot[f"body.{name}"] = len(self._slot)
        for name in ("vx", "vy", "vz"):
            self._slot[f"body.{name}"] = len(self._slot)
        for i in range(1, len(robot["legs"]) + 1):
            for name in ("force", "penetration", "slip_speed", "x", "y", "z"):
                self._slot[f"leg[{i}].foot.{name}"] = len(self._slot)
        missing = [n for n in self._slot if n not in self.variables]
        if missing:
            self.close()
            raise ConfigError(f"{path} has no output {missing[0]} (not HexapodPlant.fmu?)")
        self._vr_slot = {self.variables[n].valueReference: k for n, k in self._slot.items()}
        #: per leg, the first of its six foot outputs (force, penetration, slip_speed, x, y, z)
        self._foot_slot = [self._slot[f"leg[{i}].foot.force"] for i in range(1, len(robot["legs"]) + 1)]
        self._out: np.ndarray | None = None
        self.tracking_error = 0.0
        self.mj = None

    # -- set-up: the model from the FMU's parameters ----------------------------------------

    def _parameter(self, name: str):
        return self.get([name])[name]

    def exit_initialization_mode(self) -> None:
        super().exit_initialization_mode()
        import mujoco

        for name in self.names("parameter"):
            if name in UNMODELLED or name.startswith(UNMODELLED_PREFIXES) or name.endswith(".initial_angle"):
                value, start = self._parameter(name), self.start_value(name)
                if value != start:
                    raise ConfigError(
                        f"{self.label}: '{name}' = {value!r} (start value {start!r}) is not modelled by MuJoCo: "
                        "the MuJoCo model is built from robot.json, the plant's defaults"
                    )
        robot = dict(self.robot)
        robot["physics_step"] = self._parameter("physics.step")
        contact = dict(robot["contact"])
        contact["stiffness_per_point"] = self._parameter("contact.stiffness")
        contact["damping_per_point"] = self._parameter("contact.damping")
        contact["friction"] = self._parameter("contact.friction")
        contact["stick_damping_per_point"] = self._parameter("contact.stick_damping")
        robot["contact"] = contact
        bump = None
        if self._parameter("terrain.bump.enabled"):
            bump = {k: self._parameter(f"terrain.bump.{k}") for k in ("height", "start_y", "length", "width")}
        options = {"stick_damping": contact["stick_damping_per_point"]} if self.use_stick_damping else {}
        gains = mujoco_model.servo_gains(robot)
        self.model, self.xml, _ = mujoco_model.build_model(robot, gains=gains, bump=bump, **options)
        self.mj = mujoco
        m = self.model
        self.data = d = mujoco.MjData(m)
        mujoco.mj_resetDataKeyframe(m, d, mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, "initial"))
        # the start: the plant's own (its engine places the robot at rest on the ground from
        # initial.x, y, yaw and the contact's parameters); MuJoCo's free joint holds the body
        # frame, the plant reports the body link's CoM
        start = self.get([f"body.{c}" for c in ("x", "y", "z", "yaw", "pitch", "roll")])
        rot = rotation(start["body.yaw"], start["body.pitch"], start["body.roll"])
        d.qpos[0:3] = np.array([start["body.x"], start["body.y"], start["body.z"]]) - rot @ robot["body"]["com"]
        mujoco.mju_mat2Quat(d.qpos[3:7], rot.flatten())
        self.dt = robot["physics_step"]
        self.nj = len(self.angle_names)
        self.body_id = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "body")
        shanks = [leg["links"][-1]["name"] for leg in robot["legs"]]
        self.sites = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"{s}_sole") for s in shanks]
        # geom -> leg index (-1: not a sole point)
        self.geom_leg = np.full(m.ngeom, -1, dtype=int)
        for leg, shank in enumerate(shanks):
            self.geom_leg[m.geom_bodyid == mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, shank)] = leg
        self.read(self._angles)
        if np.abs(self._angles.values - d.qpos[7:]).max() > 1e-12:
            raise ConfigError(f"{self.label}: the FMU's initial joint angles are not robot.json's (another build?)")
        mujoco.mj_forward(m, d)
        self._out = np.zeros(len(self._slot))
        self._refresh()

    # -- stepping ------------------------------------------------------------------------------

    def stepper(self):
        inner = super().stepper()
        read_angles = super().reader(self._angles)
        angles = self._angles.values
        mj, m, d, dt = self.mj, self.model, self.data, self.dt
        checked = _warnings()
        act, ctrl_pos, ctrl_vel, q = d.act, d.ctrl[: self.nj], d.ctrl[self.nj :], d.qpos[7:]
        start = np.empty(self.nj)

        def step(time: float, h: float) -> None:
            n = round(h / dt)
            if n < 1 or abs(n * dt - h) > 1e-9 * dt:
                raise CosimError(
                    self.label, "fmi2DoStep", None, time=time, detail=f"step {h:g} s is not a multiple of {dt:g} s"
                )
            worst = self.tracking_error
            for j in range(n):
                start[:] = angles
                inner(time + j * dt, dt)
                read_angles()
                act[:] = start
                ctrl_pos[:] = (angles - start) / dt
                ctrl_vel[:] = ctrl_pos
                mj.mj_step(m, d)
                worst = max(worst, float(np.abs(q - angles).max()))
            self.tracking_error = worst
            # MuJoCo resets the data when an acceleration turns bad (and only warns): a run that
            # did so is refused, not continued from the reset state
            bad = [w.name for w in checked if d.warning[w].number]
            if bad:
                raise CosimError(self.label, "fmi2DoStep", None, time=time, detail="MuJoCo warned: " + ", ".join(bad))
            mj.mj_forward(m, d)  # contacts and their forces at the state reached
            self._refresh()
            self.time = time + h

        return step

    def do_step(self, time: float, step: float) -> None:
        self.stepper()(float(time), float(step))

    def _refresh(self) -> None:
        """MuJoCo's state into the outputs (self._out, in self._slot's order)."""
        mj, m, d, out = self.mj, self.model, self.data, self._out
        b = self.body_id
        pos, rot = d.xipos[b], d.xmat[b].reshape(3, 3)
        yaw, pitch, roll = angles_of(rot)
        wb = d.qvel[3:6]  # the free joint's angular velocity, body frame
        vel = np.zeros(6)
        mj.mj_objectVelocity(m, d, mj.mjtObj.mjOBJ_BODY, b, vel, 0)  # [angular, linear at the CoM], world
        out[:13] = [pos[0], pos[1], pos[2], pos[2], yaw, pitch, roll, wb[0], -wb[1], wb[2], *vel[3:]]
        legs = len(self.sites)
        force = np.zeros(legs)
        depth = np.zeros(legs)
        normal = np.tile([0.0, 0.0, 1.0], (legs, 1))
        f6 = np.zeros(6)
        for i in range(d.ncon):
            c = d.contact[i]
            leg = max(self.geom_leg[c.geom1], self.geom_leg[c.geom2])
            if leg < 0:
                continue
            mj.mj_contactForce(m, d, i, f6)
            force[leg] += f6[0]
            if -c.dist > depth[leg]:
                depth[leg] = -c.dist
                # the frame's first row is the normal, from geom1 to geom2: from the ground up
                # when the sole is geom2
                normal[leg] = c.frame[:3] * (1.0 if self.geom_leg[c.geom2] == leg else -1.0)
        for leg, site in enumerate(self.sites):
            k = self._foot_slot[leg]
            mj.mj_objectVelocity(m, d, mj.mjtObj.mjOBJ_SITE, site, vel, 0)
            v = vel[3:]
            n = normal[leg]
            slip = float(np.linalg.norm(v - n * (v @ n))) if force[leg] > 0.0 else 0.0
            out[k : k + 6] = [force[leg], depth[leg], slip, *d.site_xpos[site]]

    # -- outputs: the FMU's, with the body's from MuJoCo --------------------------------------

    def _patch(self, buf: ValueBuffer) -> tuple[np.ndarray, np.ndarray]:
        pairs = [(k, self._vr_slot[vr]) for k, vr in enumerate(buf.vr) if vr in self._vr_slot]
        if buf.kind != "Real" or not pairs:
            return np.zeros(0, dtype=np.intp), np.zeros(0, dtype=np.intp)
        return np.array([p for p, _ in pairs], dtype=np.intp), np.array([s for _, s in pairs], dtype=np.intp)

    def reader(self, buf: ValueBuffer):
        inner = super().reader(buf)
        where, src = self._patch(buf)
        if not len(where):
            return inner
        values = buf.values

        def call() -> None:
            inner()
            if self._out is not None:
                values[where] = self._out[src]

        return call

    def read(self, buf: ValueBuffer) -> np.ndarray:
        super().read(buf)
        where, src = self._patch(buf)
        if len(where) and self._out is not None:
            buf.values[where] = self._out[src]
        return buf.values


def run(
    scenario: str,
    scheme: str = "jacobi",
    overrides: list[tuple[str, object]] = (),
    stick_damping: bool = False,
    robot_json: str | Path = REPO / "build" / "robot.json",
    fmus: dict[str, str | Path] | None = None,
) -> tuple[CosimResult, float]:
    """One scenario (name or path) with MuJoCo's body, coupled by the ensemble scheme `scheme`
    (hexapod_cosim.ensemble.SCHEMES); returns (the result, MuJoCo's largest servo error, rad). `fmus`: role -> FMU path (default: the scenario's, i.e. build/fmu)."""
    from hexapod_cosim.ensemble import SCHEMES
    from hexapod_cosim.scenario import load_scenario, resolve_fmus, run_scenario

    spec = load_scenario(str(scenario))
    paths = resolve_fmus(spec, fmus)
    plant = MuJoCoPlant(paths["plant"], mujoco_model.load_robot(robot_json), stick_damping=stick_damping)
    master_scheme, order = SCHEMES[scheme]
    result = run_scenario(spec, {**paths, "plant": plant}, list(overrides), scheme=master_scheme, order=order)
    return result, plant.tracking_error


def main() -> int:
    from hexapod_cosim.cli import add_sets
    from hexapod_cosim.ensemble import SCHEMES
    from hexapod_cosim.errors import HexapodCosimError

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario")
    parser.add_argument("--scheme", default="jacobi", choices=list(SCHEMES))
    parser.add_argument(
        "--stick-damping", action="store_true", help="MuJoCo's tangential damper = contact.stick_damping"
    )
    add_sets(parser, "set a parameter, e.g. plant.physics.step=0.001 (repeatable; overrides the scenario)")
    parser.add_argument("--robot", type=Path, default=REPO / "build" / "robot.json")
    parser.add_argument("-o", "--output", type=Path, help="write the result table as CSV")
    args = parser.parse_args()
    try:
        result, tracking = run(args.scenario, args.scheme, args.sets, args.stick_damping, args.robot)
    except HexapodCosimError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    if args.output:
        result.write_csv(args.output)
    data = result.data
    from hexapod_cosim import metrics as m

    print(f"{args.scenario} ({args.scheme}), MuJoCo's body; servo error <= {tracking:.2e} rad")
    for dof in m.DOF_NAMES:
        print(f"  RMS {dof} error: {m.dof_stats(data, dof).rms:.6g} {m.DOF_UNITS[dof]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
