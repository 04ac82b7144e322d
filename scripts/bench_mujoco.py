#!/usr/bin/env python3
"""Our plant beside MuJoCo on the same robot: real-time factors, ratio and a contact sanity line.

One run does everything (printed, never asserted; exit status 1 with a message on an error):

1. The joint trajectories. Standing 10 s: the joints held at their initial angles (the plant
   gets zero currents, its self-locking joints stay put; MuJoCo's servos hold the initial
   angles). Walking 40 s: one co-simulation of the plant and the PD controller
   (hexapod_cosim.run_cosimulation, gait.cycles 4, control.mode 1); per 10 ms communication
   step k the plant's inputs leg[i].<joint>.current (Jacobi master: the controller's outputs
   recorded at t_k) and its outputs leg[i].<joint>.angle at t_k.
2. The plant, for each engine (physics.engine 1 = reduced, 2 = rapier3d), standing and walking,
   replayed through fmpy's FMU2Slave with the recorded currents (setReal of the 18 currents,
   then doStep, per 10 ms step). Only the doStep calls are timed (time.perf_counter); best of 3
   runs (rapier: 1 run, it is slow).
3. MuJoCo (scripts/mujoco_model.py, the model generated from build/robot.json) on the same
   trajectories: per 10 ms chunk, the servos' targets ramp linearly from the recorded angle at
   t_k to the one at t_k+1 inside MuJoCo (an integrator actuator: act = angle_k is set at the
   chunk start, ctrl = the chunk's slope, which is also the velocity servo's feed-forward), and
   one mujoco.mj_step(m, d, nstep=10) call advances the chunk. Only the mj_step calls are timed;
   best of 3. The servo tracking error is measured in a separate, untimed pass that steps one
   1 ms step at a time (the same dynamics) and compares every step with its target.
4. The ratio plant RTF / MuJoCo RTF per engine and run, and a sanity line per engine after 2 s
   of standing: the mean static sinking and the sum of the contact normal forces against the
   weight and weight / (24 k).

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

def record_walk(plant: Path, controller: Path, legs: int) -> dict:
    """One co-simulation: currents[k] (the plant's inputs over [t_k, t_k+1]) and angles[k]
    (its outputs at t_k), k = 0..N (angles) / 0..N-1 (currents), plus the body's trajectory."""
    from hexapod_cosim import run_cosimulation

    result = run_cosimulation(
        {"plant": plant, "controller": controller},
        stop_time=WALK_S,
        step=STEP,
        parameters={"controller": {"gait.cycles": 4, "control.mode": 1}},
        progress=False,
    )
    names = [(i, j) for i in range(1, legs + 1) for j in JOINTS]
    # Jacobi master: the plant's input over [t_k, t_k+1] is the controller's output at t_k
    currents = np.stack([result[f"controller.leg[{i}].{j}.current"] for i, j in names], 1)[:-1]
    angles = np.stack([result[f"plant.leg[{i}].{j}.angle"] for i, j in names], 1)
    body = {c: result[f"plant.body.{c}"] for c in ("x", "y", "z", "yaw")}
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
            self.vr_current = [vr[f"leg[{i}].{j}.current"].valueReference
                               for i in range(1, legs + 1) for j in JOINTS]
            self.vr_angle = [vr[f"leg[{i}].{j}.angle"].valueReference
                             for i in range(1, legs + 1) for j in JOINTS]
            self.vr_force = [vr[f"leg[{i}].foot.force"].valueReference for i in range(1, legs + 1)]
            self.vr_pen = [vr[f"leg[{i}].foot.penetration"].valueReference
                           for i in range(1, legs + 1)]
            self.stick_damping = float(vr["contact.stick_damping"].start)
        except KeyError as exc:
            raise RuntimeError(f"{path} has no variable {exc} (an older plant FMU?)") from None

    def close(self) -> None:
        shutil.rmtree(self.unzipdir, ignore_errors=True)

    def run(self, engine: int, currents: np.ndarray, probe_step: int | None = None) -> dict:
        """Step through `currents` (one row per 10 ms step); returns the doStep time, the joint
        angles at every step (N+1 rows) and, at `probe_step`, the feet's forces and sinkings."""
        from fmpy.fmi2 import FMU2Slave

        slave = FMU2Slave(guid=self.md.guid, unzipDirectory=self.unzipdir,
                          modelIdentifier=self.md.coSimulation.modelIdentifier,
                          instanceName=f"plant_engine{engine}")
        n = len(currents)
        angles = np.empty((n + 1, currents.shape[1]))
        probe = None
        spent = 0.0
        slave.instantiate()
        try:
            slave.setInteger([self.vr_engine], [engine])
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
                    probe = {"force": slave.getReal(self.vr_force),
                             "penetration": slave.getReal(self.vr_pen)}
            slave.terminate()
        finally:
            slave.freeInstance()
        return {"time": spent, "angles": angles, "probe": probe}


# --- 3. MuJoCo --------------------------------------------------------------------------

class MuJoCo:
    def __init__(self, robot: dict, stick_damping: float):
        import mujoco

        self.mj = mujoco
        self.robot = robot
        self.gains = mujoco_model.servo_gains(robot)
        self.model, self.xml = mujoco_model.build_model(robot, gains=self.gains,
                                                        stick_damping=stick_damping)
        self.data = mujoco.MjData(self.model)
        self.key = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_KEY, "initial")
        self.substeps = int(round(STEP / self.model.opt.timestep))
        self.nj = len(mujoco_model.joint_names(robot))

    def reset(self) -> None:
        self.mj.mj_resetDataKeyframe(self.model, self.data, self.key)

    def contacts(self) -> tuple[int, float, float]:
        """(number of contacts, mean penetration -dist, sum of the normal forces)."""
        m, d = self.model, self.data
        f = np.zeros(6)
        total = 0.0
        for i in range(d.ncon):
            self.mj.mj_contactForce(m, d, i, f)
            total += f[0]
        pen = float(np.mean([-d.contact[i].dist for i in range(d.ncon)])) if d.ncon else 0.0
        return d.ncon, pen, total

    def run(self, angles: np.ndarray, probe_chunk: int | None = None) -> dict:
        """Follow `angles` (N+1 rows, one per 10 ms): per chunk act = angles[k], ctrl = slope,
        one mj_step of `substeps` steps. Returns the mj_step time, the chunk-end tracking error,
        the contacts at `probe_chunk` and the final body pose."""
        m, d, mj, nj = self.model, self.data, self.mj, self.nj
        slopes = np.diff(angles, axis=0) / STEP
        self.reset()
        spent = 0.0
        err = 0.0
        probe = None
        clock = time.perf_counter
        act, ctrl_pos, ctrl_vel, qj = d.act, d.ctrl[:nj], d.ctrl[nj:], d.qpos[7:]
        step, n = mj.mj_step, self.substeps
        for k in range(len(slopes)):
            act[:] = angles[k]
            ctrl_pos[:] = slopes[k]
            ctrl_vel[:] = slopes[k]
            t0 = clock()
            step(m, d, n)
            spent += clock() - t0
            e = np.abs(qj - angles[k + 1]).max()
            if e > err:
                err = e
            if k + 1 == probe_chunk:
                probe = self.contacts()
        return {"time": spent, "error": err, "probe": probe, "qpos": d.qpos.copy()}

    def tracking_error(self, angles: np.ndarray) -> tuple[float, float]:
        """Untimed: step one 1 ms step at a time; the largest |q - target| over all steps and
        joints, and the largest |q'| - |target'| ... returned as (max error, rms error)."""
        m, d, mj, nj = self.model, self.data, self.mj, self.nj
        slopes = np.diff(angles, axis=0) / STEP
        self.reset()
        worst, sq, count = 0.0, 0.0, 0
        for k in range(len(slopes)):
            d.act[:] = angles[k]
            d.ctrl[:nj] = slopes[k]
            d.ctrl[nj:] = slopes[k]
            for _ in range(self.substeps):
                mj.mj_step(m, d)
                e = d.qpos[7:] - d.act  # act is the target at the time reached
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
        print("error: mujoco is not installed (.venv/bin/pip install -r requirements-bench.txt)",
              file=sys.stderr)
        return 1
    import fmpy

    robot = mujoco_model.load_robot(args.robot)
    legs = len(robot["legs"])
    weight = robot["total_mass"] * robot["gravity"]
    points = legs * len(robot["legs"][0]["sole_points_from_knee"])
    k_point = robot["contact"]["stiffness_per_point"]
    expected_sinking = weight / (points * k_point)

    print(f"bench_mujoco, {datetime.datetime.now().astimezone():%Y-%m-%d %H:%M:%S %z}")
    print(f"machine: {machine()}; Python {platform.python_version()}, fmpy {fmpy.__version__}, "
          f"mujoco {mujoco.__version__}")

    # 1. trajectories
    t0 = time.perf_counter()
    walk = record_walk(args.plant, args.controller, legs)
    stand_steps = int(round(STAND_S / STEP))
    stand_currents = np.zeros((stand_steps, legs * len(JOINTS)))
    stand_angles = np.tile(np.array(mujoco_model.initial_angles(robot)), (stand_steps + 1, 1))
    wc, wa = walk["currents"], walk["angles"]
    rates = np.diff(wa, axis=0) / STEP
    print(f"\ntrajectories (10 ms steps): standing {STAND_S:g} s = {stand_steps} steps, joints at "
          f"their initial angles (zero currents); walking {WALK_S:g} s = {len(wc)} steps, "
          f"recorded from one PD co-simulation (gait.cycles 4, control.mode 1) in "
          f"{time.perf_counter() - t0:.1f} s wall")
    for j, joint in enumerate(JOINTS):
        sel = slice(j, None, len(JOINTS))
        print(f"  walking {joint:8}: angle {wa[:, sel].min():+.3f} .. {wa[:, sel].max():+.3f} rad, "
              f"|rate| <= {np.abs(rates[:, sel]).max():.3f} rad/s, current "
              f"{wc[:, sel].min():+.2f} .. {wc[:, sel].max():+.2f} A")
    b = walk["body"]
    print(f"  walking body (plant, recorded): advance y {b['y'][-1] - b['y'][0]:+.4f} m, "
          f"x {b['x'][-1] - b['x'][0]:+.4f} m, yaw {b['yaw'][-1]:+.5f} rad, "
          f"z {b['z'].min():.4f} .. {b['z'].max():.4f} m")

    # 2. the plant
    plant = Plant(args.plant, legs)
    probe_step = int(round(SETTLE_S / STEP))
    plant_rtf: dict[tuple[int, str], float] = {}
    plant_probe: dict[int, dict] = {}
    print(f"\nplant {args.plant} through fmpy FMU2Slave, physics.step "
          f"{robot['physics_step'] * 1e3:g} ms, 10 ms doStep; doStep time only")
    try:
        for engine, ename in ENGINES.items():
            runs = args.runs if engine == 1 else 1
            for label, cur, ang, secs in (("standing", stand_currents, stand_angles, STAND_S),
                                          ("walking", wc, wa, WALK_S)):
                times = []
                replay = 0.0
                for r in range(runs):
                    out = plant.run(engine, cur, probe_step if label == "standing" else None)
                    times.append(out["time"])
                    replay = max(replay, float(np.abs(out["angles"] - ang).max()))
                    if out["probe"] is not None:
                        plant_probe[engine] = out["probe"]
                rtf = secs / best(times)
                plant_rtf[(engine, label)] = rtf
                print(f"  engine {engine} ({ename:8}) {label:8} {secs:4.0f} s: "
                      f"{rtf:7.1f}x real time ({best(times) / (secs / STEP) * 1e6:7.1f} us per "
                      f"10 ms step, best of {runs}); joint angles vs the recording: max "
                      f"|diff| {replay:.1e} rad")
    finally:
        plant.close()

    # 3. MuJoCo
    sim = MuJoCo(robot, plant.stick_damping)
    m = sim.model
    g = sim.gains
    sr = m.geom_solref[m.ngeom - 1]
    print(f"\nMuJoCo {mujoco.__version__}: {m.nbody - 1} bodies, nv {m.nv}, {m.ngeom - 1} sole "
          f"spheres (r {mujoco_model.SOLE_RADIUS * 1e3:g} mm), integrator implicitfast, "
          f"timestep {m.opt.timestep * 1e3:g} ms, cone elliptic, impratio {m.opt.impratio:g}, "
          f"solver Newton (defaults)")
    print(f"  contact: solref direct \"{sr[0]:.6g} {sr[1]:.6g}\" (= k (1-d) A_hat, c (1-d) A_hat "
          f"for k {k_point:g} N/m, c {robot['contact']['damping_per_point']:g} N s/m, "
          f"A_hat {m.body_invweight0[m.geom_bodyid[m.ngeom - 1], 0]:.5g} 1/kg), solimp "
          f"\"{mujoco_model.SOLIMP_D:g} {mujoco_model.SOLIMP_D:g} {mujoco_model.SOLIMP_WIDTH:g}\", "
          f"condim 3, friction {robot['contact']['friction']:g}")
    print(f"  servos: kp {g.kp:g} N m/rad, kv {g.kv:g} N m s/rad (target ramps inside each "
          f"10 ms chunk, velocity feed-forward), armature {g.armature:g} kg m^2")
    worst, rms = sim.tracking_error(wa)
    print(f"  servo tracking error, walking, every 1 ms step (untimed pass): max {worst:.2e} rad, "
          f"rms {rms:.2e} rad")
    mj_rtf: dict[str, float] = {}
    mj_probe = None
    for label, ang, secs in (("standing", stand_angles, STAND_S), ("walking", wa, WALK_S)):
        times = []
        err = 0.0
        for r in range(args.runs):
            out = sim.run(ang, probe_step if label == "standing" else None)
            times.append(out["time"])
            err = max(err, out["error"])
            if out["probe"] is not None:
                mj_probe = out["probe"]
        mj_rtf[label] = secs / best(times)
        q = out["qpos"]
        yaw = 2.0 * np.arctan2(q[6], q[3])
        extra = ""
        if label == "walking":
            extra = (f"; body at the end: y {q[1]:+.4f} m, x {q[0]:+.4f} m, yaw {yaw:+.5f} rad "
                     f"(plant: {b['y'][-1]:+.4f}, {b['x'][-1]:+.4f}, {b['yaw'][-1]:+.5f})")
        print(f"  MuJoCo {label:8} {secs:4.0f} s: {mj_rtf[label]:7.1f}x real time "
              f"({best(times) / (secs / STEP) * 1e6:7.1f} us per 10 ms chunk, best of "
              f"{args.runs}); chunk-end tracking error {err:.1e} rad{extra}")

    # 4. ratio and sanity
    print("\nratio plant RTF / MuJoCo RTF (goal: reduced >= 1):")
    for engine, ename in ENGINES.items():
        cells = ", ".join(f"{label} {plant_rtf[(engine, label)] / mj_rtf[label]:.2f}"
                          for label in ("standing", "walking"))
        print(f"  engine {engine} ({ename:8}): {cells}")

    print(f"\nsanity after {SETTLE_S:g} s standing: weight {robot['total_mass']:g} kg x "
          f"{robot['gravity']:g} = {weight:.3f} N, expected sinking weight / ({points} x "
          f"{k_point:g}) = {expected_sinking * 1e3:.4f} mm")
    for engine, ename in ENGINES.items():
        p = plant_probe.get(engine)
        if p is None:
            print(f"  engine {engine} ({ename}): no probe")
            continue
        print(f"  {ename:9}: sinking {np.mean(p['penetration']) * 1e3:.4f} mm (mean of the 6 "
              f"foot.penetration, the deepest point per foot), sum of foot.force "
              f"{sum(p['force']):.3f} N ({sum(p['force']) / weight - 1:+.1e} of the weight)")
    if mj_probe is not None:
        ncon, pen, force = mj_probe
        print(f"  MuJoCo   : sinking {pen * 1e3:.4f} mm (mean -dist over {ncon} contacts), sum of "
              f"normal forces (mj_contactForce) {force:.3f} N ({force / weight - 1:+.1e} of the "
              f"weight)")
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
