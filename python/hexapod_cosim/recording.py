"""A run as a Rerun recording (rerun-sdk): open it with ``rerun FILE.rrd``.

On the timeline ``sim_time`` (the simulation's time, s), one row per time step of the run:

- ``world/body`` and ``world/leg{1..6}/{rotating,thigh,shank}``: the 19 bodies as transforms
  (from :mod:`hexapod_cosim.scene`, hexapod-model's forward kinematics), each with its shape as a
  static child ``.../shape`` (the body's box, each link's capsule);
- ``world/soles``: the 24 contact points; ``world/forces``: each sole's normal force as an arrow
  (0.5 mm/N, blue sticking, red slipping faster than 0.002 m/s; :mod:`hexapod_cosim.render`'s
  rules); ``world/support``: the support polygon of the loaded soles; ``world/cog``: the CoG's
  ground projection; static ``world/terrain`` and ``world/reference_path``;
- ``plots/error/<dof>``, ``plots/reference/<dof>`` (the six DoFs of :data:`metrics.DOFS`) and
  ``plots/current/leg{i}/<joint>``: every tracking error, reference and joint current.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from . import metrics
from .errors import ConfigError
from .render import FORCE_SCALE, SLIP_SPEED, Frames
from .scene import Scene

TIMELINE = "sim_time"
JOINTS = ("rotating", "thigh", "shank")
STICK_RGB, SLIP_RGB = (31, 119, 180), (214, 39, 40)


def _rerun():
    try:
        import rerun as rr
    except ImportError:
        raise ConfigError("a Rerun recording needs rerun-sdk: pip install -r requirements.txt") from None
    return rr


def entity_paths() -> list[str]:
    """Every entity a recording has."""
    paths = ["world/terrain", "world/reference_path", "world/body", "world/body/shape"]
    for leg in range(1, 7):
        for j in JOINTS:
            paths += [f"world/leg{leg}/{j}", f"world/leg{leg}/{j}/shape"]
    paths += ["world/soles", "world/forces", "world/support", "world/cog"]
    paths += [f"plots/{kind}/{dof}" for kind in ("error", "reference") for dof in metrics.DOF_NAMES]
    paths += [f"plots/current/leg{leg}/{j}" for leg in range(1, 7) for j in JOINTS]
    return paths


def write_recording(scene: Scene, data: np.ndarray, path: str | Path, name: str = "run") -> Path:
    """Write the recording of a run (its scene with every row, and its result table)."""
    rr = _rerun()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    t = np.asarray(data["time"])
    if len(scene) != len(t) or not np.allclose(scene.time, t, rtol=0, atol=1e-9):
        raise ConfigError("the recording needs the scene of every row of the run (load_scene with every=1)")
    frames = Frames.of(data, scene)
    rec = rr.RecordingStream("hexapod_cosim", recording_id=f"{name}-{path.stem}")
    rec.save(path)
    time = [rr.TimeColumn(TIMELINE, duration=t)]
    n = len(t)

    def send(entity: str, columns) -> None:
        rec.send_columns(entity, indexes=time, columns=columns)

    # static: terrain, shapes, the reference path
    terrain = scene.terrain
    centres, halves, colours = [[0.0, 0.0, -0.005]], [[50.0, 50.0, 0.005]], [(150, 120, 90)]
    if terrain.bump:
        centres.append([0.0, terrain.start_y + terrain.length / 2, terrain.height / 2])
        halves.append([terrain.width / 2, terrain.length / 2, terrain.height / 2])
        colours.append((222, 184, 135))
    rec.log("world/terrain", rr.Boxes3D(centers=centres, half_sizes=halves, colors=colours), static=True)
    if frames.ref_x is not None and frames.ref_y is not None:
        strip = np.stack([frames.ref_x, frames.ref_y, np.zeros(n)], axis=1)
        rec.log("world/reference_path", rr.LineStrips3D([strip], colors=[(128, 128, 128)]), static=True)
    rec.log("world/body/shape", rr.Boxes3D(half_sizes=[scene.body_size / 2], colors=[(200, 200, 200)]), static=True)
    radius = float(scene.geometry[6])
    # bodies as transforms
    send("world/body", rr.Transform3D.columns(translation=scene.body_position, quaternion=scene.body_rotation))
    for leg in range(6):
        for j, joint in enumerate(JOINTS):
            entity = f"world/leg{leg + 1}/{joint}"
            rec.log(
                f"{entity}/shape",
                rr.Capsules3D(
                    lengths=[float(scene.link_length[leg, j])],
                    radii=[radius],
                    quaternions=[scene.link_shape_rotation[leg, j]],
                    colors=[(90, 90, 90) if leg % 2 else (160, 160, 160)],
                ),
                static=True,
            )
            send(
                entity,
                rr.Transform3D.columns(
                    translation=scene.link_position[:, leg, j], quaternion=scene.link_rotation[:, leg, j]
                ),
            )
    # contact points, forces, support polygon, CoG
    send("world/soles", rr.Points3D.columns(positions=scene.sole_points.reshape(-1, 3)).partition([24] * n))
    soles = scene.link_end[:, :, 2]
    force = np.clip(frames.force, 0.0, None)
    vectors = np.zeros((n, 6, 3))
    vectors[:, :, 2] = FORCE_SCALE * force
    rgb = np.where((frames.slip > SLIP_SPEED)[..., None], SLIP_RGB, STICK_RGB).reshape(-1, 3).astype(np.uint8)
    send(
        "world/forces",
        rr.Arrows3D.columns(origins=soles.reshape(-1, 3), vectors=vectors.reshape(-1, 3), colors=rgb).partition(
            [6] * n
        ),
    )
    loaded = frames.force >= metrics.LOADED_FORCE
    strips = []
    for k in range(n):
        hull = metrics.convex_hull(soles[k, loaded[k], :2]) if loaded[k].any() else np.zeros((0, 2))
        ring = np.vstack([hull, hull[:1]]) if len(hull) >= 3 else hull
        strips.append(np.column_stack([ring, np.zeros(len(ring))]) if len(ring) else np.zeros((0, 3)))
    send("world/support", rr.LineStrips3D.columns(strips=strips, colors=[(44, 160, 44)] * n))
    cog = np.column_stack([scene.body_position[:, :2], np.zeros(n)])
    send("world/cog", rr.Points3D.columns(positions=cog, radii=[0.01] * n))
    # time series
    for dof in metrics.DOF_NAMES:
        send(f"plots/error/{dof}", rr.Scalars.columns(scalars=np.asarray(metrics.error(data, dof), float)))
        send(f"plots/reference/{dof}", rr.Scalars.columns(scalars=np.asarray(metrics.reference(data, dof), float)))
    for leg in range(1, 7):
        for joint in JOINTS:
            column = f"controller.leg[{leg}].{joint}.current"
            if column not in data.dtype.names:
                column = f"plant.leg[{leg}].{joint}.current"
            values = np.asarray(data[column], float) if column in data.dtype.names else np.full(n, np.nan)
            send(f"plots/current/leg{leg}/{joint}", rr.Scalars.columns(scalars=values))
    rec.flush()
    rec.disconnect()
    return path


def read_back(path: str | Path) -> dict[str, int]:
    """Entity path -> number of rows on the ``sim_time`` timeline (static entities: 0), as the
    SDK reads the file back."""
    _rerun()
    from rerun.chunk import RrdReader

    rows: dict[str, int] = {}
    for chunk in RrdReader(path).stream():
        entity = chunk.entity_path.lstrip("/")
        if entity.startswith("__"):
            continue
        count = chunk.num_rows if TIMELINE in chunk.timeline_names else 0
        rows[entity] = rows.get(entity, 0) + count
    return rows
