"""The pictures of runs, for the report, ``animate`` and ``run --rerun``: per run one scene
(:mod:`hexapod_cosim.scene`), then its stills (our Fig. 23), set-up view (our Figs. 20 and 21),
animation and Rerun recording (:mod:`hexapod_cosim.render`, :mod:`hexapod_cosim.recording`).

Instants of the stills (ours, from the paper's Fig. 23): the bump runs at the paper's 42.5 s and
112.5 s; a shorter run at the same phase of the gait, 2.5 s into its second and its last cycle
(12.5 s and 32.5 s of a 40 s run).
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .errors import ConfigError

#: The paper's instants of Fig. 23 (s).
PAPER_STILLS = (42.5, 112.5)
CYCLE = 10.0


def still_times(stop: float) -> tuple[float, ...]:
    """The instants of a run's stills (module doc)."""
    if stop >= PAPER_STILLS[-1]:
        return PAPER_STILLS
    if stop < 2.5:
        return (stop / 2,)
    last = (int((stop - 2.5) // CYCLE)) * CYCLE + 2.5
    first = min(CYCLE + 2.5, last)
    return (first,) if first == last else (first, last)


def plant_parameters(flat: Mapping[str, Any]) -> dict[str, Any]:
    """The ``plant.*`` entries of flat ``role.name`` parameters, typed (command-line text too),
    without the role."""
    from .scenario import normal_value

    return {k.partition(".")[2]: normal_value(v) for k, v in flat.items() if k.startswith("plant.")}


@dataclass
class Job:
    """What to draw of one run."""

    name: str
    csv: Path
    plant: dict[str, Any] = field(default_factory=dict)
    stills: Path | None = None
    at: tuple[float, ...] = ()
    setup: Path | None = None
    animation: Path | None = None
    recording: Path | None = None
    speed: float = 10.0
    fps: float = 20.0
    title: str = ""


def draw(job: Job, progress: bool | None = None, log: Callable[[str], None] | None = None) -> list[Path]:
    """Everything ``job`` asks for; returns the files written."""
    from . import recording, render
    from .scene import load_scene
    from .table import read_csv

    log = log or (lambda s: print(s, file=sys.stderr))
    data = read_csv(job.csv)
    scene = load_scene(job.csv, job.plant)
    title = job.title or job.name
    files = []
    if job.stills is not None:
        at = job.at or still_times(float(scene.time[-1]))
        files.append(render.stills(scene, data, at, job.stills, f"{title}: side and top views (our Fig. 23)"))
    if job.setup is not None:
        files.append(render.setup(scene, data, job.setup, f"{title}: terrain and start position (our Figs. 20, 21)"))
    if job.animation is not None:
        files.append(render.animate(scene, data, job.animation, job.speed, job.fps, title, progress, log))
    if job.recording is not None:
        files.append(recording.write_recording(scene, data, job.recording, job.name))
    return files


def _draw_quietly(job: Job) -> tuple[list[Path], list[str], float]:
    lines: list[str] = []
    t0 = time.perf_counter()
    files = draw(job, progress=False, log=lines.append)
    return files, lines, time.perf_counter() - t0


def draw_all(
    jobs: Iterable[Job], workers: int = 1, log: Callable[[str], None] | None = None
) -> tuple[list[Path], dict[str, str]]:
    """:func:`draw` every job, on ``workers`` processes; returns the files written and, per job
    that failed, why (a failed picture is reported, it does not stop the others)."""
    from tqdm import tqdm

    log = log or (lambda s: print(s, file=sys.stderr))
    jobs = list(jobs)
    files: list[Path] = []
    failed: dict[str, str] = {}
    t0 = time.perf_counter()
    bar = tqdm(total=len(jobs), desc="pictures", unit="run", disable=not sys.stderr.isatty(), leave=False)
    with ProcessPoolExecutor(max(1, min(workers, len(jobs) or 1))) as pool:
        futures = {pool.submit(_draw_quietly, job): job for job in jobs}
        for future in futures:
            job = futures[future]
            try:
                written, lines, seconds = future.result()
            except Exception as exc:  # a picture's failure is reported with the run's name
                failed[job.name] = f"{type(exc).__name__}: {exc}"
                log(f"pictures: {job.name} failed: {failed[job.name]}")
            else:
                files += written
                for line in lines:
                    log(line)
                log(f"pictures: {job.name}: {len(written)} file(s) in {seconds:.1f} s")
            bar.update()
    bar.close()
    log(f"pictures: {len(jobs)} run(s) drawn in {time.perf_counter() - t0:.1f} s wall time")
    return files, failed


def parse_times(text: str) -> tuple[float, ...]:
    """``"42.5,112.5"`` -> (42.5, 112.5)."""
    try:
        values = tuple(float(x) for x in text.split(",") if x.strip())
    except ValueError:
        raise ConfigError(f"--at expects times in s separated by commas, got '{text}'") from None
    if not values:
        raise ConfigError("--at needs at least one time")
    return values


def stills_name(times: Sequence[float]) -> str:
    return "_".join(f"{t:g}" for t in times)
