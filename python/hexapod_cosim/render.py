"""Pictures of a run: side and top views of the robot at chosen instants (our Fig. 23), the
terrain and start position (our Figs. 20 and 21), and an animation of the whole run.

Everything drawn comes from the run: the poses from :mod:`hexapod_cosim.scene` (hexapod-model's
forward kinematics), the contact forces, slip speeds, references and gait flags from the result
table. The side view looks at the robot from its right (+x): the travel direction y to the right,
z up. The top view looks down: y to the right, x downwards (the robot's right side at the bottom).

Drawing rules (ours, stated before the pictures were looked at):

- a sole counts as **loaded** when it carries 1 % of the robot's weight
  (:data:`hexapod_cosim.metrics.LOADED_FORCE`, as Fig. 15 and the stability metrics);
- its force is drawn as an upward arrow of 0.5 mm per newton in the side view (a third of the
  weight, 81 N, is 41 mm) and as a disc of that radius in the top view, blue while the sole sticks
  and red while it slips faster than the paper's largest slip velocity, 0.002 m/s (Sec. 2);
- the support polygon is the convex hull of the loaded soles, the CoG mark is the body's CoG
  (``body.x``, ``body.y``), green inside the polygon and red outside;
- the reference path is the controller's ``ref.x``, ``ref.y`` over the whole run.

Animations: ``speed`` × real time at ``fps`` frames per second (default 10× at 20 fps: one frame
per 0.5 s of simulated time), as MP4 when ffmpeg is on the PATH, else as animated WebP (Pillow),
and the writer says which.
"""

from __future__ import annotations

import shutil
import sys
import time as _time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import metrics
from .errors import ConfigError
from .scene import Scene

#: Force arrow length per newton (m/N).
FORCE_SCALE = 0.5e-3
#: Slip speed above which a loaded sole is drawn as slipping (m/s): Sec. 2's largest slip velocity.
SLIP_SPEED = 0.002
#: Half extent of the views around the body along y and x (m), and the side view's height range.
VIEW_HALF_Y = 0.65
VIEW_HALF_X = 0.5
VIEW_Z = (-0.05, 0.55)
LEG_NUMERALS = ("I", "II", "III", "IV", "V", "VI")
STICK, SLIP = "tab:blue", "tab:red"
LEFT, RIGHT = "0.55", "0.15"  # leg colours: the left legs (I, III, V; far side in the side view) lighter
DPI = 100
#: Resolution of the animations (dots per inch; their figures are 7-11 inches wide).
ANIMATION_DPI = 80


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _column(data: np.ndarray, name: str) -> np.ndarray | None:
    return np.asarray(data[name]) if name in data.dtype.names else None


@dataclass
class Frames:
    """The table's columns the pictures need, at the scene's instants."""

    force: np.ndarray  # (n, 6) N
    slip: np.ndarray  # (n, 6) m/s
    swinging: np.ndarray | None  # (n, 6) bool, the controller's swing flags
    ref_x: np.ndarray | None  # the whole run's reference path
    ref_y: np.ndarray | None
    ref_height: np.ndarray | None  # (n,)

    @classmethod
    def of(cls, data: np.ndarray, scene: Scene) -> Frames:
        t = np.asarray(data["time"])
        rows = np.searchsorted(t, scene.time - 1e-9)
        rows = np.clip(rows, 0, len(t) - 1)
        if len(t) and np.max(np.abs(t[rows] - scene.time)) > 1e-6:
            raise ConfigError("the scene's instants are not rows of the result table")
        force = np.stack([np.asarray(data[f"plant.leg[{i}].foot.force"])[rows] for i in range(1, 7)], axis=1)
        slip_cols = [_column(data, f"plant.leg[{i}].foot.slip_speed") for i in range(1, 7)]
        slip = np.stack([c[rows] if c is not None else np.zeros(len(rows)) for c in slip_cols], axis=1)
        swing_cols = [_column(data, f"controller.leg[{i}].swinging") for i in range(1, 7)]
        swinging = (
            np.stack([c[rows] > 0.5 for c in swing_cols], axis=1) if all(c is not None for c in swing_cols) else None
        )
        ref_h = _column(data, "controller.ref.height")
        return cls(
            force=force,
            slip=slip,
            swinging=swinging,
            ref_x=_column(data, "controller.ref.x"),
            ref_y=_column(data, "controller.ref.y"),
            ref_height=ref_h[rows] if ref_h is not None else None,
        )

    def phase(self, k: int, short: bool = False) -> str:
        """What the gait does at instant ``k``, from the controller's swing flags."""
        if self.swinging is None:
            return ""
        legs = [LEG_NUMERALS[i] for i in range(6) if self.swinging[k, i]]
        if short:
            return f"swing {' '.join(legs)}" if legs else "switching"
        if not legs:
            return "all six legs support (switching)"
        support = [LEG_NUMERALS[i] for i in range(6) if not self.swinging[k, i]]
        return f"swing {', '.join(legs)}; support {', '.join(support)}"


class Views:
    """The side and top views of one figure, with artists that :meth:`show` moves to an instant."""

    def __init__(
        self, side, top, scene: Scene, frames: Frames, title: str = "", fixed: bool = False, animated: bool = False
    ):
        """``fixed``: the views cover the whole run instead of following the body;
        ``animated``: the moving artists are drawn only by :meth:`draw_moving` (blitting)."""
        from matplotlib.collections import LineCollection
        from matplotlib.patches import Circle, Polygon, Rectangle

        self.side, self.top, self.scene, self.frames, self.title, self.fixed = side, top, scene, frames, title, fixed
        terrain = scene.terrain
        for ax in (side, top):
            ax.set_aspect("equal")
            ax.grid(True, lw=0.3, alpha=0.5)
        side.set_xlabel("y (m)")
        side.set_ylabel("z (m)")
        top.set_xlabel("y (m)")
        top.set_ylabel("x (m)")
        top.invert_yaxis()  # +x (the robot's right) downwards
        far = 1e3
        side.plot([-far, far], [0, 0], color="saddlebrown", lw=1.2, zorder=1)
        if terrain.bump:
            side.add_patch(Rectangle((terrain.start_y, 0), terrain.length, terrain.height, color="burlywood", zorder=1))
            top.add_patch(
                Rectangle(
                    (terrain.start_y, -terrain.width / 2),
                    terrain.length,
                    terrain.width,
                    color="burlywood",
                    alpha=0.5,
                    zorder=0,
                )
            )
        if frames.ref_x is not None and frames.ref_y is not None:
            top.plot(frames.ref_y, frames.ref_x, "--", color="0.5", lw=0.8, zorder=2, label="reference CoG path")
        (self.path,) = top.plot([], [], "-", color="tab:green", lw=0.8, zorder=2, label="CoG path", animated=animated)
        poly = dict(closed=True, animated=animated)
        self.body_side = side.add_patch(Polygon(np.zeros((1, 2)), fc="0.8", ec="k", lw=1, zorder=4, **poly))
        self.body_top = top.add_patch(Polygon(np.zeros((1, 2)), fc="0.85", ec="k", lw=1, zorder=3, **poly))
        self.support = top.add_patch(
            Polygon(np.zeros((1, 2)), fc="tab:green", alpha=0.2, ec="tab:green", zorder=2, **poly)
        )
        order = [0, 2, 4, 1, 3, 5]  # far (left) legs first in the side view
        colours = [LEFT if i % 2 == 0 else RIGHT for i in order]
        self.order = order
        self.legs_side = LineCollection([], colors=colours, lw=2.5, zorder=3, animated=animated)
        self.legs_top = LineCollection([], colors=colours, lw=2.5, zorder=4, animated=animated)
        self.soles_top = LineCollection([], colors="k", lw=0.8, zorder=5, animated=animated)
        self.forces_side = LineCollection([], lw=2.0, zorder=6, animated=animated)
        side.add_collection(self.legs_side)
        side.add_collection(self.forces_side)
        top.add_collection(self.legs_top)
        top.add_collection(self.soles_top)
        self.discs = [top.add_patch(Circle((0, 0), 0.0, alpha=0.45, zorder=5, animated=animated)) for _ in range(6)]
        (self.cog,) = top.plot([], [], "o", ms=6, mec="k", zorder=7, label="CoG projection", animated=animated)
        if frames.ref_height is not None:
            (self.ref_h,) = side.plot([], [], "--", color="0.5", lw=0.8, zorder=2, animated=animated)
        else:
            self.ref_h = None
        self.text = side.text(
            0.01, 0.97, "", transform=side.transAxes, va="top", ha="left", fontsize=9, animated=animated
        )
        # the leg numerals in the stills only: text is most of an animation frame's cost
        self.labels = (
            []
            if animated
            else [top.text(0, 0, n, fontsize=7, ha="center", va="center", zorder=8) for n in LEG_NUMERALS]
        )
        #: what :meth:`show` moves, in drawing order (for blitting over a fixed background)
        self.moving = [
            self.path,
            self.support,
            self.body_top,
            self.legs_side,
            self.body_side,
            self.forces_side,
            self.legs_top,
            self.soles_top,
            *self.discs,
            self.cog,
            *([self.ref_h] if self.ref_h is not None else []),
            self.text,
            *self.labels,
        ]
        top.legend(loc="lower left", fontsize=7, framealpha=0.8)
        if fixed:
            self.frame_limits(0, len(scene) - 1)

    def frame_limits(self, first: int, last: int) -> None:
        """Fix the views to cover the body's travel from instant ``first`` to ``last``."""
        y = self.scene.body_position[first : last + 1, 1]
        x = self.scene.body_position[first : last + 1, 0]
        self.side.set_xlim(y.min() - VIEW_HALF_Y, y.max() + VIEW_HALF_Y)
        self.side.set_ylim(*VIEW_Z)
        self.top.set_xlim(y.min() - VIEW_HALF_Y, y.max() + VIEW_HALF_Y)
        self.top.set_ylim(x.max() + VIEW_HALF_X, x.min() - VIEW_HALF_X)

    def show(self, k: int) -> None:
        s, f = self.scene, self.frames
        pos = s.body_position[k]
        if not self.fixed:
            self.side.set_xlim(pos[1] - VIEW_HALF_Y, pos[1] + VIEW_HALF_Y)
            self.side.set_ylim(*VIEW_Z)
            self.top.set_xlim(pos[1] - VIEW_HALF_Y, pos[1] + VIEW_HALF_Y)
            self.top.set_ylim(pos[0] + VIEW_HALF_X, pos[0] - VIEW_HALF_X)
        corners = s.body_corners[k]
        self.body_side.set_xy(_outline(corners[:, [1, 2]]))
        self.body_top.set_xy(_outline(corners[:, [1, 0]]))
        chains = [np.vstack([s.link_position[k, leg, 0], s.link_end[k, leg]]) for leg in self.order]
        self.legs_side.set_segments([c[:, [1, 2]] for c in chains])
        self.legs_top.set_segments([c[:, [1, 0]] for c in chains])
        self.soles_top.set_segments([np.vstack([p, p[:1]])[:, [1, 0]] for p in s.sole_points[k]])
        centres = s.sole_centres(k)
        force = f.force[k]
        loaded = force >= metrics.LOADED_FORCE
        colours = [SLIP if f.slip[k, i] > SLIP_SPEED else STICK for i in range(6)]
        self.forces_side.set_segments(
            [
                np.array([[c[1], c[2]], [c[1], c[2] + FORCE_SCALE * max(fz, 0.0)]])
                for c, fz in zip(centres, force, strict=True)
            ]
        )
        self.forces_side.set_colors(colours)
        for i, disc in enumerate(self.discs):
            disc.center = (centres[i, 1], centres[i, 0])
            disc.set_radius(FORCE_SCALE * max(force[i], 0.0) if loaded[i] else 0.0)
            disc.set_color(colours[i])
        feet = centres[loaded][:, :2]
        hull = metrics.convex_hull(feet) if len(feet) else np.zeros((0, 2))
        self.support.set_xy(hull[:, [1, 0]] if len(hull) >= 3 else np.zeros((1, 2)))
        margin = metrics.support_margin(pos[:2], feet)
        self.cog.set_data([pos[1]], [pos[0]])
        self.cog.set_color("tab:green" if margin > 0 else "tab:red")
        self.cog.set_markeredgecolor("k")
        self.path.set_data(s.body_position[: k + 1, 1], s.body_position[: k + 1, 0])
        if self.ref_h is not None:
            self.ref_h.set_data([pos[1] - 0.2, pos[1] + 0.2], [f.ref_height[k]] * 2)
        for i, label in enumerate(self.labels):
            label.set_position((s.link_position[k, i, 0, 1], s.link_position[k, i, 0, 0]))
        where = "inside" if margin > 0 else "OUTSIDE"
        if self.labels:
            self.text.set_text(
                f"{self.title}t = {s.time[k]:.2f} s   {f.phase(k)}\n"
                f"{int(loaded.sum())} soles loaded; CoG {where} the support polygon ({1e3 * margin:+.0f} mm)"
            )
        else:  # one short line per frame (text is most of a frame's drawing time)
            self.text.set_text(f"{self.title}t = {s.time[k]:.1f} s  {f.phase(k, short=True)}")


def _outline(points: np.ndarray) -> np.ndarray:
    """The outline (convex hull) of a box's projected corners."""
    return metrics.convex_hull(points)


def stills(scene: Scene, data: np.ndarray, times: Sequence[float], path: str | Path, title: str = "") -> Path:
    """Our Fig. 23: side (top row) and top views (bottom row) at each of ``times`` (s)."""
    plt = _pyplot()
    frames = Frames.of(data, scene)
    n = len(times)
    fig, axes = plt.subplots(2, n, figsize=(6.2 * n, 7.4), squeeze=False)
    for c, t in enumerate(times):
        k = scene.index(t)
        if abs(scene.time[k] - t) > 0.5 * _step(scene) + 1e-9:
            raise ConfigError(f"t = {t} s is outside the run (0 to {scene.time[-1]:g} s)")
        Views(axes[0, c], axes[1, c], scene, frames).show(k)
    fig.suptitle(title or "side and top views", fontsize=11)
    fig.tight_layout()
    return _save(fig, path)


def setup(scene: Scene, data: np.ndarray, path: str | Path, title: str = "") -> Path:
    """Our Figs. 20 and 21: the terrain and the robot at its start position, with the whole
    run's reference path and the bump's dimensions."""
    plt = _pyplot()
    frames = Frames.of(data, scene)
    fig, (side, top) = plt.subplots(2, 1, figsize=(11, 8.2))
    views = Views(side, top, scene, frames, fixed=True)
    views.show(0)
    views.frame_limits(0, len(scene) - 1)
    t = scene.terrain
    if t.bump:
        side.annotate(
            f"bump {1e3 * t.height:.0f} mm high, {t.length:.2f} m long from y = {t.start_y:.3f} m",
            (t.start_y + t.length / 2, t.height),
            xytext=(0, 18),
            textcoords="offset points",
            ha="center",
            fontsize=9,
        )
    fig.suptitle(title or "terrain and start position", fontsize=11)
    fig.tight_layout()
    return _save(fig, path)


def _step(scene: Scene) -> float:
    return float(np.median(np.diff(scene.time))) if len(scene) > 1 else 0.0


def animation_path(path: str | Path) -> tuple[Path, str]:
    """Where the animation goes and its format: MP4 with ffmpeg, else animated WebP (the suffix
    of ``path`` is replaced accordingly)."""
    path = Path(path)
    if shutil.which("ffmpeg"):
        return path.with_suffix(".mp4"), "ffmpeg"
    return path.with_suffix(".webp"), "pillow"


class _Sink:
    """Frames (RGBA arrays) into an MP4 through ffmpeg, or into an animated WebP (Pillow)."""

    def __init__(self, path: Path, kind: str, size: tuple[int, int], fps: float):
        self.path, self.kind, self.fps, self.frames = path, kind, fps, []
        self.proc = None
        if kind == "ffmpeg":
            w, h = size
            cmd = ["ffmpeg", "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgba", "-s", f"{w}x{h}"]
            cmd += ["-r", f"{fps:g}", "-i", "-", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p"]
            cmd += ["-c:v", "libx264", "-crf", "23", str(path)]
            import subprocess

            self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=subprocess.PIPE)

    def add(self, rgba: np.ndarray) -> None:
        if self.proc is not None:
            self.proc.stdin.write(np.ascontiguousarray(rgba).tobytes())
        else:
            from PIL import Image

            self.frames.append(Image.fromarray(rgba).convert("RGB"))

    def close(self) -> None:
        if self.proc is not None:
            self.proc.stdin.close()
            err = self.proc.stderr.read().decode(errors="replace")
            if self.proc.wait() != 0:
                raise ConfigError(f"ffmpeg failed writing {self.path}: {err.strip()}")
        elif self.frames:
            ms = round(1000 / self.fps)
            self.frames[0].save(self.path, save_all=True, append_images=self.frames[1:], duration=ms, loop=0)


def animate(
    scene: Scene,
    data: np.ndarray,
    path: str | Path,
    speed: float = 10.0,
    fps: float = 20.0,
    title: str = "",
    progress: bool | None = None,
    log: Callable[[str], None] | None = None,
) -> Path:
    """The whole run as an animation, ``speed`` × real time at ``fps``, the views fixed on the
    whole run's travel; returns the file written (MP4, or WebP without ffmpeg:
    :func:`animation_path`). The background (axes, terrain, reference path) is drawn once and the
    moving artists are blitted over it, frame by frame."""
    from tqdm import tqdm

    if not (speed > 0 and fps > 0):
        raise ConfigError(f"speed and fps must be positive, got {speed} and {fps}")
    if len(scene) == 0:
        raise ConfigError("the run has no instant to animate")
    plt = _pyplot()
    log = log or (lambda s: print(s, file=sys.stderr))
    out, kind = animation_path(path)
    if kind == "pillow":
        log(f"animate: ffmpeg is not on the PATH: writing an animated WebP ({out.name}) instead of MP4")
    frames = Frames.of(data, scene)
    times = np.arange(scene.time[0], scene.time[-1] + 1e-9, speed / fps)
    index = np.unique([scene.index(t) for t in times])
    # One scale (inches per metre) for both views, as large as 10 x 6 inches of axes allow.
    span_y = float(np.ptp(scene.body_position[:, 1])) + 2 * VIEW_HALF_Y
    span_z, span_x = VIEW_Z[1] - VIEW_Z[0], 2 * VIEW_HALF_X
    scale = min(10.0 / span_y, 6.0 / (span_z + span_x))
    fig, (side, top) = plt.subplots(
        2,
        1,
        figsize=(scale * span_y + 1.2, scale * (span_z + span_x) + 1.4),
        gridspec_kw={"height_ratios": [span_z, span_x]},
    )
    views = Views(side, top, scene, frames, title=f"{title}  " if title else "", fixed=True, animated=True)
    fig.set_dpi(ANIMATION_DPI)
    fig.tight_layout()
    canvas = fig.canvas
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)
    size = canvas.get_width_height()
    out.parent.mkdir(parents=True, exist_ok=True)
    sink = _Sink(out, kind, size, fps)
    t0 = _time.perf_counter()
    enabled = sys.stderr.isatty() if progress is None else progress
    try:
        for k in tqdm(index, desc=f"animate {out.name}", unit="frame", disable=not enabled, leave=False):
            canvas.restore_region(background)
            views.show(int(k))
            for artist in views.moving:
                artist.axes.draw_artist(artist)
            sink.add(np.asarray(canvas.buffer_rgba()))
    finally:
        sink.close()
        plt.close(fig)
    log(
        f"animate: {out} ({len(index)} frames, {speed:g}x real time at {fps:g} fps) in {_time.perf_counter() - t0:.1f} s"
    )
    return out


def _save(fig, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    import matplotlib.pyplot as plt

    plt.close(fig)
    return path
