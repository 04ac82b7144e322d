"""Sweeps: ``python -m hexapod_cosim sweep SPEC.toml [--scheduler ADDRESS] [--out DIR] [--workers N]``.

A sweep runs one base scenario over a set of parameter points -- a grid, random draws, or both --
each under ``replicates`` small perturbations and the coupling ``schemes`` asked for, and writes
one row per run into ``DIR/results.csv`` (:mod:`hexapod_cosim.results`). The runs go through the
one runner (:mod:`hexapod_cosim.runner`) that the report uses too: in this process, on a Dask
LocalCluster sized to this machine, or on an existing Dask cluster (``--scheduler``).

Spec format (TOML; every key but ``scenario`` is optional)::

    description = "friction x bump height over the 6-DoF bump run"
    scenario = "bump_6dof"     # the base scenario: a name in scenarios/ or a .toml file
                               # (relative to the spec)
    stop = 60.0                # s, instead of the scenario's stop time (> 5 s: the metrics start there)
    replicates = 4             # runs per point and scheme: replicate 0 unperturbed, replicate r
                               # with the initial yaw moved by ensemble.perturbation(r) (+1, -1,
                               # +2, ... nrad)
    schemes = ["jacobi"]       # coupling schemes (hexapod_cosim.ensemble.SCHEMES)

    [set]                      # fixed overrides on top of the scenario (like --set)
    "plant.physics.step" = 0.0005

    [grid]                     # every combination of these values (the first key varies slowest)
    "plant.contact.friction" = [0.25, 0.35, 0.5]
    "plant.terrain.bump.height" = [0.03, 0.05, 0.07]   # m

    [random]                   # `draws` points, each parameter drawn independently
    seed = 7                   # required: the draws are a function of the seed
    draws = 10
    "controller.gait.swing_height" = { uniform = [0.045, 0.065] }   # low, high
    "plant.contact.stiffness" = { normal = [1e5, 1e4] }             # mean, standard deviation

    [link]                     # parameters that take another parameter's value at every point
    "controller.terrain.bump.start_y" = "plant.terrain.bump.start_y"

    [fmus]                     # FMU files (relative to the current directory), else the scenario's
    plant = "build/fmu/HexapodPlant.fmu"

With both a grid and random draws, every grid point is combined with every draw (the same draws
at each grid point, so that grid points are compared on equal draws). The draws come from
Python's ``random.Random(seed)`` (its ``random()`` sequence is stable across Python versions):
a uniform value is ``low + (high - low) u``, a normal one is Box-Muller's
``mean + sd sqrt(-2 ln(1 - u1)) cos(2 pi u2)``, drawn parameter by parameter in the order of the
file. Every parameter name is checked against the FMUs' model descriptions before anything runs;
a value outside its range is left to the run, whose row then says so (status ``bad-input``).

Each run has a key, a hash of everything it is made of (:attr:`hexapod_cosim.runner.RunSpec.key`):
rows already in ``results.csv`` are not run again (resume); rows of other sweeps or other FMUs in
the file are kept, but the plots and the summary use only this sweep's. Output, in ``DIR``
(default ``build/sweeps/<spec name>/``): ``results.csv``, ``sweep.json`` (the spec, the FMUs'
SHA-256, the plan), and the plots of :mod:`hexapod_cosim.sweepplots`.
"""

from __future__ import annotations

import itertools
import json
import math
import random
import sys
import time
import tomllib
from collections import Counter
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from . import ensemble as _ens
from . import metrics as _metrics
from .errors import ConfigError

_TOP_KEYS = {"description", "scenario", "stop", "replicates", "schemes", "set", "grid", "random", "link", "fmus"}
_ROLES = ("plant", "controller")
#: the label columns of a sweep's results table (then the varied parameters)
LABELS = ("scenario", "point", "scheme", "replicate", "perturbation [rad]")
RESULTS = "results.csv"


@dataclass
class SweepSpec:
    """A parsed sweep spec (see the module doc).

    Attributes:
        name: the spec file's stem.
        path: the spec file.
        scenario: the base scenario, as :func:`hexapod_cosim.scenario.find_scenario` takes it.
        random: name -> (``"uniform"``, low, high) or (``"normal"``, mean, sd).
    """

    name: str
    scenario: str
    path: Path | None = None
    description: str = ""
    stop: float | None = None
    replicates: int = 1
    schemes: tuple[str, ...] = ("jacobi",)
    fixed: dict[str, Any] = field(default_factory=dict)
    grid: dict[str, list[Any]] = field(default_factory=dict)
    random: dict[str, tuple[str, float, float]] = field(default_factory=dict)
    draws: int = 0
    seed: int | None = None
    link: dict[str, str] = field(default_factory=dict)
    fmus: dict[str, Path] = field(default_factory=dict)

    @property
    def varied(self) -> list[str]:
        """The parameters that change between points: grid, random, then linked ones."""
        return [*self.grid, *self.random, *self.link]


def _value_ok(v: Any) -> bool:
    return isinstance(v, bool) or (isinstance(v, (int, float)) and math.isfinite(v)) or isinstance(v, str)


def _qualified(name: str, where: str) -> str:
    role, dot, rest = name.partition(".")
    if not dot or role not in _ROLES or not rest:
        raise ConfigError(f"{where}: '{name}' is not a parameter name of the form plant.NAME or controller.NAME")
    return name


def _number(data: Mapping, key: str, where: str) -> float | None:
    if key not in data:
        return None
    v = data[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ConfigError(f"{where}: '{key}' must be a number, got {v!r}")
    return float(v)


def parse_spec(data: Mapping[str, Any], name: str, path: Path | None = None) -> SweepSpec:
    """Build a :class:`SweepSpec` from parsed TOML; raises :class:`ConfigError` naming the
    problem."""
    where = f"sweep {path or name}"
    unknown = set(data) - _TOP_KEYS
    if unknown:
        raise ConfigError(
            f"{where}: unknown key(s) {', '.join(sorted(unknown))} (known: {', '.join(sorted(_TOP_KEYS))})"
        )
    scenario = data.get("scenario")
    if not isinstance(scenario, str) or not scenario.strip():
        raise ConfigError(f"{where}: 'scenario' (the base scenario's name or file) is missing")
    if scenario.endswith(".toml") and path is not None and not Path(scenario).is_absolute():
        scenario = str(path.parent / scenario)
    description = data.get("description", "")
    if not isinstance(description, str):
        raise ConfigError(f"{where}: 'description' must be a string")
    stop = _number(data, "stop", where)
    if stop is not None and stop <= _metrics.SETTLE_TIME:
        raise ConfigError(
            f"{where}: 'stop' = {stop:g} s leaves nothing to measure: the metrics are taken over "
            f"t >= {_metrics.SETTLE_TIME:g} s"
        )
    replicates = data.get("replicates", 1)
    if isinstance(replicates, bool) or not isinstance(replicates, int) or replicates < 1:
        raise ConfigError(f"{where}: 'replicates' must be a whole number >= 1, got {replicates!r}")
    schemes = data.get("schemes", ["jacobi"])
    if isinstance(schemes, str):
        schemes = [schemes]
    if not isinstance(schemes, list) or not schemes:
        raise ConfigError(f"{where}: 'schemes' must be a non-empty list of {', '.join(_ens.SCHEMES)}")
    for s in schemes:
        if s not in _ens.SCHEMES:
            raise ConfigError(f"{where}: unknown coupling scheme {s!r} (known: {', '.join(_ens.SCHEMES)})")
    if len(set(schemes)) != len(schemes):
        raise ConfigError(f"{where}: 'schemes' names a scheme twice: {schemes}")

    def table(key: str) -> Mapping[str, Any]:
        t = data.get(key, {})
        if not isinstance(t, Mapping):
            raise ConfigError(f"{where}: [{key}] must be a table")
        return t

    fixed = {}
    for k, v in table("set").items():
        if not _value_ok(v):
            raise ConfigError(f"{where}: [set] '{k}' must be a number, a boolean or a string, got {v!r}")
        fixed[_qualified(k, f"{where}: [set]")] = v

    grid = {}
    for k, values in table("grid").items():
        _qualified(k, f"{where}: [grid]")
        if not isinstance(values, list) or not values or not all(_value_ok(v) for v in values):
            raise ConfigError(f"{where}: [grid] '{k}' must be a non-empty list of values, got {values!r}")
        if len(set(map(repr, values))) != len(values):
            raise ConfigError(f"{where}: [grid] '{k}' lists a value twice: {values}")
        grid[k] = list(values)

    rand_table = dict(table("random"))
    seed = rand_table.pop("seed", None)
    draws = rand_table.pop("draws", None)
    rand: dict[str, tuple[str, float, float]] = {}
    for k, law in rand_table.items():
        _qualified(k, f"{where}: [random]")
        if not isinstance(law, Mapping) or len(law) != 1 or next(iter(law)) not in ("uniform", "normal"):
            raise ConfigError(
                f"{where}: [random] '{k}' must be {{ uniform = [low, high] }} or {{ normal = [mean, sd] }}, got {law!r}"
            )
        kind, pair = next(iter(law.items()))
        if (
            not isinstance(pair, list)
            or len(pair) != 2
            or not all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in pair)
        ):
            raise ConfigError(f"{where}: [random] '{k}': {kind} takes two numbers, got {pair!r}")
        a, b = float(pair[0]), float(pair[1])
        if kind == "uniform" and not a < b:
            raise ConfigError(f"{where}: [random] '{k}': uniform needs low < high, got [{a:g}, {b:g}]")
        if kind == "normal" and not b > 0:
            raise ConfigError(f"{where}: [random] '{k}': normal needs a standard deviation > 0, got {b:g}")
        rand[k] = (kind, a, b)
    if rand:
        if isinstance(seed, bool) or not isinstance(seed, int):
            raise ConfigError(f"{where}: [random] needs 'seed' (a whole number): the draws are a function of it")
        if isinstance(draws, bool) or not isinstance(draws, int) or draws < 1:
            raise ConfigError(f"{where}: [random] needs 'draws' (a whole number >= 1), got {draws!r}")
    elif seed is not None or draws is not None:
        raise ConfigError(f"{where}: [random] has 'seed'/'draws' but no parameter to draw")

    link = {}
    for k, src in table("link").items():
        _qualified(k, f"{where}: [link]")
        if not isinstance(src, str) or src not in {*grid, *rand, *fixed}:
            raise ConfigError(f"{where}: [link] '{k}' must name a parameter of [grid], [random] or [set], got {src!r}")
        link[k] = src

    seen: dict[str, str] = {}
    for section, names in (("set", fixed), ("grid", grid), ("random", rand), ("link", link)):
        for k in names:
            if k in seen:
                raise ConfigError(f"{where}: '{k}' is in both [{seen[k]}] and [{section}]")
            seen[k] = section
    fmus = {}
    for role, p in table("fmus").items():
        if role not in _ROLES or not isinstance(p, str):
            raise ConfigError(f"{where}: [fmus] maps plant/controller to FMU files, got {role} = {p!r}")
        fmus[role] = Path(p)

    return SweepSpec(
        name=name,
        scenario=scenario,
        path=path,
        description=description,
        stop=stop,
        replicates=replicates,
        schemes=tuple(schemes),
        fixed=fixed,
        grid=grid,
        random=rand,
        draws=draws or 0,
        seed=seed,
        link=link,
        fmus=fmus,
    )


def load_spec(path: str | Path) -> SweepSpec:
    """Read and parse a sweep spec file."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"sweep spec not found: {path}")
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ConfigError(f"sweep spec {path} is not valid TOML: {exc}") from None
    return parse_spec(data, path.stem, path)


# ------------------------------------------------------------------------------------------------
# The plan
# ------------------------------------------------------------------------------------------------


def draw(spec: SweepSpec) -> list[dict[str, float]]:
    """The random draws of a spec (see the module doc for the rule)."""
    if not spec.random:
        return [{}]
    rng = random.Random(spec.seed)
    out = []
    for _ in range(spec.draws):
        point = {}
        for name, (kind, a, b) in spec.random.items():
            if kind == "uniform":
                point[name] = a + (b - a) * rng.random()
            else:
                u1, u2 = rng.random(), rng.random()
                point[name] = a + b * math.sqrt(-2.0 * math.log(1.0 - u1)) * math.cos(2.0 * math.pi * u2)
        out.append(point)
    return out


def points(spec: SweepSpec) -> list[dict[str, Any]]:
    """Every point: each grid combination with each draw, then the linked parameters."""
    grid = [dict(zip(spec.grid, combo)) for combo in itertools.product(*spec.grid.values())] if spec.grid else [{}]
    out = []
    for g in grid:
        for d in draw(spec):
            p = {**g, **d}
            for target, src in spec.link.items():
                p[target] = p[src] if src in p else spec.fixed[src]
            out.append(p)
    return out


@dataclass
class Planned:
    """One run of a sweep: its job and its spec (with the key)."""

    job: Any
    spec: Any


def plan(spec: SweepSpec, fmus: Mapping[str, str | Path | None] | None = None, store=None) -> list[Planned]:
    """Every run of the sweep (points x schemes x replicates), prepared (:func:`hexapod_cosim.runner.prepare`):
    parameter names checked against the FMUs, values typed, keys computed. Raises
    :class:`ConfigError` (the spec's name first) for anything that would make every run fail."""
    from .runner import FmuStore, Job, prepare
    from .scenario import find_scenario, load_scenario

    where = f"sweep {spec.path or spec.name}"
    store = store if store is not None else FmuStore()
    try:
        scenario = load_scenario(spec.scenario)
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None
    stop = spec.stop if spec.stop is not None else scenario.stop
    if stop - scenario.start <= _metrics.SETTLE_TIME:
        raise ConfigError(
            f"{where}: the runs stop at {stop:g} s, the metrics are taken over t >= {_metrics.SETTLE_TIME:g} s"
        )
    given = {**spec.fmus, **{k: v for k, v in (fmus or {}).items() if v is not None}}
    scenario_file = str(find_scenario(spec.scenario).resolve())
    out: list[Planned] = []
    for k, point in enumerate(points(spec)):
        overrides = [*spec.fixed.items(), *point.items()]
        try:
            base = _ens.base_yaw(scenario_file, overrides)
        except ConfigError as exc:
            raise ConfigError(f"{where}: point {k} {point}: {exc}") from None
        for scheme in spec.schemes:
            for r in range(spec.replicates):
                member = _ens.Member(scheme, r)
                master_scheme, order = member.coupling
                job = Job(
                    f"{k}/{member.label}",
                    scenario_file,
                    [*overrides, *member.overrides(base)],
                    fmus=given or None,
                    stop=spec.stop,
                    keep_data=False,
                    scheme=master_scheme,
                    order=order,
                    labels={"scenario": scenario.name, "point": k, **member.labels(), **point},
                )
                try:
                    run = prepare(job, store)
                except ConfigError as exc:
                    raise ConfigError(f"{where}: point {k} {point}: {exc}") from None
                out.append(Planned(job, run))
    keys: dict[str, str] = {}
    for p in out:
        if p.spec.key in keys:
            raise ConfigError(
                f"{where}: runs {keys[p.spec.key]} and {p.job.name} are the same run (same parameters, coupling "
                "and FMUs); a sweep runs each once"
            )
        keys[p.spec.key] = p.job.name
    return out


# ------------------------------------------------------------------------------------------------
# Running it
# ------------------------------------------------------------------------------------------------


@dataclass
class SweepSummary:
    """What a sweep did.

    Attributes:
        planned: runs in the sweep; skipped: of them already in the table (resume);
        ran: run now; statuses: status -> number of this sweep's rows; lost: runs without a row.
        rows: this sweep's rows (key -> column -> text), in plan order.
    """

    out_dir: Path
    table: Path
    planned: int
    skipped: int
    ran: int
    lost: list[str]
    statuses: Counter
    rows: list[dict[str, str]]
    files: list[Path] = field(default_factory=list)
    wall_time: float = 0.0


def default_out(spec: SweepSpec) -> Path:
    return Path("build") / "sweeps" / spec.name


def run_sweep(
    spec: SweepSpec | str | Path,
    out_dir: str | Path | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    fmus: Mapping[str, str | Path | None] | None = None,
    progress: bool | None = None,
    plots: bool = True,
    log: Callable[[str], None] | None = None,
    on_row: Callable[[dict[str, Any]], None] | None = None,
) -> SweepSummary:
    """Run a sweep (a :class:`SweepSpec` or a spec file) and write its results table and plots.

    ``workers``: size of the local Dask cluster (default: this machine's CPUs; 1 runs in this
    process); ``scheduler``: run on that Dask cluster instead. ``progress``: the progress bar
    (default: when stderr is a terminal). ``on_row(row)`` is called after each row is written.
    """
    from tqdm import tqdm

    from .results import ResultsTable, claim_keys, columns
    from .runner import FmuStore, LostRun, Pool

    t0 = time.perf_counter()
    log = log or (lambda s: print(s, file=sys.stderr))
    if not isinstance(spec, SweepSpec):
        spec = load_spec(spec)
    if workers is not None and scheduler is not None:
        raise ConfigError("--workers sizes the local cluster; a cluster given by --scheduler has its own workers")
    if workers is not None and workers < 1:
        raise ConfigError(f"--workers must be at least 1, got {workers}")
    store = FmuStore()
    runs = plan(spec, fmus, store)
    out_dir = Path(out_dir) if out_dir is not None else default_out(spec)
    out_dir.mkdir(parents=True, exist_ok=True)
    scenario_name = runs[0].spec.scenario
    header = columns([*LABELS, *spec.varied], claim_keys(scenario_name))
    _write_manifest(out_dir, spec, runs, store)
    keys = {p.spec.key for p in runs}
    statuses: Counter = Counter()
    lost: list[str] = []
    with ResultsTable(out_dir / RESULTS, header, log=log) as table:
        todo = [p for p in runs if p.spec.key not in table]
        skipped = len(runs) - len(todo)
        others = len(set(table.rows) - keys)
        log(
            f"sweep {spec.name}: {len(runs)} run(s) ({len(runs) // (spec.replicates * len(spec.schemes))} point(s) x "
            f"{len(spec.schemes)} scheme(s) x {spec.replicates} replicate(s)); {skipped} already in {table.path}"
            + (f" (which also holds {others} row(s) of other sweeps or FMUs, kept)" if others else "")
            + f"; {len(todo)} to run"
        )
        if todo:
            with Pool(workers, scheduler) as pool:
                log(f"sweep {spec.name}: running on {pool.describe()}")
                bar = tqdm(
                    total=len(todo),
                    unit="run",
                    desc=spec.name,
                    file=sys.stderr,
                    disable=(not sys.stderr.isatty()) if progress is None else not progress,
                    dynamic_ncols=True,
                )
                done = failed = 0
                with bar:
                    by_spec = {id(p.spec): p for p in todo}
                    for run_spec, result in pool.run([p.spec for p in todo], store, keep_data=False):
                        p = by_spec[id(run_spec)]
                        if isinstance(result, LostRun):
                            lost.append(p.job.name)
                            log(f"sweep {spec.name}: run {p.job.name} LOST: {result.message}")
                            failed += 1
                        else:
                            row = {"key": run_spec.key, **dict(run_spec.labels), **result.row}
                            table.add(row)
                            done += 1
                            if row["status"] != "ok":
                                failed += 1
                            if on_row is not None:
                                on_row(row)
                        remaining = len(todo) - done - len(lost)
                        bar.set_postfix_str(f"done {done}, failed {failed}, remaining {remaining}", refresh=False)
                        bar.update(1)
        rows = [table.rows[p.spec.key] for p in runs if p.spec.key in table.rows]
    for row in rows:
        statuses[row["status"]] += 1
    summary = SweepSummary(out_dir, out_dir / RESULTS, len(runs), skipped, len(todo) - len(lost), lost, statuses, rows)
    if plots and rows:
        from .sweepplots import plot_sweep

        drawn = [*spec.grid, *spec.random]  # linked parameters repeat their source
        summary.files = plot_sweep(
            out_dir, rows, drawn, claim_keys(scenario_name), grid=list(spec.grid), title=spec.name
        )
    summary.wall_time = time.perf_counter() - t0
    counts = ", ".join(f"{n} {s}" for s, n in sorted(statuses.items()))
    log(
        f"sweep {spec.name}: {len(rows)} of {len(runs)} runs in {summary.table} ({counts or 'none'})"
        + (f"; {len(lost)} LOST (run the command again to resume them)" if lost else "")
        + f"; {summary.wall_time:.0f} s"
    )
    return summary


def _write_manifest(out_dir: Path, spec: SweepSpec, runs: Sequence[Planned], store) -> None:
    shas = {role: sha for role, sha in runs[0].spec.fmus}
    manifest = {
        "spec": str(spec.path) if spec.path else spec.name,
        "spec_text": spec.path.read_text(encoding="utf-8") if spec.path else None,
        "scenario": spec.scenario,
        "fmus": {role: {"file": store.blobs[sha].filename, "sha256": sha} for role, sha in shas.items()},
        "runs": [{"name": p.job.name, "key": p.spec.key, **dict(p.spec.labels)} for p in runs],
    }
    (out_dir / "sweep.json").write_text(json.dumps(manifest, indent=1) + "\n", encoding="utf-8")
