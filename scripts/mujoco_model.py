#!/usr/bin/env python3
"""A MuJoCo model (MJCF) of our hexapod, generated from `cargo xtask robot`'s JSON.

Every robot number comes from the JSON (build/robot.json by default): nothing about the robot is
typed here. The model:

* 19 bodies: the body on a free joint (mass and principal inertia at its CoM, the body frame's
  origin) and per leg the rotating link, the thigh and the shank, chained by hinges (position,
  axis and range from the JSON). Each link's frame is at its joint with the body's orientation
  at the zero configuration, as in the JSON, so a link's <inertial> is the JSON's com, mass and
  principal inertia as they stand. The keyframe "initial" holds the initial joint angles and the
  body at `initial.body_z` (the soles then sink by the static sinking, as in the plant).
* Contacts: the 4 sole points of each leg as spheres of radius SOLE_RADIUS on the shank, the
  centre raised by the radius so that the sphere's lowest point is the sole point, against a
  ground plane. Only sole-vs-floor pairs collide (contype/conaffinity), never link-vs-link.
* The paper's contact, a spring k and damper c per point (N/m, N s/m) with friction mu, in
  MuJoCo's *direct* solref form, solref = "-stiffness -damping" (negative numbers;
  MuJoCo documentation, Modeling > Solver parameters > Reference: "If negative it is in the
  'direct' (-stiffness, -damping) format", b = damping / d_width, k = stiffness d(r) / d_width^2),
  with a constant impedance d = solimp[0] = solimp[1] = SOLIMP_D. Those two numbers are NOT
  N/m and N s/m: MuJoCo's constraint force of a contact row is f = (k r' + b r'' ...) / R, i.e.
  (Computation chapter, soft constraints) f = R^-1 (a_ref - a) with a_ref = b v + k delta,
  R = (1 - d)/d * A_hat, where A_hat is MuJoCo's approximate inverse inertia of the row
  (mj_diagApprox: body_invweight0 of the shank, translational, computed at qpos0; the floor adds
  0). With d_width = d:
        f_n = (stiffness delta + damping delta') / ((1 - d) A_hat)  +  d / ((1 - d) A_hat) delta''
  so the paper's spring and damper are stiffness = k (1 - d) A_hat, damping = c (1 - d) A_hat
  (per shank, since A_hat is per body), which gives exactly f_n = k delta at rest (the sinking
  is weight / (24 k)) and c delta' in motion; the last term is MuJoCo's "deformation inertia"
  (a mass d / ((1 - d) A_hat) ~ 100 / A_hat kg at d = 0.99), which keeps the explicit
  reference stable at a 1 ms step (d b dt = c (1-d) A_hat dt << 2) and only slows the contact's
  fast mode; the paper's slow mode k / c = 10 1/s is unchanged. The literal
  solref = "-1e5 -1e4" would be a spring ~100x stiffer than the paper's (delta ~ 1 um).
  `contact_solref(..., calibrated=False)` builds that literal form for comparison.
* Friction: elliptic cones, condim 3, mu from the JSON. The friction rows of an elliptic cone
  have no spring (MuJoCo: "the stiffness is always 0", only the damping of solref acts), so a
  sticking sole is held by a tangential damper c_t = impratio * c; impratio =
  stick_damping / c makes it the plant's `contact.stick_damping` (1e6 N s/m: below mu f_n the
  point creeps at F_t / stick_damping, as in the plant), up to mu f_n (the cone).
* Joints: the plant's joints are self-locking (kinematically prescribed), so here each hinge
  is driven by a stiff servo that follows a prescribed angle trajectory: two actuators per
  joint, a position servo kp (target - q) whose target is the actuator's activation (an
  integrator, act' = ctrl, so a constant ctrl over a chunk of steps makes the target a linear
  ramp inside MuJoCo) and a velocity servo kv (ctrl - q') with the same ctrl as velocity
  feed-forward. kv is treated implicitly by the implicitfast integrator; kp is explicit, and
  with kv >> armature / dt the position error of a step decays by (1 - kp dt / kv), so
  kp = SERVO_KP_FRACTION * kv / dt. See `servo_gains`.
* Integrator implicitfast, timestep = the JSON's physics_step.

    .venv/bin/python scripts/mujoco_model.py [build/robot.json] [-o hexapod.xml]

prints (or writes) the MJCF with the calibrated contact.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import quoteattr

#: Sole sphere radius, m: small against the sinking scale is not needed (the sphere's lowest
#: point is the sole point and MuJoCo's sphere-plane distance is exact), 1 mm keeps the contact
#: frame well defined.
SOLE_RADIUS = 1e-3
#: The contact impedance d (constant: solimp = "d d width").
SOLIMP_D = 0.99
SOLIMP_WIDTH = 0.001
#: Velocity servo gain, N m s/rad, and the position gain as a fraction of kv / dt (see above).
SERVO_KV = 3000.0
SERVO_KP_FRACTION = 0.5
#: Joint armature, kg m^2 (reflected rotor inertia; acts on the joint coordinate only).
ARMATURE = 1.0


def load_robot(path: str | Path) -> dict:
    """The robot JSON of `cargo xtask robot`; raises SystemExit with a message if unusable."""
    path = Path(path)
    try:
        robot = json.loads(path.read_text())
    except FileNotFoundError:
        raise SystemExit(f"error: {path} not found (make it with: cargo xtask robot > {path})")
    except json.JSONDecodeError as exc:
        raise SystemExit(f"error: {path} is not JSON: {exc}")
    for key in ("body", "legs", "contact", "initial", "physics_step", "gravity", "total_mass"):
        if key not in robot:
            raise SystemExit(f"error: {path} has no '{key}' (is it `cargo xtask robot`'s output?)")
    return robot


def joint_names(robot: dict) -> list[str]:
    """The 18 hinge names in qpos / actuator order (leg 1 rotating, thigh, shank, leg 2 ...)."""
    return [link["name"] for leg in robot["legs"] for link in leg["links"]]


def initial_angles(robot: dict) -> list[float]:
    return [link["initial_angle"] for leg in robot["legs"] for link in leg["links"]]


@dataclass(frozen=True)
class ServoGains:
    kp: float  # N m/rad
    kv: float  # N m s/rad
    armature: float  # kg m^2


def servo_gains(robot: dict, kv: float = SERVO_KV, kp_fraction: float = SERVO_KP_FRACTION,
                armature: float = ARMATURE) -> ServoGains:
    """kp = kp_fraction * kv / dt: with the implicit damper kv dominating the joint's inertia, a
    position error decays by (1 - kp dt / kv) per step (deadbeat at 1, unstable beyond 2)."""
    return ServoGains(kp=kp_fraction * kv / robot["physics_step"], kv=kv, armature=armature)


def _v(x) -> str:
    return " ".join(repr(float(c)) for c in x)


def _sub(a, b):
    return [x - y for x, y in zip(a, b)]


def contact_solref(robot: dict, a_hat: float, calibrated: bool = True) -> tuple[float, float]:
    """The direct-form solref (negative) of a sole point on a shank whose MuJoCo inverse weight
    (body_invweight0, translational) is `a_hat`: calibrated so that the normal force is the
    paper's k delta + c delta' (see the module docstring), or the literal (-k, -c)."""
    k = robot["contact"]["stiffness_per_point"]
    c = robot["contact"]["damping_per_point"]
    if not calibrated:
        return -k, -c
    scale = (1.0 - SOLIMP_D) * a_hat
    return -k * scale, -c * scale


def build_mjcf(robot: dict, shank_a_hat: dict[str, float] | None = None, *,
               gains: ServoGains | None = None, stick_damping: float | None = None,
               calibrated: bool = True) -> str:
    """The MJCF text. `shank_a_hat`: shank body name -> MuJoCo's translational body_invweight0
    (from a first compile, see `build_model`); None writes placeholder solrefs.
    `stick_damping`: the plant's tangential stick damper (N s/m), giving impratio; None = 1."""
    gains = gains or servo_gains(robot)
    contact = robot["contact"]
    mu = contact["friction"]
    impratio = 1.0 if stick_damping is None else stick_damping / contact["damping_per_point"]
    body = robot["body"]
    lines = [
        '<mujoco model="hexapod">',
        '  <!-- generated by scripts/mujoco_model.py from the robot JSON of cargo xtask robot -->',
        '  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>',
        f'  <option timestep="{robot["physics_step"]!r}" integrator="implicitfast" '
        f'gravity="0 0 {-robot["gravity"]!r}" cone="elliptic" impratio="{impratio!r}"/>',
        '  <default>',
        f'    <joint armature="{gains.armature!r}" damping="0"/>',
        # sole spheres: collide with the floor only (contype 1 vs the floor's conaffinity 1;
        # their conaffinity 0 keeps them from colliding with each other); priority 1 so that
        # their contact parameters are used, not mixed with the floor's.
        f'    <geom type="sphere" size="{SOLE_RADIUS!r}" contype="1" conaffinity="0" condim="3" '
        f'priority="1" friction="{mu!r} 0 0" '
        f'solimp="{SOLIMP_D!r} {SOLIMP_D!r} {SOLIMP_WIDTH!r} 0.5 2"/>',
        '  </default>',
        '  <worldbody>',
        f'    <geom name="floor" type="plane" size="0 0 1" contype="0" conaffinity="1" '
        f'condim="3" friction="{mu!r} 0 0"/>',
        f'    <body name="body" pos="0 0 {robot["initial"]["body_z"]!r}">',
        '      <freejoint name="root"/>',
        f'      <inertial pos="{_v(body["com"])}" mass="{body["mass"]!r}" '
        f'diaginertia="{_v(body["inertia"])}"/>',
    ]
    for leg in robot["legs"]:
        parent_origin = [0.0, 0.0, 0.0]
        indent = "      "
        depth = 0
        for j, link in enumerate(leg["links"]):
            name = link["name"]
            lo, hi = link["range"]
            lines += [
                f'{indent}<body name={quoteattr(name)} pos="{_v(_sub(link["joint"], parent_origin))}">',
                f'{indent}  <joint name={quoteattr(name)} type="hinge" axis="{_v(link["axis"])}" '
                f'range="{lo!r} {hi!r}"/>',
                f'{indent}  <inertial pos="{_v(link["com"])}" mass="{link["mass"]!r}" '
                f'diaginertia="{_v(link["inertia"])}"/>',
            ]
            if j == len(leg["links"]) - 1:  # the shank carries the sole points (from the knee)
                if shank_a_hat is None:
                    sr = (-1.0, -1.0)
                else:
                    sr = contact_solref(robot, shank_a_hat[name], calibrated)
                for p, point in enumerate(leg["sole_points_from_knee"]):
                    centre = [point[0], point[1], point[2] + SOLE_RADIUS]
                    lines.append(
                        f'{indent}  <geom name="{name}_sole{p + 1}" pos="{_v(centre)}" '
                        f'solref="{sr[0]!r} {sr[1]!r}"/>'
                    )
            parent_origin = link["joint"]
            indent += "  "
            depth += 1
        for _ in range(depth):
            indent = indent[:-2]
            lines.append(f"{indent}</body>")
    lines += ['    </body>', '  </worldbody>', '  <actuator>']
    names = joint_names(robot)
    # position servos: force = kp act - kp q, act' = ctrl (integrator), the target is act
    for n in names:
        lines.append(
            f'    <general name="{n}_pos" joint="{n}" dyntype="integrator" gaintype="fixed" '
            f'gainprm="{gains.kp!r}" biastype="affine" biasprm="0 {-gains.kp!r} 0"/>'
        )
    # velocity servos: force = kv (ctrl - q'), ctrl = the target's rate (feed-forward)
    for n in names:
        lines.append(f'    <velocity name="{n}_vel" joint="{n}" kv="{gains.kv!r}"/>')
    lines.append('  </actuator>')
    qpos = [0.0, 0.0, robot["initial"]["body_z"], 1.0, 0.0, 0.0, 0.0] + initial_angles(robot)
    act = initial_angles(robot)
    lines += [
        '  <keyframe>',
        f'    <key name="initial" qpos="{_v(qpos)}" act="{_v(act)}"/>',
        '  </keyframe>',
        '</mujoco>',
    ]
    return "\n".join(lines) + "\n"


def shank_inverse_weights(robot: dict, model) -> dict[str, float]:
    """MuJoCo's translational body_invweight0 of every shank (what mj_diagApprox uses as the
    contact row's A_hat; the floor, world body, adds 0)."""
    import mujoco

    shanks = [leg["links"][-1]["name"] for leg in robot["legs"]]
    return {
        s: float(model.body_invweight0[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, s), 0])
        for s in shanks
    }


def build_model(robot: dict, *, gains: ServoGains | None = None,
                stick_damping: float | None = None, calibrated: bool = True):
    """(mujoco.MjModel, MJCF text): compiled twice, the first time to read the shanks'
    inverse weights for the contact calibration."""
    import mujoco

    first = mujoco.MjModel.from_xml_string(build_mjcf(robot, None, gains=gains,
                                                      stick_damping=stick_damping))
    a_hat = shank_inverse_weights(robot, first)
    xml = build_mjcf(robot, a_hat, gains=gains, stick_damping=stick_damping,
                     calibrated=calibrated)
    return mujoco.MjModel.from_xml_string(xml), xml


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("robot", nargs="?", default="build/robot.json", type=Path)
    parser.add_argument("-o", "--output", type=Path, help="write the MJCF here (default: stdout)")
    parser.add_argument("--stick-damping", type=float, default=None,
                        help="tangential stick damper, N s/m (the plant's contact.stick_damping)")
    args = parser.parse_args()
    robot = load_robot(args.robot)
    try:
        _, xml = build_model(robot, stick_damping=args.stick_damping)
    except ImportError:
        xml = build_mjcf(robot, None, stick_damping=args.stick_damping)
        print("warning: mujoco is not installed: the contact solrefs are placeholders",
              file=sys.stderr)
    if args.output:
        args.output.write_text(xml)
    else:
        sys.stdout.write(xml)
    return 0


if __name__ == "__main__":
    sys.exit(main())
