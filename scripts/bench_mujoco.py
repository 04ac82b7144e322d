#!/usr/bin/env python3
"""Our plant beside MuJoCo on the same robot: real-time factors, ratio and a contact sanity line.

One run does everything (printed, never asserted; exit status 1 with a message on an error):

1. The joint trajectories. Standing 10 s: the joints held at their initial angles (the plant
   gets zero currents, its self-locking joints stay put; MuJoCo's servos hold the initial
   angles). Walking 40 s: one co-simulation of the plant and the PD controller
   (hexapod_cosim.run_cosimulation, gait.cycles 4, control.mode 1); per 10 ms communication
   step k the plant's inputs leg[i].<joint>.current (Jacobi master: the controller's outputs
   recorded at t_k) and its outputs leg[i].<joint>.angle at t_k. Every plant run here, this one
   included, uses physics.step = the JSON's physics_step, MuJoCo's timestep (a NOTE is printed
   when the plant's default differs, i.e. when the JSON is stale).
2. The plant, for each engine (physics.engine 1 = reduced, 2 = rapier3d), standing and walking,
   replayed through fmpy's FMU2Slave with the recorded currents (setReal of the 18 currents,
   then doStep, per 10 ms step). Only the doStep calls are timed (time.perf_counter); best of 3
   runs (rapier: 1 run, it is slow).
3. MuJoCo (scripts/mujoco_model.py, the model generated from build/robot.json) on the same
   trajectories: per 10 ms chunk, the servos' targets ramp linearly from the recorded angle at
   t_k to the one at t_k+1 inside MuJoCo (an integrator actuator: act = angle_k is set at the
   chunk start, ctrl = the chunk's slope, which is also the velocity servo's feed-forward), and
   one mujoco.mj_step(m, d, nstep=10) call advances the chunk. Only the mj_step calls are timed;
   best of 3, with the sparse constraint Jacobian (the model's) and the dense one (MuJoCo's
   "auto" choice for nv <= 60); the ratio takes the faster. A reference line gives the same
   model with the contacts disabled (what MuJoCo costs without them). The servo tracking error
   is measured in a separate, untimed pass that steps one physics step at a time (the same
   dynamics) and compares every step with its target; a cross-check line compares MuJoCo's walk
   with the plant's recorded one (body advance, height, pitch, roll).
4. The ratio plant RTF / MuJoCo RTF per engine and run, and a sanity line per engine after 2 s
   of standing: the mean static sinking (plant: the mean of the 6 leg[i].foot.penetration, each
   the deepest point of its foot; MuJoCo: the mean -dist of its contacts) and the sum of the
   contact normal forces, against the weight and weight / (24 k).

    .venv/bin/python scripts/bench_mujoco.py [--robot build/robot.json] [--plant FMU]
        [--controller FMU] [--runs 3]
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import shutil
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import mujoco_model  # noqa: E402  (scripts/mujoco_model.py)

#: communication step (the controller's period) and the two runs, s
STEP = 0.01
STAND_S = 10.0
WALK_S = 40.0
#: the sanity line is taken after this much standing, s
SETTLE_S = 2.0
ENGINES = {1: "reduced", 2: "rapier3d"}
#: the MuJoCo variant with the contacts disabled (the robot falls): a reference, not compared
NO_CONTACT = "contacts off"
JOINTS = ("rotating", "thigh", "shank")


def machine() -> str:
    cpu = "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        load = " ".join(Path("/proc/loadavg").read_text().split()[:3])
    except OSError:
        load = "?"
    return f"nproc {os.cpu_count()}, CPU {cpu}, load average {load}"


# --- 1. the trajectories -------------------------------------------------------------------


def record_walk(plant: Path, controller: Path, legs: int, physics_step: float) -> dict:
    """One co-simulation: currents[k] (the plant's inputs over [t_k, t_k+1]) and angles[k]
    (its outputs at t_k), k = 0..N (angles) / 0..N-1 (currents), plus the body's trajectory."""
    from hexapod_cosim import run_cosimulation

    result = run_cosimulation(
        {"plant": plant, "controller": controller},
        stop_time=WALK_S,
        step=STEP,
        parameters={"controller": {"gait.cycles": 4, "control.mode": 1}, "plant": {"physics.step": physics_step}},
        progress=False,
    )
    names = [(i, j) for i in range(1, legs + 1) for j in JOINTS]
    # Jacobi master: the plant's input over [t_k, t_k+1] is the controller's output at t_k
    currents = np.stack([result[f"controller.leg[{i}].{j}.current"] for i, j in names], 1)[:-1]
    angles = np.stack([result[f"plant.leg[{i}].{j}.angle"] for i, j in names], 1)
    body = {c: result[f"plant.body.{c}"] for c in ("x", "y", "z", "yaw", "pitch", "roll")}
    return {"currents": currents, "angles": angles, "body": body, "wall": result.wall_time}


# --- 2. the plant through fmpy's low-level API ---------------------------------------------


class Plant:
    """HexapodPlant.fmu, extracted once; `run` instantiates a fresh slave per run."""

    def __init__(self, path: Path, legs: int):
        from fmpy import extract, read_model_description

        if not path.is_file():
            raise FileNotFoundError(f"{path} not found (make fmus builds it)")
        self.md = read_model_description(str(path))
        self.unzipdir = extract(str(path))
        vr = {v.name: v for v in self.md.modelVariables}
        try:
            self.vr_engine = vr["physics.engine"].valueReference
            self.vr_step = vr["physics.step"].valueReference
            self.vr_current = [vr[f"leg[{i}].{j}.current"].valueReference for i in range(1, legs + 1) for j in JOINTS]
            self.vr_angle = [vr[f"leg[{i}].{j}.angle"].valueReference for i in range(1, legs + 1) for j in JOINTS]
            self.physics_step = float(vr["physics.step"].start)
            self.vr_force = [vr[f"leg[{i}].foot.force"].valueReference for i in range(1, legs + 1)]
            self.vr_pen = [vr[f"leg[{i}].foot.penetration"].valueReference for i in range(1, legs + 1)]
        except KeyError as exc:
            raise RuntimeError(f"{path} has no variable {exc} (an older plant FMU?)") from None

    def close(self) -> None:
        shutil.rmtree(self.unzipdir, ignore_errors=True)

    def run(self, engine: int, physics_step: float, currents: np.ndarray, probe_step: int | None = None) -> dict:
        """Step through `currents` (one row per 10 ms step) with the engine `engine` at the
        physics step `physics_step`; returns the doStep time, the joint
        angles at every step (N+1 rows) and, at `probe_step`, the feet's forces and sinkings."""
        from fmpy.fmi2 import FMU2Slave

        slave = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.unzipdir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=f"plant_engine{engine}",
        )
        n = len(currents)
        angles = np.empty((n + 1, currents.shape[1]))
        probe = None
        spent = 0.0
        slave.instantiate()
        try:
            slave.setInteger([self.vr_engine], [engine])
            slave.setReal([self.vr_step], [physics_step])
            slave.setupExperiment(startTime=0.0, stopTime=n * STEP)
            slave.enterInitializationMode()
            slave.exitInitializationMode()
            vr_cur, vr_ang = self.vr_current, self.vr_angle
            angles[0] = slave.getReal(vr_ang)
            do_step = slave.doStep
            clock = time.perf_counter
            for k in range(n):
                slave.setReal(vr_cur, currents[k].tolist())
                t0 = clock()
                do_step(k * STEP, STEP)
                spent += clock() - t0
                angles[k + 1] = slave.getReal(vr_ang)
                if k + 1 == probe_step:
                    probe = {"force": slave.getReal(self.vr_force), "penetration": slave.getReal(self.vr_pen)}
            slave.terminate()
        finally:
            slave.freeInstance()
        return {"time": spent, "angles": angles, "probe": probe}


# --- 3. MuJoCo --------------------------------------------------------------------------


class MuJoCo:
    """The MuJoCo model of scripts/mujoco_model.py; `variants`: label -> MjModel (the same model
    with another solver option)."""

    def __init__(self, robot: dict, **options):
        """`options`: further arguments of mujoco_model.build_model (e.g. stick_damping)."""
        import mujoco

        self.mj = mujoco
        self.gains = mujoco_model.servo_gains(robot)
        self.model, self.xml, self.contacts = mujoco_model.build_model(robot, gains=self.gains, **options)
        self.variants = {
            "sparse Jacobian": self.model,
            "dense Jacobian": mujoco.MjModel.from_xml_string(self.xml.replace('jacobian="sparse"', 'jacobian="dense"')),
            # a reference only (not a benchmark of the robot): the cost without any contact
            NO_CONTACT: mujoco.MjModel.from_xml_string(
                self.xml.replace('jacobian="sparse"/>', 'jacobian="sparse"><flag contact="disable"/></option>')
            ),
        }
        self.data = {label: mujoco.MjData(m) for label, m in self.variants.items()}
        self.substeps = int(round(STEP / self.model.opt.timestep))
        self.nj = len(mujoco_model.joint_names(robot))

    def reset(self, label: str) -> None:
        m = self.variants[label]
        self.mj.mj_resetDataKeyframe(m, self.data[label], self.mj.mj_name2id(m, self.mj.mjtObj.mjOBJ_KEY, "initial"))

    def contacts_now(self, label: str) -> tuple[int, float, float]:
        """(number of contacts, mean penetration -dist, sum of the normal forces)."""
        m, d = self.variants[label], self.data[label]
        f = np.zeros(6)
        total = 0.0
        for i in range(d.ncon):
            self.mj.mj_contactForce(m, d, i, f)
            total += f[0]
        pen = float(np.mean([-d.contact[i].dist for i in range(d.ncon)])) if d.ncon else 0.0
        return d.ncon, pen, total

    def run(self, label: str, angles: np.ndarray, probe_chunk: int | None = None) -> dict:
        """Follow `angles` (N+1 rows, one per 10 ms): per chunk act = angles[k], ctrl = slope,
        one mj_step of `substeps` steps (the only call timed). Returns the time, the chunk-end
        tracking error, the contacts at `probe_chunk` and the body's height and small-angle
        rotation vector at every chunk end."""
        m, d, mj, nj = self.variants[label], self.data[label], self.mj, self.nj
        slopes = np.diff(angles, axis=0) / STEP
        self.reset(label)
        n_chunks = len(slopes)
        z = np.empty(n_chunks + 1)
        x = np.empty(n_chunks + 1)
        rot = np.empty((n_chunks + 1, 3))
        z[0], x[0], rot[0] = d.qpos[2], d.qpos[0], 2.0 * d.qpos[4:7] * np.sign(d.qpos[3])
        spent = 0.0
        err = 0.0
        probe = None
        clock = time.perf_counter
        act, ctrl_pos, ctrl_vel, qpos = d.act, d.ctrl[:nj], d.ctrl[nj:], d.qpos
        step, n = mj.mj_step, self.substeps
        for k in range(n_chunks):
            act[:] = angles[k]
            ctrl_pos[:] = slopes[k]
            ctrl_vel[:] = slopes[k]
            t0 = clock()
            step(m, d, n)
            spent += clock() - t0
            err = max(err, float(np.abs(qpos[7:] - angles[k + 1]).max()))
            z[k + 1] = qpos[2]
            x[k + 1] = qpos[0]
            rot[k + 1] = 2.0 * qpos[4:7] * np.sign(qpos[3])
            if k + 1 == probe_chunk:
                probe = self.contacts_now(label)
        return {"time": spent, "error": err, "probe": probe, "qpos": qpos.copy(), "z": z, "x": x, "rot": rot}

    def tracking_error(self, angles: np.ndarray) -> tuple[float, float]:
        """Untimed: one physics step at a time; (max, rms) of q - target over all steps and
        joints (after a step, act is the target at the time reached)."""
        label = next(iter(self.variants))
        m, d, mj, nj = self.variants[label], self.data[label], self.mj, self.nj
        slopes = np.diff(angles, axis=0) / STEP
        self.reset(label)
        worst, sq, count = 0.0, 0.0, 0
        for k in range(len(slopes)):
            d.act[:] = angles[k]
            d.ctrl[:nj] = slopes[k]
            d.ctrl[nj:] = slopes[k]
            for _ in range(self.substeps):
                mj.mj_step(m, d)
                e = d.qpos[7:] - d.act
                worst = max(worst, float(np.abs(e).max()))
                sq += float(e @ e)
                count += nj
        return worst, (sq / count) ** 0.5


def best(times: list[float]) -> float:
    return min(times)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", type=Path, default=Path("build/robot.json"))
    parser.add_argument("--plant", type=Path, default=Path("build/fmu/HexapodPlant.fmu"))
    parser.add_argument("--controller", type=Path, default=Path("build/fmu/HexapodController.fmu"))
    parser.add_argument("--runs", type=int, default=3, help="timed runs (best of), default 3")
    args = parser.parse_args()

    try:
        import mujoco
    except ImportError:
        print("error: mujoco is not installed (make venv installs it from requirements.txt)", file=sys.stderr)
        return 1
    import fmpy

    robot = mujoco_model.load_robot(args.robot)
    legs = len(robot["legs"])
    weight = robot["total_mass"] * robot["gravity"]
    points = legs * len(robot["legs"][0]["sole_points_from_knee"])
    k_point = robot["contact"]["stiffness_per_point"]
    expected_sinking = weight / (points * k_point)

    print(f"bench_mujoco, {datetime.datetime.now().astimezone():%Y-%m-%d %H:%M:%S %z}")
    print(
        f"machine: {machine()}; Python {platform.python_version()}, fmpy {fmpy.__version__}, "
        f"mujoco {mujoco.__version__}"
    )

    # 1. trajectories
    t0 = time.perf_counter()
    # both engines and MuJoCo at the JSON's physics step (the plant's default when the JSON is
    # fresh: cargo xtask robot prints it)
    physics_step = robot["physics_step"]
    walk = record_walk(args.plant, args.controller, legs, physics_step)
    stand_steps = int(round(STAND_S / STEP))
    stand_currents = np.zeros((stand_steps, legs * len(JOINTS)))
    stand_angles = np.tile(np.array(mujoco_model.initial_angles(robot)), (stand_steps + 1, 1))
    wc, wa = walk["currents"], walk["angles"]
    rates = np.diff(wa, axis=0) / STEP
    print(
        f"\ntrajectories (10 ms steps, plant physics.step {physics_step * 1e3:g} ms): standing "
        f"{STAND_S:g} s = {stand_steps} steps, joints at their initial angles (zero currents); "
        f"walking {WALK_S:g} s = {len(wc)} steps, recorded from one PD co-simulation "
        f"(gait.cycles 4, control.mode 1) in {time.perf_counter() - t0:.1f} s wall"
    )
    for j, joint in enumerate(JOINTS):
        sel = slice(j, None, len(JOINTS))
        print(
            f"  walking {joint:8}: angle {wa[:, sel].min():+.3f} .. {wa[:, sel].max():+.3f} rad, "
            f"|rate| <= {np.abs(rates[:, sel]).max():.3f} rad/s, current "
            f"{wc[:, sel].min():+.2f} .. {wc[:, sel].max():+.2f} A"
        )
    b = walk["body"]
    print(
        f"  walking body (plant, recorded): advance y {b['y'][-1] - b['y'][0]:+.4f} m, "
        f"x {b['x'][-1] - b['x'][0]:+.4f} m, yaw {b['yaw'][-1]:+.5f} rad, "
        f"z {b['z'].min():.4f} .. {b['z'].max():.4f} m"
    )

    # 2. the plant
    plant = Plant(args.plant, legs)
    probe_step = int(round(SETTLE_S / STEP))
    plant_rtf: dict[tuple[int, str], float] = {}
    plant_probe: dict[int, dict] = {}
    print(
        f"\nplant {args.plant} through fmpy FMU2Slave, physics.step "
        f"{physics_step * 1e3:g} ms (the JSON's physics_step, MuJoCo's timestep), 10 ms "
        f"doStep; doStep time only"
    )
    if abs(plant.physics_step - physics_step) > 1e-12:
        print(
            f"  NOTE: the plant's default physics.step is {plant.physics_step * 1e3:g} ms, "
            f"{args.robot} says {physics_step * 1e3:g} ms: is it stale? (cargo xtask robot > "
            f"{args.robot}); all runs here use {physics_step * 1e3:g} ms"
        )
    try:
        for engine, ename in ENGINES.items():
            runs = args.runs if engine == 1 else 1
            for label, cur, ang, secs in (
                ("standing", stand_currents, stand_angles, STAND_S),
                ("walking", wc, wa, WALK_S),
            ):
                times = []
                replay = 0.0
                for _ in range(runs):
                    out = plant.run(engine, physics_step, cur, probe_step if label == "standing" else None)
                    times.append(out["time"])
                    replay = max(replay, float(np.abs(out["angles"] - ang).max()))
                    if out["probe"] is not None:
                        plant_probe[engine] = out["probe"]
                rtf = secs / best(times)
                plant_rtf[(engine, label)] = rtf
                print(
                    f"  engine {engine} ({ename:8}) {label:8} {secs:4.0f} s: "
                    f"{rtf:7.1f}x real time ({best(times) / (secs / STEP) * 1e6:7.1f} us per "
                    f"10 ms step, best of {runs}); joint angles vs the recording: max "
                    f"|diff| {replay:.1e} rad"
                )
    finally:
        plant.close()

    # 3. MuJoCo
    sim = MuJoCo(robot)
    m = sim.model
    g = sim.gains
    sole = next(iter(sim.contacts.values()))
    stiff = [c.stiffness for c in sim.contacts.values()]
    print(
        f"\nMuJoCo {mujoco.__version__} (scripts/mujoco_model.py from {args.robot}): "
        f"{m.nbody - 1} bodies, nv {m.nv}, {m.ngeom - 1} sole spheres "
        f"(r {mujoco_model.SOLE_RADIUS * 1e3:g} mm), integrator implicitfast, timestep "
        f"{m.opt.timestep * 1e3:g} ms, solver Newton, cone elliptic, impratio {m.opt.impratio:g}"
    )
    print(
        f"  contact, direct form (leg 1; the shanks' A_hat differ by up to "
        f"{max(stiff) / min(stiff) - 1:.1e}): solref "
        f'"{-sole.stiffness:.6g} {-sole.damping:.6g}" = (-k, -c) (1-d) A_hat, solimp '
        f'"{sole.impedance:.4f} {sole.impedance:.4f} {mujoco_model.SOLIMP_WIDTH:g}" '
        f"(d from the deformation inertia m_d = c dt = {sole.deformation_mass:g} kg), for "
        f"k {k_point:g} N/m, c {robot['contact']['damping_per_point']:g} N s/m; condim 3, "
        f"friction {robot['contact']['friction']:g}"
    )
    print(
        f"  servos: kp {g.kp:g} N m/rad, kv {g.kv:g} N m s/rad, armature {g.armature:g} kg m^2; "
        f"per 10 ms chunk the target ramps linearly inside MuJoCo (integrator actuator, act = "
        f"angle at the chunk start, ctrl = slope, also the velocity feed-forward), one "
        f"mj_step(m, d, nstep={sim.substeps}) per chunk"
    )
    worst, rms = sim.tracking_error(wa)
    print(
        f"  servo tracking error, walking, every {m.opt.timestep * 1e3:g} ms step (untimed "
        f"pass): max {worst:.2e} rad, rms {rms:.2e} rad"
    )
    mj_rtf: dict[tuple[str, str], float] = {}
    mj_probe = None
    walk_out = None
    for variant in sim.variants:
        for label, ang, secs in (("standing", stand_angles, STAND_S), ("walking", wa, WALK_S)):
            if variant == NO_CONTACT and label == "walking":
                continue
            times = []
            err = 0.0
            for _ in range(args.runs if variant != NO_CONTACT else 1):
                out = sim.run(variant, ang, probe_step if label == "standing" else None)
                times.append(out["time"])
                err = max(err, out["error"])
                if out["probe"] is not None and mj_probe is None:
                    mj_probe = out["probe"]
            if label == "walking" and walk_out is None:
                walk_out = out
            rtf = secs / best(times)
            line = (
                f"  MuJoCo {variant:15} {label:8} {secs:4.0f} s: {rtf:7.1f}x real time "
                f"({best(times) / (secs / STEP) * 1e6:7.1f} us per 10 ms chunk, best of "
                f"{len(times)})"
            )
            if variant == NO_CONTACT:
                print(line + "; reference only: the robot falls freely, no contact is computed")
                continue
            mj_rtf[(variant, label)] = rtf
            print(line + f"; chunk-end tracking error {err:.1e} rad")
    q = walk_out["qpos"]
    dz = walk_out["z"] - b["z"]
    rot = walk_out["rot"]
    rms = lambda x: float(np.sqrt(np.mean(np.square(x))))  # noqa: E731
    print(
        f"  same robot? MuJoCo's walk vs the plant's (reduced, recorded): body y at the end "
        f"{q[1]:+.4f} m vs {b['y'][-1]:+.4f} m; height {dz.mean() * 1e3:+.4f} mm mean, "
        f"{rms(dz) * 1e3:.4f} mm RMS apart (plant's height varies by {b['z'].std() * 1e3:.3f} "
        f"mm RMS); pitch {rms(rot[:, 0] - b['pitch']):.1e} rad, roll "
        f"{rms(-rot[:, 1] - b['roll']):.1e} rad RMS apart (plant's vary by "
        f"{b['pitch'].std():.1e}, {b['roll'].std():.1e} rad RMS)"
    )
    # the open-loop PD walk's drift (what tests/test_engines.py's walk_pd compares between the
    # plant's engines, where nothing corrects x and yaw): a third engine's value beside ours
    print(
        f"  open-loop drift (nothing corrects x and yaw in the PD walk): RMS x - x0 MuJoCo "
        f"{rms(walk_out['x'] - walk_out['x'][0]) * 1e3:.2f} mm vs plant {rms(b['x'] - b['x'][0]) * 1e3:.2f} mm; "
        f"RMS yaw MuJoCo {rms(rot[:, 2] - rot[0, 2]) * 1e3:.2f} mrad vs plant "
        f"{rms(b['yaw'] - b['yaw'][0]) * 1e3:.2f} mrad"
    )

    # 4. ratio and sanity
    compared = [v for v in sim.variants if v != NO_CONTACT]
    fastest = {label: max(compared, key=lambda v: mj_rtf[(v, label)]) for label in ("standing", "walking")}
    print("\nratio plant RTF / MuJoCo RTF (MuJoCo's faster variant; goal: reduced >= 1):")
    for engine, ename in ENGINES.items():
        cells = ", ".join(
            f"{label} {plant_rtf[(engine, label)] / mj_rtf[(fastest[label], label)]:.2f}"
            f" ({plant_rtf[(engine, label)]:.1f}x / {mj_rtf[(fastest[label], label)]:.1f}x, "
            f"{fastest[label]})"
            for label in ("standing", "walking")
        )
        print(f"  engine {engine} ({ename:8}): {cells}")

    print(
        f"\nsanity after {SETTLE_S:g} s standing: weight {robot['total_mass']:g} kg x "
        f"{robot['gravity']:g} = {weight:.3f} N, expected sinking weight / ({points} x "
        f"{k_point:g}) = {expected_sinking * 1e3:.4f} mm"
    )
    for engine, ename in ENGINES.items():
        p = plant_probe.get(engine)
        if p is None:
            print(f"  engine {engine} ({ename}): no probe")
            continue
        print(
            f"  {ename:9}: sinking {np.mean(p['penetration']) * 1e3:.4f} mm (mean of the 6 "
            f"foot.penetration, the deepest point per foot), sum of foot.force "
            f"{sum(p['force']):.3f} N ({sum(p['force']) / weight - 1:+.1e} of the weight)"
        )
    if mj_probe is not None:
        ncon, pen, force = mj_probe
        print(
            f"  MuJoCo   : sinking {pen * 1e3:.4f} mm (mean -dist over {ncon} contacts), sum of "
            f"normal forces (mj_contactForce) {force:.3f} N ({force / weight - 1:+.1e} of the "
            f"weight)"
        )
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except SystemExit:
        raise
    except KeyboardInterrupt:
        sys.exit(130)
    except Exception as exc:  # noqa: BLE001 - a benchmark reports, it does not trace back
        print(f"error: {type(exc).__name__}: {exc}", file=sys.stderr)
        sys.exit(1)
