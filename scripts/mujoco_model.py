#!/usr/bin/env python3
"""A MuJoCo model (MJCF) of our hexapod, generated from `cargo xtask robot`'s JSON.

Every robot number comes from the JSON (build/robot.json by default); nothing about the robot is
typed here. What the model is, and why:

Bodies. 19 bodies: the body on a free joint (mass and principal inertia at its CoM, the body
frame's origin) and per leg the rotating link, the thigh and the shank, chained by hinges
(position, axis, range from the JSON). Each link frame is at its joint with the body's
orientation at the zero configuration, as in the JSON, so a link's <inertial> is the JSON's com,
mass and principal inertia as they stand. The keyframe "initial" holds the initial joint angles
and the body at `initial.body_z` (the soles then sink by the static sinking, as in the plant).

Contacts. The 4 sole points of each leg are spheres of radius SOLE_RADIUS on the shank, the
centre raised by the radius so that the sphere's lowest point is the sole point, against a
ground plane and, when asked, the plant's box bump (a box geom of the same size and place). Only
sole-vs-ground pairs collide (contype/conaffinity), never link-vs-link. A site per shank marks
the sole centre (the mean of its points), where the plant measures leg[i].foot.x/y/z.

Contact law: the paper's spring k and damper c per point (N/m, N s/m), written in MuJoCo's
*direct* solref form, solref = "-stiffness -damping" (negative numbers; MuJoCo documentation,
Modeling > Solver parameters > Reference: b = damping / d_width, k = stiffness d(r) / d_width^2)
with a constant impedance d (solimp = "d d width"). The two numbers are not N/m and N s/m.
MuJoCo's force on a contact row is f = (a_ref - a) / R with a_ref = b delta' + k delta
(delta the penetration, a its acceleration) and R = (1 - d)/d A_hat, where A_hat is MuJoCo's
approximate inverse inertia of the row: for a contact, the translational body_invweight0 of the
two bodies (mj_diagApprox; the floor adds 0), a constant computed at qpos0. So

    f_n = (stiffness delta + damping delta') / ((1 - d) A_hat) + m_d delta'',
    m_d = d / ((1 - d) A_hat),

a spring-damper plus a "deformation inertia" m_d. We set stiffness = k (1 - d) A_hat and
damping = c (1 - d) A_hat per shank, which makes the normal force exactly k delta + c delta'
(+ m_d delta''): at rest f_n = k delta, the sinking weight / (24 k). The literal
solref = "-1e5 -1e4" (with d = 0.99) is not the paper's contact: its reference damper is
explicit and d b dt = 1e4 x 1e-3 = 10 > 2, so it blows the robot off the floor at a 1 ms step.

The impedance d only sets m_d. The reference damper is explicit, the contact row's velocity
changes per step by the factor 1 - d b dt = 1 - c dt / (m_d + 1/A_hat), stable below 2; we take
m_d = c dt, i.e. d = c dt A_hat / (1 + c dt A_hat) (0.66 here): a one-step decay of the
reference, half the stability bound (d = 0.3 goes unstable). A d near 1 is stable too but
inflates m_d: d = 0.99 gives ~500 kg per point with the servos' armature below, which turns the
paper's overdamped contact (c^2 / k = 1000 kg >> the robot) into a 2 Hz underdamped one; the
body height of the walk then differs from the plant's by 0.11 mm RMS instead of 0.01 mm.

Friction: elliptic cones, condim 3, mu from the JSON, impratio 1 (MuJoCo's default). The
friction rows have no spring (MuJoCo: the stiffness is ignored in friction dimensions), only the
damper: a sticking point is held by a tangential damper c (the plant's stick damper is
`contact.stick_damping`, 1e6 N s/m) up to mu f_n. impratio = stick_damping / c would match the
plant's damper, but in the walk the stance feet slip in both engines (the prescribed legs do not
keep the feet's distances), and on the cone MuJoCo's elliptic regularisation couples friction into
the normal force, 4x more at impratio 100: the body rides 0.045 mm high instead of 0.013 mm.
`build_mjcf(..., stick_damping=...)` builds that variant.

Joints. The plant's joints are self-locking (kinematically prescribed); here each hinge is driven
by a stiff servo along a prescribed angle trajectory: two actuators per joint, a position servo
kp (act - q) whose target is the actuator's activation (integrator dynamics, act' = ctrl, not
actearly: a constant ctrl over a chunk of steps makes the target a linear ramp inside MuJoCo)
and a velocity servo kv (ctrl - q') with the same ctrl as velocity feed-forward. The
implicitfast integrator treats kv implicitly, kp explicitly; with (armature / dt + kv) dominating
the joint, a position error decays per step by 1 - kp dt / (kv + armature / dt), so
kp = SERVO_KP_FRACTION kv / dt. The armature (joint-space inertia; with the joint following its
trajectory it does not act on the body: it is not in the body's rows of M) keeps the constraint
solve consistent with the implicit damper: without it the stiff servos and the contacts chatter
(Newton needs 3-6 iterations instead of 1 and the walk drifts). Measured on the PD walk:
max tracking error 1.4e-5 rad (kv 3000, kp 1.5e6, armature 1).

Solver: Newton (MuJoCo's default), integrator implicitfast, timestep = the JSON's physics_step,
sparse constraint Jacobian (MuJoCo's "auto" picks dense for nv <= 60; sparse gives the same
result and was faster here, each contact row touching 9 of the 24 DoF).

    .venv/bin/python scripts/mujoco_model.py [build/robot.json] [-o hexapod.xml]

prints (or writes) the MJCF, contact calibrated.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import quoteattr

#: Sole sphere radius, m. Its lowest point is the sole point while the sole is level; tilted by
#: theta it reaches r (1 - cos theta) lower: negligible, the shanks stay near vertical (the
#: walk's body height differs by 0.06 um between r = 1 mm and 1 um).
SOLE_RADIUS = 1e-3
#: solimp width (irrelevant: the impedance is constant, d0 = d_width)
SOLIMP_WIDTH = 0.001
#: Velocity servo gain (N m s/rad), position gain as a fraction of kv / dt, armature (kg m^2).
SERVO_KV = 3000.0
SERVO_KP_FRACTION = 0.5
ARMATURE = 1.0


def load_robot(path: str | Path) -> dict:
    """The robot JSON of `cargo xtask robot`; raises SystemExit with a message if unusable."""
    path = Path(path)
    try:
        robot = json.loads(path.read_text())
    except FileNotFoundError:
        raise SystemExit(f"error: {path} not found (make it with: cargo xtask robot > {path})") from None
    except json.JSONDecodeError as exc:
        raise SystemExit(f"error: {path} is not JSON: {exc}") from None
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


def servo_gains(
    robot: dict, kv: float = SERVO_KV, kp_fraction: float = SERVO_KP_FRACTION, armature: float = ARMATURE
) -> ServoGains:
    return ServoGains(kp=kp_fraction * kv / robot["physics_step"], kv=kv, armature=armature)


@dataclass(frozen=True)
class SoleContact:
    """MuJoCo's parameters of the sole points of one shank (see the module docstring)."""

    stiffness: float  # direct-form solref[0] = -stiffness
    damping: float  # solref[1] = -damping
    impedance: float  # d = solimp[0] = solimp[1]
    deformation_mass: float  # m_d = d / ((1 - d) A_hat), kg

    @property
    def solref(self) -> str:
        return f"{-self.stiffness!r} {-self.damping!r}"

    @property
    def solimp(self) -> str:
        return f"{self.impedance!r} {self.impedance!r} {SOLIMP_WIDTH!r} 0.5 2"


def sole_contact(robot: dict, a_hat: float, impedance: float | None = None, literal: bool = False) -> SoleContact:
    """The contact of a sole point on a shank whose MuJoCo inverse weight (translational
    body_invweight0) is `a_hat`: the paper's k, c; impedance None = m_d of c dt.
    `literal`: solref = (-k, -c) as numbers (not the paper's contact, for comparison)."""
    k = robot["contact"]["stiffness_per_point"]
    c = robot["contact"]["damping_per_point"]
    if impedance is None:
        x = c * robot["physics_step"] * a_hat
        impedance = x / (1.0 + x)
    scale = 1.0 if literal else (1.0 - impedance) * a_hat
    return SoleContact(k * scale, c * scale, impedance, impedance / ((1.0 - impedance) * a_hat))


def _v(x) -> str:
    return " ".join(repr(float(c)) for c in x)


def _sub(a, b):
    return [x - y for x, y in zip(a, b)]


def build_mjcf(
    robot: dict,
    contacts: dict[str, SoleContact] | None = None,
    *,
    gains: ServoGains | None = None,
    stick_damping: float | None = None,
    bump: dict | None = None,
) -> str:
    """The MJCF text. `contacts`: shank name -> its SoleContact (see `build_model`); None writes
    placeholders (for the first compile). `stick_damping` (N s/m): impratio = stick_damping / c;
    None: impratio 1. `bump`: the plant's box bump (keys height, start_y, length, width, m;
    hexapod-plant/src/terrain.rs) as a box on the floor, None: the floor alone."""
    gains = gains or servo_gains(robot)
    contact = robot["contact"]
    mu = contact["friction"]
    impratio = 1.0 if stick_damping is None else stick_damping / contact["damping_per_point"]
    body = robot["body"]
    lines = [
        '<mujoco model="hexapod">',
        "  <!-- generated by scripts/mujoco_model.py from the robot JSON of cargo xtask robot -->",
        '  <!-- sole contacts: MuJoCo\'s direct solref form "-stiffness -damping" with stiffness = '
        "k (1-d) A_hat, damping = c (1-d) A_hat (A_hat: the shank's body_invweight0), so that the "
        "normal force is the paper's k delta + c delta' per point; see the script's "
        "docstring -->",
        '  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>',
        f'  <option timestep="{robot["physics_step"]!r}" integrator="implicitfast" '
        f'gravity="0 0 {-robot["gravity"]!r}" cone="elliptic" impratio="{impratio!r}" '
        f'jacobian="sparse"/>',
        "  <default>",
        f'    <joint armature="{gains.armature!r}" damping="0"/>',
        # sole spheres collide with the floor only (their contype 1 meets the floor's conaffinity
        # 1; their conaffinity 0 keeps them apart); priority 1: their contact parameters are
        # used, not mixed with the floor's
        f'    <geom type="sphere" size="{SOLE_RADIUS!r}" contype="1" conaffinity="0" condim="3" '
        f'priority="1" friction="{mu!r} 0 0"/>',
        "  </default>",
        "  <worldbody>",
        f'    <geom name="floor" type="plane" size="0 0 1" contype="0" conaffinity="1" '
        f'priority="0" condim="3" friction="{mu!r} 0 0"/>',
    ]
    if bump is not None:
        half = [0.5 * bump["width"], 0.5 * bump["length"], 0.5 * bump["height"]]
        centre = [0.0, bump["start_y"] + half[1], half[2]]
        lines.append(
            f'    <geom name="bump" type="box" pos="{_v(centre)}" size="{_v(half)}" contype="0" '
            f'conaffinity="1" priority="0" condim="3" friction="{mu!r} 0 0"/>'
        )
    lines += [
        f'    <body name="body" pos="0 0 {robot["initial"]["body_z"]!r}">',
        '      <freejoint name="root"/>',
        f'      <inertial pos="{_v(body["com"])}" mass="{body["mass"]!r}" diaginertia="{_v(body["inertia"])}"/>',
    ]
    for leg in robot["legs"]:
        parent_origin = [0.0, 0.0, 0.0]
        indent = "      "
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
                sole = contacts[name] if contacts else None
                params = f'solref="{sole.solref}" solimp="{sole.solimp}"' if sole else ""
                points = leg["sole_points_from_knee"]
                for p, point in enumerate(points):
                    centre = [point[0], point[1], point[2] + SOLE_RADIUS]
                    lines.append(f'{indent}  <geom name="{name}_sole{p + 1}" pos="{_v(centre)}" {params}/>')
                # the sole centre (the plant's leg[i].foot.x/y/z: the mean of the points)
                mean = [sum(c) / len(points) for c in zip(*points)]
                lines.append(f'{indent}  <site name="{name}_sole" pos="{_v(mean)}"/>')
            parent_origin = link["joint"]
            indent += "  "
        for _ in leg["links"]:
            indent = indent[:-2]
            lines.append(f"{indent}</body>")
    lines += ["    </body>", "  </worldbody>", "  <actuator>"]
    names = joint_names(robot)
    # position servos: force = kp act - kp q, act' = ctrl (integrator): the target is act
    for n in names:
        lines.append(
            f'    <general name="{n}_pos" joint="{n}" dyntype="integrator" gaintype="fixed" '
            f'gainprm="{gains.kp!r}" biastype="affine" biasprm="0 {-gains.kp!r} 0"/>'
        )
    # velocity servos: force = kv (ctrl - q'), ctrl = the target's rate (feed-forward)
    for n in names:
        lines.append(f'    <velocity name="{n}_vel" joint="{n}" kv="{gains.kv!r}"/>')
    lines.append("  </actuator>")
    qpos = [0.0, 0.0, robot["initial"]["body_z"], 1.0, 0.0, 0.0, 0.0] + initial_angles(robot)
    lines += [
        "  <keyframe>",
        f'    <key name="initial" qpos="{_v(qpos)}" act="{_v(initial_angles(robot))}"/>',
        "  </keyframe>",
        "</mujoco>",
    ]
    return "\n".join(lines) + "\n"


def shank_inverse_weights(robot: dict, model) -> dict[str, float]:
    """MuJoCo's translational body_invweight0 of every shank: A_hat of its contact rows."""
    import mujoco

    shanks = [leg["links"][-1]["name"] for leg in robot["legs"]]
    return {s: float(model.body_invweight0[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, s), 0]) for s in shanks}


def build_model(
    robot: dict,
    *,
    gains: ServoGains | None = None,
    stick_damping: float | None = None,
    impedance: float | None = None,
    literal: bool = False,
    bump: dict | None = None,
):
    """(mujoco.MjModel, MJCF text, {shank: SoleContact}). Compiled twice: the first model gives
    the shanks' inverse weights (they depend on the masses and the armature, not on the
    contact), from which the second one's contact parameters are computed."""
    import mujoco

    first = mujoco.MjModel.from_xml_string(build_mjcf(robot, None, gains=gains, stick_damping=stick_damping))
    contacts = {s: sole_contact(robot, a, impedance, literal) for s, a in shank_inverse_weights(robot, first).items()}
    xml = build_mjcf(robot, contacts, gains=gains, stick_damping=stick_damping, bump=bump)
    return mujoco.MjModel.from_xml_string(xml), xml, contacts


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("robot", nargs="?", default="build/robot.json", type=Path)
    parser.add_argument("-o", "--output", type=Path, help="write the MJCF here (default: stdout)")
    parser.add_argument("--impedance", type=float, help="contact impedance d (default: m_d = c dt)")
    parser.add_argument(
        "--stick-damping", type=float, help="tangential stick damper, N s/m: impratio = this / c (default 1)"
    )
    parser.add_argument("--literal", action="store_true", help='solref = "-k -c" as numbers (NOT the paper\'s contact)')
    args = parser.parse_args()
    robot = load_robot(args.robot)
    try:
        _, xml, _ = build_model(robot, stick_damping=args.stick_damping, impedance=args.impedance, literal=args.literal)
    except ImportError:
        print("error: mujoco is not installed (make venv installs it from requirements.txt)", file=sys.stderr)
        return 1
    if args.output:
        args.output.write_text(xml)
    else:
        sys.stdout.write(xml)
    return 0


if __name__ == "__main__":
    sys.exit(main())
