"""The scene of a run: where every body of the robot is at each instant, and the terrain.

The poses come from the run's own outputs (``plant.body.*`` and the 18 joint angles) through the
one forward kinematics of the project, hexapod-model's, by the Rust command ``hexapod-scene``
(crate ``hexapod-scene``): this module runs it and reads its arrays; it computes no pose itself.
:mod:`hexapod_cosim.render` draws the scene, :mod:`hexapod_cosim.recording` writes it as a Rerun
recording.

Arrays of a :class:`Scene` (world frame, SI; ``n`` instants, legs I-VI, joints rotating, thigh,
shank, the four corners of each sole):

- ``time`` (n,), ``body_position`` (n, 3), ``body_rotation`` (n, 4) as a quaternion (x, y, z, w);
- ``link_position`` (n, 6, 3, 3) each link frame's origin (its joint), ``link_rotation``
  (n, 6, 3, 4), ``link_end`` (n, 6, 3, 3) where the link ends (next joint, or the sole centre);
- ``sole_points`` (n, 6, 4, 3) the contact points; ``body_corners`` (n, 8, 3) the corners of
  the drawn body box, signs (x, y, z) in binary order (---, --+, -+-, ...);
- constants: ``body_size`` (3,) the body box (x, y, z); ``link_shape_rotation`` (6, 3, 4) and
  ``link_length`` (6, 3), each link's rod in its own frame (the rotation taking +z onto it, its
  length); ``geometry`` (l1, l2, l3, l4, lis, sole_half, link radius).
"""

from __future__ import annotations

import subprocess
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .errors import ConfigError
from .tools import rust_binary

#: The scene command: ``$HEXAPOD_SCENE``, else the repository's release build.
SCENE_ENV = "HEXAPOD_SCENE"
#: The plant parameters the scene command takes (the rest of the geometry is Table 1's).
GEOMETRY_PARAMETERS = ("geometry.l1", "geometry.lis")


def scene_binary() -> Path:
    return rust_binary("hexapod-scene", SCENE_ENV, "make scene")


@dataclass(frozen=True)
class Terrain:
    """The ground: flat at z = 0, and the box bump of Sec. 5.2 if enabled (plant parameters)."""

    bump: bool = False
    height: float = 0.05
    start_y: float = 0.425
    length: float = 0.7
    width: float = 2.0

    @classmethod
    def of(cls, plant: Mapping[str, Any]) -> Terrain:
        """From the plant's parameters (names as in its model description)."""
        d = cls()
        return cls(
            bump=bool(plant.get("terrain.bump.enabled", d.bump)),
            height=float(plant.get("terrain.bump.height", d.height)),
            start_y=float(plant.get("terrain.bump.start_y", d.start_y)),
            length=float(plant.get("terrain.bump.length", d.length)),
            width=float(plant.get("terrain.bump.width", d.width)),
        )

    def ground(self, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
        """Ground height (m) under (x, y)."""
        x, y = np.asarray(x, float), np.asarray(y, float)
        on = self.bump & (np.abs(x) <= self.width / 2) & (y >= self.start_y) & (y <= self.start_y + self.length)
        return np.where(on, self.height, 0.0)


@dataclass
class Scene:
    """The arrays of ``hexapod-scene`` (module doc) and the terrain of the run."""

    time: np.ndarray
    body_position: np.ndarray
    body_rotation: np.ndarray
    link_position: np.ndarray
    link_rotation: np.ndarray
    link_end: np.ndarray
    sole_points: np.ndarray
    body_corners: np.ndarray
    body_size: np.ndarray
    link_shape_rotation: np.ndarray
    link_length: np.ndarray
    geometry: np.ndarray
    terrain: Terrain

    def __len__(self) -> int:
        return len(self.time)

    def index(self, t: float) -> int:
        """The instant nearest to ``t`` (s)."""
        if not len(self.time):
            raise ConfigError("the scene has no instant")
        return int(np.argmin(np.abs(self.time - t)))

    def sole_centres(self, k: int) -> np.ndarray:
        """Each sole's centre at instant ``k`` (6, 3): the shank's end."""
        return self.link_end[k, :, 2]


def load_scene(
    csv: str | Path, plant: Mapping[str, Any] | None = None, every: int = 1, out: str | Path | None = None
) -> Scene:
    """The scene of the run in ``csv`` (the master's result CSV); ``plant``: the run's plant
    parameters (geometry and terrain; defaults where absent); every ``every``-th row; ``out``
    keeps the ``.npz`` the command writes (else a temporary file)."""
    plant = dict(plant or {})
    cmd = [str(scene_binary()), str(csv), "--every", str(int(every))]
    for name in GEOMETRY_PARAMETERS:
        if name in plant:
            cmd += ["--set", f"{name}={float(plant[name])!r}"]
    with tempfile.TemporaryDirectory(prefix="hexapod-scene-") as tmp:
        path = Path(out) if out is not None else Path(tmp) / "scene.npz"
        try:
            r = subprocess.run([*cmd, "--out", str(path)], capture_output=True, text=True, timeout=600)
        except subprocess.TimeoutExpired:
            raise ConfigError(f"`{' '.join(cmd)}` did not finish within 600 s") from None
        if r.returncode != 0:
            raise ConfigError(r.stderr.strip() or f"`{' '.join(cmd)}` failed with status {r.returncode}")
        with np.load(path) as z:
            arrays = {k: z[k] for k in z.files}
    return Scene(terrain=Terrain.of(plant), **arrays)
