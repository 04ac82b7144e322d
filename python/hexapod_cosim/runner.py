"""Run several scenarios at once: in parallel worker processes (dask.distributed) or serially.

Each run is a :class:`Job` (a scenario, parameter overrides, optionally a CSV to write); each gives
an :class:`Outcome` with the result table or the one-line reason it failed. A failing run never
stops the others.

Parallel runs use ``dask.distributed.LocalCluster(n_workers=N, threads_per_worker=1,
processes=True)``: one run per worker process at a time, so two workers keep the two cores of the
CI machine busy. Every worker process loads the FMUs itself, and :class:`~hexapod_cosim.fmu.Fmu`
extracts each FMU into its own temporary folder, so no two processes share an extracted binary.
``workers=1`` runs the jobs one after the other in this process (no dask).

Example::

    from hexapod_cosim.runner import Job, run_jobs
    outcomes = run_jobs([Job("b", "even_b"), Job("c", "even_c")], workers=2)
    outcomes["b"].data["plant.body.y"]
"""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .errors import ConfigError, HexapodCosimError


@dataclass
class Job:
    """One co-simulation to run.

    Attributes:
        name: the key of its :class:`Outcome` (e.g. ``"even_b"``).
        scenario: a scenario name (``scenarios/NAME.toml``) or a ``.toml`` path.
        overrides: ``("role.name", value)`` pairs set on top of the scenario (like ``--set``).
        fmus: role -> FMU file, overriding the scenario's and the defaults.
        csv: write the result table there as CSV (in the worker).
        stop: override the scenario's stop time (s).
        keep_data: return the result table in :attr:`Outcome.data` (else only the CSV).
        scheme, order: the coupling (:mod:`hexapod_cosim.master`).
    """

    name: str
    scenario: str
    overrides: Sequence[tuple[str, Any]] = ()
    fmus: Mapping[str, str | Path] | None = None
    csv: Path | None = None
    stop: float | None = None
    keep_data: bool = True
    scheme: str = "jacobi"
    order: Sequence[str] | None = None


@dataclass
class Outcome:
    """What one :class:`Job` gave.

    Attributes:
        name: the job's name.
        scenario: path of the scenario file (or the name given, when it was not found).
        description: the scenario's description.
        ok: the run completed.
        error: one line saying why it did not (the FMU's own message where there is one).
        data: the result table (structured array, see :class:`~hexapod_cosim.master.CosimResult`),
            or ``None`` (failed run, or ``keep_data`` false).
        csv: the CSV written, if any.
        parameters: the parameters set, role -> name -> value.
        start_values: every parameter's start value, role -> name -> value.
        wall_time: wall-clock time of the run (s).
        stop_time: the simulated stop time (s).
    """

    name: str
    scenario: str
    description: str = ""
    ok: bool = False
    error: str | None = None
    data: np.ndarray | None = None
    csv: Path | None = None
    parameters: dict[str, dict[str, Any]] = field(default_factory=dict)
    start_values: dict[str, dict[str, Any]] = field(default_factory=dict)
    wall_time: float = 0.0
    stop_time: float | None = None

    def parameter(self, qualified: str, default: Any = None) -> Any:
        """``"controller.control.mode"`` -> the value it had in the run (set, else its start
        value, else ``default``)."""
        role, _, name = qualified.partition(".")
        if name in self.parameters.get(role, {}):
            return self.parameters[role][name]
        return self.start_values.get(role, {}).get(name, default)


def _one_line(exc: BaseException) -> str:
    text = str(exc) if isinstance(exc, HexapodCosimError) else f"{type(exc).__name__}: {exc}"
    return " ".join(text.split())


def run_job(job: Job) -> Outcome:
    """Run one job in this process; never raises for a failed run (see :attr:`Outcome.error`)."""
    from .scenario import load_scenario, run_scenario

    outcome = Outcome(name=job.name, scenario=str(job.scenario))
    t0 = time.perf_counter()
    try:
        scenario = load_scenario(str(job.scenario))
        outcome.scenario = str(scenario.path)
        outcome.description = scenario.description
        outcome.stop_time = scenario.stop if job.stop is None else job.stop
        result = run_scenario(
            scenario,
            fmus=job.fmus,
            overrides=list(job.overrides),
            output=job.csv,
            progress=False,
            stop=job.stop,
            scheme=job.scheme,
            order=job.order,
        )
    except Exception as exc:  # noqa: BLE001 - reported in the outcome, the other jobs go on
        outcome.error = _one_line(exc)
        outcome.wall_time = time.perf_counter() - t0
        return outcome
    outcome.ok = True
    outcome.data = result.data if job.keep_data else None
    outcome.csv = job.csv
    outcome.parameters = result.parameters
    outcome.start_values = result.start_values
    outcome.wall_time = result.wall_time
    return outcome


def _absolute(job: Job) -> Job:
    """The job with absolute paths, so that a worker with another working directory finds them."""
    from .scenario import find_scenario

    try:
        scenario = str(find_scenario(str(job.scenario)).resolve())
    except ConfigError:
        scenario = str(job.scenario)  # the worker reports it
    fmus = {role: Path(p).resolve() for role, p in job.fmus.items()} if job.fmus else None
    csv = Path(job.csv).resolve() if job.csv is not None else None
    return Job(job.name, scenario, list(job.overrides), fmus, csv, job.stop, job.keep_data, job.scheme, job.order)


def default_workers(n_jobs: int) -> int:
    """min(2, CPU count, number of jobs), at least 1."""
    return max(1, min(2, os.cpu_count() or 1, n_jobs))


def run_jobs(
    jobs: Iterable[Job],
    workers: int | None = None,
    on_done=None,
) -> dict[str, Outcome]:
    """Run ``jobs`` and return name -> :class:`Outcome`, in the order of ``jobs``.

    ``workers``: number of worker processes (default :func:`default_workers`); 1 runs serially in
    this process. ``on_done(outcome)`` is called as each run finishes (e.g. to print progress).
    Jobs are handed out in the order given: put the longest first.
    """
    jobs = [_absolute(j) for j in jobs]
    names = [j.name for j in jobs]
    if len(set(names)) != len(names):
        raise ConfigError(f"job names must be unique, got {names}")
    if workers is None:
        workers = default_workers(len(jobs))
    if workers < 1:
        raise ConfigError(f"the number of workers must be at least 1, got {workers}")
    workers = min(workers, max(1, len(jobs)))
    done: dict[str, Outcome] = {}
    if workers == 1:
        for job in jobs:
            done[job.name] = run_job(job)
            if on_done is not None:
                on_done(done[job.name])
    else:
        from dask.distributed import Client, LocalCluster, as_completed

        with (
            LocalCluster(
                n_workers=workers,
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
                silence_logs=logging.ERROR,
                memory_limit=0,  # a 150 s result is ~40 MB; no spilling or pausing of workers
            ) as cluster,
            Client(cluster) as client,
        ):
            # one task per job; retries=0: a crashed worker is reported, not rerun
            futures = [client.submit(run_job, job, key=f"run-{job.name}", pure=False, retries=0) for job in jobs]
            by_key = {f.key: job for f, job in zip(futures, jobs)}
            for future in as_completed(futures):
                job = by_key[future.key]
                try:
                    outcome = future.result()
                except Exception as exc:  # noqa: BLE001 - e.g. the worker process died
                    outcome = Outcome(job.name, job.scenario, error=f"worker failed: {_one_line(exc)}")
                done[job.name] = outcome
                if on_done is not None:
                    on_done(outcome)
    return {name: done[name] for name in names}
