"""The one runner of many co-simulations: in this process, on a Dask LocalCluster of this machine,
or on an existing Dask cluster of any size.

A run is described twice:

* a :class:`Job` is what a caller asks for: a scenario (name or file), parameter overrides, the
  coupling, the FMU files, optionally a CSV to write, and ``labels`` (the columns that say what the
  run is in a results table, e.g. its replicate);
* :func:`prepare` turns it, on the client, into a self-contained :class:`RunSpec`: the scenario's
  times, *every* parameter set (typed by the FMUs' model descriptions), the quantisation, the
  connection table, the coupling and the SHA-256 of each FMU's bytes. A worker needs no file of
  the client: not the scenario, not the FMUs. :attr:`RunSpec.key` is a stable hash of all of it,
  the run's identity in a results table (resume, exactly-once writing).

:func:`execute` runs one spec and returns a :class:`RunResult`: the results-table row
(:mod:`hexapod_cosim.results`: status, message, wall time, every metric of the report, every
claim on the run) and, when asked, the result table itself. It never raises for a failed run: an
FMU error, a non-finite output, bad input or a fall is the row's ``status`` and ``message``.

:class:`Pool` is where specs run. ``workers=1`` (and no scheduler): one after the other in this
process. Otherwise on Dask: a ``LocalCluster`` with ``workers`` single-threaded worker processes,
or, with ``scheduler="tcp://host:8786"``, the existing cluster behind that scheduler (``dask
scheduler`` / ``dask worker`` processes, dask-jobqueue, Kubernetes, ...). Workers share no file
system with the client: the FMU bytes travel once per worker as a worker plugin
(:class:`FmuPlugin`, which the scheduler also hands to workers that join or restart later), each
worker process writes each FMU once into its own cache folder (keyed by the bytes' hash; every run
still extracts it into a private folder, as :class:`~hexapod_cosim.fmu.Fmu` always does), and the
results come back as data. A task whose worker dies is run again by the scheduler on another
worker (Dask's ``distributed.scheduler.allowed-failures``, 3 by default); a run that kills every
worker it is given comes back as a row with status ``crashed``. A run whose result cannot be had
(the scheduler lost it, the client lost the scheduler) is *lost*: it is reported, no row is written,
and a resumed sweep runs it again.

:func:`run_jobs` runs :class:`Job` s through :func:`prepare`, :class:`Pool` and :func:`execute`
and returns one :class:`Outcome` per job; the report and the tests use it, the sweep
(:mod:`hexapod_cosim.sweep`) uses the same three pieces directly.

Example::

    from hexapod_cosim.runner import Job, run_jobs
    outcomes = run_jobs([Job("b", "even_b"), Job("c", "even_c")], workers=2)
    outcomes["b"].data["plant.body.y"]
"""

from __future__ import annotations

import atexit
import contextlib
import hashlib
import json
import logging
import os
import shutil
import tempfile
import threading
import time
import uuid
from collections import Counter
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from .errors import ConfigError, CosimError, HexapodCosimError

# ------------------------------------------------------------------------------------------------
# What a caller asks for, and what it gets
# ------------------------------------------------------------------------------------------------


@dataclass
class Job:
    """One co-simulation to run.

    Attributes:
        name: the key of its :class:`Outcome` (e.g. ``"even_b"``).
        scenario: a scenario name (``scenarios/NAME.toml``) or a ``.toml`` path.
        overrides: ``("role.name", value)`` pairs set on top of the scenario (like ``--set``).
        fmus: role -> FMU file, overriding the scenario's and the defaults.
        csv: write the result table there as CSV (by the client, from the returned data).
        stop: override the scenario's stop time (s).
        keep_data: return the result table in :attr:`Outcome.data` (else only the CSV).
        scheme, order: the coupling (:mod:`hexapod_cosim.master`).
        labels: columns of the run's row in a results table (e.g. ``{"replicate": 1}``).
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
    labels: Mapping[str, Any] | None = None


@dataclass
class Outcome:
    """What one :class:`Job` gave.

    Attributes:
        name: the job's name.
        scenario: path of the scenario file (or the name given, when it was not found).
        description: the scenario's description.
        ok: the co-simulation ran to its stop time (a run that fell did too; see ``status``).
        error: one line saying why it did not (the FMU's own message where there is one), or
            how it fell.
        data: the result table (structured array, see :class:`~hexapod_cosim.master.CosimResult`),
            or ``None`` (failed run, or ``keep_data`` false).
        csv: the CSV written, if any.
        parameters: the parameters set, role -> name -> value.
        start_values: every parameter's start value, role -> name -> value.
        wall_time: wall-clock time of the run (s).
        stop_time: the simulated stop time (s).
        status: the row's status (:data:`hexapod_cosim.results.STATUSES`), ``"lost"`` when the
            run's result could not be had, ``"not run"`` when the job could not be prepared.
        key: the run's key (:attr:`RunSpec.key`), when it was prepared.
        row: the run's row of the results table (labels, key and :attr:`RunResult.row`).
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
    status: str = "not run"
    key: str | None = None
    row: dict[str, Any] | None = None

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


# ------------------------------------------------------------------------------------------------
# FMUs as bytes: the client's store, the workers' cache
# ------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class FmuBlob:
    """An FMU's file name and bytes."""

    filename: str
    data: bytes

    @property
    def sha256(self) -> str:
        return hashlib.sha256(self.data).hexdigest()


class FmuStore:
    """The client's FMUs: each file read once, by its resolved path; its bytes by SHA-256, and
    its model variables (for typing and checking parameters before anything runs)."""

    def __init__(self):
        self.blobs: dict[str, FmuBlob] = {}
        self._by_path: dict[Path, str] = {}
        self._variables: dict[str, dict[str, Any]] = {}

    def add(self, path: str | Path) -> str:
        """Read ``path`` (once) and return its SHA-256."""
        resolved = Path(path).resolve()
        if resolved not in self._by_path:
            try:
                data = resolved.read_bytes()
            except OSError as exc:
                raise ConfigError(f"FMU {path} cannot be read: {exc}") from None
            blob = FmuBlob(resolved.name, data)
            self.blobs.setdefault(blob.sha256, blob)
            self._by_path[resolved] = blob.sha256
        return self._by_path[resolved]

    def variables(self, sha: str) -> dict[str, Any]:
        """name -> fmpy ``ScalarVariable`` of the FMU with this hash."""
        if sha not in self._variables:
            from fmpy import read_model_description

            blob = self.blobs[sha]
            with tempfile.TemporaryDirectory(prefix="hexapod-md-") as tmp:
                path = Path(tmp) / blob.filename
                path.write_bytes(blob.data)
                try:
                    md = read_model_description(str(path), validate=False)
                except Exception as exc:
                    raise ConfigError(f"FMU {blob.filename} is not a readable FMU: {exc}") from None
            self._variables[sha] = {v.name: v for v in md.modelVariables}
        return self._variables[sha]

    def subset(self, shas: Iterable[str]) -> dict[str, FmuBlob]:
        return {sha: self.blobs[sha] for sha in sorted(set(shas))}


class MissingFmu(RuntimeError):
    """A worker was asked to run an FMU that was never shipped to it (not a failure of the run:
    the task errs, the run is lost, not written)."""


#: this process's FMUs: SHA-256 -> blob (with the number of plugins/pools holding it)
_SHIPPED: dict[str, FmuBlob] = {}
_HOLDERS: Counter = Counter()
#: SHA-256 -> the file written from it in this process's cache folder
_LOCAL: dict[str, Path] = {}
#: SHA-256 -> how often this process wrote it (once, unless it was forgotten and shipped again)
_WRITES: Counter = Counter()
_LOCK = threading.Lock()
_CACHE_DIR: list[Path] = []


def _cache_dir() -> Path:
    if not _CACHE_DIR:
        path = Path(tempfile.mkdtemp(prefix=f"hexapod-fmus-{os.getpid()}-"))
        atexit.register(shutil.rmtree, path, True)
        _CACHE_DIR.append(path)
    return _CACHE_DIR[0]


def receive_fmus(blobs: Mapping[str, FmuBlob]) -> None:
    """Make ``blobs`` (SHA-256 -> blob) available to :func:`execute` in this process; checks each
    blob against its hash (bytes damaged on the way are refused)."""
    with _LOCK:
        for sha, blob in blobs.items():
            if blob.sha256 != sha:
                raise MissingFmu(f"FMU {blob.filename}: its bytes do not have the SHA-256 {sha} they were sent with")
            _SHIPPED[sha] = blob
            _HOLDERS[sha] += 1


def forget_fmus(shas: Iterable[str]) -> None:
    """Undo one :func:`receive_fmus` of ``shas``; an FMU no one holds any more is removed from this
    process and its cache file deleted."""
    with _LOCK:
        for sha in shas:
            _HOLDERS[sha] -= 1
            if _HOLDERS[sha] <= 0:
                del _HOLDERS[sha]
                _SHIPPED.pop(sha, None)
                path = _LOCAL.pop(sha, None)
                if path is not None:
                    shutil.rmtree(path.parent, ignore_errors=True)


def local_fmu(sha: str) -> Path:
    """The file of the FMU with this SHA-256 in this process's cache, written on first use."""
    with _LOCK:
        path = _LOCAL.get(sha)
        if path is not None and path.is_file():
            return path
        blob = _SHIPPED.get(sha)
        if blob is None:
            raise MissingFmu(f"the FMU with SHA-256 {sha[:12]}… was not shipped to this process ({os.getpid()})")
        folder = _cache_dir() / sha[:16]
        folder.mkdir(parents=True, exist_ok=True)
        path = folder / blob.filename
        tmp = path.with_suffix(".part")
        tmp.write_bytes(blob.data)
        tmp.replace(path)
        _LOCAL[sha] = path
        _WRITES[sha] += 1
        return path


def fmu_cache_stats() -> dict[str, Any]:
    """This process's FMU cache: its pid, how often each FMU was written, the FMUs it holds."""
    with _LOCK:
        return {"pid": os.getpid(), "writes": dict(_WRITES), "held": sorted(_SHIPPED)}


try:  # a worker plugin needs distributed; the serial runner does not
    from distributed.diagnostics.plugin import WorkerPlugin as _WorkerPlugin
except ImportError:  # pragma: no cover - dask[distributed] is in requirements.txt
    _WorkerPlugin = object


class FmuPlugin(_WorkerPlugin):
    """Carries FMU bytes to every worker of a Dask cluster, including workers that join or restart
    after it was registered; :meth:`teardown` (at unregistration) removes them again."""

    def __init__(self, blobs: Mapping[str, FmuBlob]):
        self.blobs = dict(blobs)
        self.name = f"hexapod-fmus-{uuid.uuid4().hex[:12]}"

    def setup(self, worker=None):
        receive_fmus(self.blobs)

    def teardown(self, worker=None):
        forget_fmus(self.blobs)


# ------------------------------------------------------------------------------------------------
# One run, self-contained
# ------------------------------------------------------------------------------------------------


def _canonical(value: Any) -> Any:
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value)
    if isinstance(value, Mapping):
        return {str(k): _canonical(v) for k, v in sorted(value.items())}
    if isinstance(value, (list, tuple)):
        return [_canonical(v) for v in value]
    return str(value)


@dataclass(frozen=True)
class RunSpec:
    """Everything one co-simulation is made of; a worker needs nothing else (but the FMU bytes,
    by hash, and the package).

    Attributes:
        scenario: the scenario's name (the run name the claims know, e.g. ``"bump_6dof"``).
        parameters: every parameter set, ``("role.name", typed value)``: the scenario's, then
            the overrides on top.
        start, stop, step: the times (s); ``step`` None: the connection table's default.
        quantize: the scenario's quantisation of exchanged values.
        connections: the connection table, None for the package's hexapod table.
        connections_id: SHA-256 of the connection table's file (``"package"`` for the default).
        scheme, order: the coupling (:mod:`hexapod_cosim.master`).
        fmus: ``(role, SHA-256 of the FMU's bytes)`` in the roles' order (the master's stepping and
            column order, and Gauss-Seidel's default order).
        claims: keys of the claims of :mod:`hexapod_cosim.claims` to judge on the run alone.
        labels: the row's describing columns (not part of the key).
    """

    scenario: str
    parameters: tuple[tuple[str, Any], ...]
    stop: float
    start: float = 0.0
    step: float | None = None
    quantize: tuple[tuple[str, Any], ...] = ()
    connections: Any = None
    connections_id: str = "package"
    scheme: str = "jacobi"
    order: tuple[str, ...] | None = None
    fmus: tuple[tuple[str, str], ...] = ()
    claims: tuple[str, ...] = ()
    labels: tuple[tuple[str, Any], ...] = ()

    def identity(self) -> dict[str, Any]:
        """What the key hashes: the scenario's name, the times, every parameter, the
        quantisation, the connection table, the coupling and the FMUs."""
        return {
            "scenario": self.scenario,
            "start": float(self.start),
            "stop": float(self.stop),
            "step": None if self.step is None else float(self.step),
            "parameters": {name: _canonical(v) for name, v in sorted(self.parameters)},
            "quantize": {name: _canonical(v) for name, v in sorted(self.quantize)},
            "connections": self.connections_id,
            "scheme": self.scheme,
            "order": list(self.order) if self.order is not None else None,
            "fmus": dict(sorted(self.fmus)),
        }

    @cached_property
    def key(self) -> str:
        """First 20 hex digits of the SHA-256 of :meth:`identity` as canonical JSON."""
        text = json.dumps(self.identity(), sort_keys=True, separators=(",", ":"), allow_nan=True)
        return hashlib.sha256(text.encode("utf-8")).hexdigest()[:20]


def prepare(job: Job, store: FmuStore, claims: Sequence[str] | None = None) -> RunSpec:
    """The :class:`RunSpec` of a job (on the client): loads the scenario, reads the FMUs into
    ``store``, merges and types the parameters. ``claims``: the claim keys to judge (default: the
    claims on the scenario alone, :func:`hexapod_cosim.results.claim_keys`). Raises
    :class:`ConfigError` for a missing scenario or FMU, an unknown or unsettable parameter, a value
    of the wrong type or bump parameters that differ between the FMUs; a value outside its range is
    left to the run (its row says so)."""
    return _prepare(job, store, claims)[0]


def _prepare(job: Job, store: FmuStore, claims: Sequence[str] | None = None):
    from . import connections as _conn
    from .fmu import coerce_value
    from .results import claim_keys
    from .scenario import load_scenario, resolve_fmus, scenario_parameters

    scenario = load_scenario(str(job.scenario))
    paths = resolve_fmus(scenario, job.fmus)
    shas = {role: store.add(path) for role, path in paths.items()}
    typed = []
    for qualified, value in scenario_parameters(scenario, list(job.overrides)).items():
        role, name = _conn.split_qualified(qualified, shas, context="parameter")
        variables = store.variables(shas[role])
        var = variables.get(name)
        if var is None:
            import difflib

            close = difflib.get_close_matches(name, list(variables), n=3, cutoff=0.6)
            hint = f"; did you mean {', '.join(repr(f'{role}.{c}') for c in close)}?" if close else ""
            raise ConfigError(f"'{qualified}': the {role} FMU has no variable '{name}'{hint}")
        if var.causality not in ("parameter", "input") or var.variability == "constant":
            raise ConfigError(f"'{qualified}' is a {var.variability} {var.causality} and cannot be set")
        typed.append((qualified, coerce_value(var, value, role)))
    connections, connections_id = None, "package"
    if scenario.connections is not None:
        connections = _conn.load_table(scenario.connections)
        connections_id = hashlib.sha256(Path(scenario.connections).read_bytes()).hexdigest()
    spec = RunSpec(
        scenario=scenario.name,
        parameters=tuple(typed),
        stop=float(scenario.stop if job.stop is None else job.stop),
        start=float(scenario.start),
        step=scenario.step,
        quantize=tuple(scenario.quantize.items()),
        connections=connections,
        connections_id=connections_id,
        scheme=job.scheme,
        order=tuple(job.order) if job.order is not None else None,
        fmus=tuple(shas.items()),  # in the roles' order: the master steps and records them so
        claims=tuple(claim_keys(scenario.name) if claims is None else claims),
        labels=tuple((job.labels or {}).items()),
    )
    return spec, scenario


@dataclass
class RunResult:
    """What :func:`execute` gives back (as data, from any worker).

    Attributes:
        key: the spec's key.
        row: status, message, wall time, worker, every metric and claim
            (:func:`hexapod_cosim.results.row_columns`; no labels, no key).
        data: the result table, if asked for and the run completed.
        completed: the co-simulation reached its stop time.
        parameters, start_values: as in :class:`~hexapod_cosim.master.CosimResult`.
    """

    key: str
    row: dict[str, Any]
    data: np.ndarray | None = None
    completed: bool = False
    parameters: dict[str, dict[str, Any]] = field(default_factory=dict)
    start_values: dict[str, dict[str, Any]] = field(default_factory=dict)


@dataclass
class LostRun:
    """A run whose result could not be had (no row is written; a resumed sweep runs it again)."""

    key: str
    message: str


def _worker_name() -> str:
    try:
        from distributed import get_worker

        return get_worker().address
    except (ImportError, ValueError):
        import socket

        return f"{socket.gethostname()}:{os.getpid()}"


def execute(spec: RunSpec, keep_data: bool = False) -> RunResult:
    """Run one spec in this process: the co-simulation, then its row (never raises for a failed
    run; raises :class:`MissingFmu` when the FMUs were not shipped here)."""
    from . import results
    from .master import run_cosimulation
    from .scenario import check_bump_in_run

    paths = {role: local_fmu(sha) for role, sha in spec.fmus}
    row: dict[str, Any] = {
        "status": "ok",
        "message": "",
        "simulated [s]": spec.stop - spec.start,
        "worker": _worker_name(),
    }
    t0 = time.perf_counter()
    try:
        result = run_cosimulation(
            paths,
            stop_time=spec.stop,
            step=spec.step,
            start_time=spec.start,
            parameters=dict(spec.parameters),
            connections=spec.connections,
            quantize=dict(spec.quantize),
            progress=False,
            check=check_bump_in_run,
            scheme=spec.scheme,
            order=spec.order,
        )
    except Exception as exc:  # noqa: BLE001 - the run failed: its row says how
        if isinstance(exc, ConfigError):
            status = "bad-input"
        elif isinstance(exc, CosimError):
            status = "non-finite" if (exc.detail or "").startswith("non-finite") else "fmu-error"
        else:
            status = "error"
        row.update(status=status, message=_one_line(exc), **{"wall_time [s]": time.perf_counter() - t0})
        return RunResult(spec.key, row)
    row["wall_time [s]"] = result.wall_time
    try:  # the claims on a bump judge it against the run's own bump
        edges = (result.parameter("plant.terrain.bump.start_y"), result.parameter("plant.terrain.bump.length"))
    except (KeyError, ConfigError):
        edges = None
    try:
        row.update(results.summarise(result.data, spec.scenario, spec.claims, edges, result.parameter))
    except Exception as exc:  # noqa: BLE001 - a bug in a measure must not lose the run
        row.update(status="error", message=f"measuring the run: {_one_line(exc)}")
    return RunResult(
        spec.key,
        row,
        data=result.data if keep_data else None,
        completed=True,
        parameters=result.parameters,
        start_values=result.start_values,
    )


# ------------------------------------------------------------------------------------------------
# Where runs execute
# ------------------------------------------------------------------------------------------------


def machine_workers() -> int:
    """The CPUs this process may use (the size of the default LocalCluster of a sweep)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not on Linux
        return max(1, os.cpu_count() or 1)


def default_workers(n_jobs: int) -> int:
    """min(2, CPU count, number of jobs), at least 1 (the report's default)."""
    return max(1, min(2, os.cpu_count() or 1, n_jobs))


class Pool:
    """Where runs execute (a context manager): in this process (``workers=1``, no scheduler), on
    a LocalCluster of ``workers`` single-threaded processes (default: :func:`machine_workers`), or
    on the Dask cluster of ``scheduler`` (an address such as ``tcp://host:8786``)."""

    def __init__(self, workers: int | None = None, scheduler: str | None = None):
        if scheduler is not None and workers is not None:
            raise ConfigError("--workers sizes the local cluster; a cluster given by --scheduler has its own workers")
        if workers is not None and workers < 1:
            raise ConfigError(f"the number of workers must be at least 1, got {workers}")
        self.scheduler = scheduler
        self.workers = machine_workers() if workers is None and scheduler is None else workers
        self.client = None
        self._stack = contextlib.ExitStack()

    def __enter__(self) -> Pool:
        try:
            if self.scheduler is not None:
                from dask.distributed import Client

                try:
                    self.client = self._stack.enter_context(Client(self.scheduler, timeout="20s"))
                except (OSError, TimeoutError) as exc:
                    raise ConfigError(f"cannot reach the Dask scheduler at {self.scheduler}: {exc}") from None
            elif self.workers > 1:
                from dask.distributed import Client, LocalCluster

                cluster = self._stack.enter_context(
                    LocalCluster(
                        n_workers=self.workers,
                        threads_per_worker=1,
                        processes=True,
                        dashboard_address=None,
                        silence_logs=logging.ERROR,
                        memory_limit=0,  # a 150 s result is ~40 MB; no spilling or pausing of workers
                    )
                )
                self.client = self._stack.enter_context(Client(cluster))
        except BaseException:
            self._stack.close()
            raise
        return self

    def __exit__(self, *exc) -> None:
        self._stack.close()
        self.client = None

    def describe(self) -> str:
        if self.client is None:
            return "this process (serially)"
        n = len(self.client.scheduler_info().get("workers", {}))
        if self.scheduler is not None:
            return f"the Dask cluster at {self.scheduler} ({n} worker(s) now)"
        return f"a local Dask cluster of {n} worker process(es)"

    def run(
        self, specs: Sequence[RunSpec], store: FmuStore, keep_data: bool = False
    ) -> Iterator[tuple[RunSpec, RunResult | LostRun]]:
        """Run ``specs`` and yield ``(spec, result)`` as each finishes: a :class:`RunResult`, or a
        :class:`LostRun` when its result could not be had. Specs with the same key run once (the
        result is yielded for each)."""
        by_key: dict[str, list[RunSpec]] = {}
        for spec in specs:
            by_key.setdefault(spec.key, []).append(spec)
        blobs = store.subset(sha for spec in specs for _, sha in spec.fmus)
        if self.client is None:
            yield from self._serial(by_key, blobs, keep_data)
        else:
            yield from self._dask(by_key, blobs, keep_data)

    @staticmethod
    def _serial(by_key, blobs, keep_data):
        receive_fmus(blobs)
        try:
            for same in by_key.values():
                result = execute(same[0], keep_data)
                for spec in same:
                    yield spec, result
        finally:
            forget_fmus(blobs)

    def _dask(self, by_key, blobs, keep_data):
        from distributed import as_completed
        from distributed.scheduler import KilledWorker

        client = self.client
        plugin = FmuPlugin(blobs)
        client.register_plugin(plugin, name=plugin.name)
        futures = {}
        try:
            for key, same in by_key.items():
                # pure=False with our own key: the scheduler runs each key once and reruns it only
                # when its worker died (no retries of a run that raised: execute never does)
                futures[client.submit(execute, same[0], keep_data, key=f"hexapod-run-{key}", pure=False)] = key
            for future in as_completed(list(futures)):
                key = futures.pop(future)
                try:
                    result: RunResult | LostRun = future.result()
                except KilledWorker as exc:
                    result = _crashed(by_key[key][0], exc)
                except Exception as exc:  # noqa: BLE001 - e.g. the scheduler lost the task
                    result = LostRun(key, f"worker failed: {_one_line(exc)}")
                future.release()
                for spec in by_key[key]:
                    yield spec, result
        finally:
            for future in futures:
                future.cancel()
            with contextlib.suppress(Exception):
                client.unregister_worker_plugin(plugin.name)


def _crashed(spec: RunSpec, exc: BaseException) -> RunResult:
    from dask import config

    tries = config.get("distributed.scheduler.allowed-failures", 3) + 1
    message = f"the worker process running it died {tries} times (e.g. a crash in an FMU): {_one_line(exc)}"
    return RunResult(spec.key, {"status": "crashed", "message": message, "simulated [s]": spec.stop - spec.start})


# ------------------------------------------------------------------------------------------------
# Jobs in, outcomes out
# ------------------------------------------------------------------------------------------------


def run_jobs(
    jobs: Iterable[Job],
    workers: int | None = None,
    on_done: Callable[[Outcome], None] | None = None,
    table=None,
    scheduler: str | None = None,
) -> dict[str, Outcome]:
    """Run ``jobs`` and return name -> :class:`Outcome`, in the order of ``jobs``.

    ``workers``: number of worker processes (default :func:`default_workers`); 1 runs serially in
    this process. ``scheduler``: run on that Dask cluster instead. ``on_done(outcome)`` is called
    as each run finishes (e.g. to print progress). ``table``: a
    :class:`~hexapod_cosim.results.ResultsTable` that gets each run's row (once per key; without
    a table the rows carry no claims, which callers with the data judge themselves).
    Jobs are handed out in the order given: put the longest first.
    """
    jobs = list(jobs)
    names = [j.name for j in jobs]
    if len(set(names)) != len(names):
        raise ConfigError(f"job names must be unique, got {names}")
    if workers is not None and workers < 1:
        raise ConfigError(f"the number of workers must be at least 1, got {workers}")
    store = FmuStore()
    done: dict[str, Outcome] = {}
    ready: list[tuple[Job, RunSpec, Any]] = []
    for job in jobs:
        try:
            # the claims on one run are measured in the workers only for a table's rows
            spec, scenario = _prepare(job, store, None if table is not None else ())
        except ConfigError as exc:
            done[job.name] = Outcome(job.name, str(job.scenario), error=_one_line(exc))
            if on_done is not None:
                on_done(done[job.name])
            continue
        ready.append((job, spec, scenario))
    if ready:
        if scheduler is None:
            workers = min(default_workers(len(ready)) if workers is None else workers, len(ready))
        keep = any(job.keep_data or job.csv is not None for job, _, _ in ready)
        by_spec = {id(spec): (job, scenario) for job, spec, scenario in ready}
        with Pool(None if scheduler else workers, scheduler) as pool:
            for spec, result in pool.run([spec for _, spec, _ in ready], store, keep_data=keep):
                job, scenario = by_spec[id(spec)]
                outcome = _outcome(job, spec, scenario, result)
                if table is not None and isinstance(result, RunResult):
                    table.add(outcome.row)
                done[job.name] = outcome
                if on_done is not None:
                    on_done(outcome)
    return {name: done[name] for name in names}


def _outcome(job: Job, spec: RunSpec, scenario, result: RunResult | LostRun) -> Outcome:
    from .table import write_csv

    outcome = Outcome(
        name=job.name,
        scenario=str(scenario.path),
        description=scenario.description,
        stop_time=spec.stop,
        key=spec.key,
    )
    if isinstance(result, LostRun):
        outcome.status, outcome.error = "lost", result.message
        return outcome
    outcome.status = result.row["status"]
    outcome.wall_time = float(result.row.get("wall_time [s]", 0.0))
    outcome.row = {"key": spec.key, **dict(spec.labels), **result.row}
    outcome.ok = result.completed
    if not result.completed or outcome.status != "ok":
        outcome.error = result.row["message"]  # why it failed, or how it fell
    if not result.completed:
        return outcome
    outcome.parameters = result.parameters
    outcome.start_values = result.start_values
    if job.csv is not None and result.data is not None:
        outcome.csv = write_csv(result.data, job.csv)
    outcome.data = result.data if job.keep_data else None
    return outcome


def run_job(job: Job) -> Outcome:
    """Run one job in this process (see :func:`run_jobs`)."""
    return run_jobs([job], workers=1)[job.name]
