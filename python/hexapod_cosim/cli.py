"""Command line: ``python -m hexapod_cosim {run,plot,report,sweep,info,ssp} ...``.

Examples::

    python -m hexapod_cosim run --plant build/fmu/HexapodPlant.fmu \\
        --controller build/fmu/HexapodController.fmu --stop 40 --step 0.01 \\
        --set plant.contact.friction=0.35 --set controller.control.mode=1 --out build/run.csv
    python -m hexapod_cosim run --scenario walk_pd --out build/walk_pd.csv
    python -m hexapod_cosim plot build/run.csv --out report/
    python -m hexapod_cosim report --all --out report/ --design report/design.json
    python -m hexapod_cosim sweep scenarios/sweep_friction_bump.toml --out build/sweeps/friction_bump
    python -m hexapod_cosim sweep scenarios/sweep_smoke.toml --scheduler tcp://head:8786
    python -m hexapod_cosim info build/fmu/HexapodPlant.fmu
    python -m hexapod_cosim ssp --out build/fmu/Hexapod.ssp [--scenario bump_6dof]

Errors in the input (a missing file, an unknown variable, a bad scenario, a step an FMU refuses)
print one line ``error: ...`` on stderr and exit with status 2 (bad input) or 1 (the simulation
failed); ``--debug`` shows the traceback instead.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .errors import ConfigError, HexapodCosimError
from .scenario import DEFAULT_FMUS

DEFAULT_PLANT = DEFAULT_FMUS["plant"]
DEFAULT_CONTROLLER = DEFAULT_FMUS["controller"]

EXIT_FAILED = 1
EXIT_BAD_INPUT = 2


def _assignment(text: str) -> tuple[str, str]:
    name, eq, value = text.partition("=")
    if not eq or not name.strip():
        raise argparse.ArgumentTypeError(f"expected ROLE.NAME=VALUE, got '{text}'")
    return name.strip(), value.strip()


def add_sets(parser: argparse.ArgumentParser, help: str) -> None:
    """The repeatable ``--set ROLE.NAME=VALUE`` option (``args.sets``: (name, value) pairs; also
    used by the scripts in ``scripts/``)."""
    parser.add_argument(
        "--set", dest="sets", action="append", default=[], type=_assignment, metavar="ROLE.NAME=VALUE", help=help
    )


class _Parser(argparse.ArgumentParser):
    """argparse that reports errors in one line and exits with EXIT_BAD_INPUT."""

    def error(self, message):  # noqa: D401 - argparse API
        self.exit(EXIT_BAD_INPUT, f"error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="python -m hexapod_cosim", description="Hexapod FMU co-simulation master")
    parser.add_argument("--debug", action="store_true", help="show tracebacks")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    run = sub.add_parser("run", help="co-simulate the plant and the controller FMU")
    run.add_argument("--scenario", help="scenario name (scenarios/NAME.toml) or a .toml file")
    run.add_argument("--plant", type=Path, help=f"plant FMU (default {DEFAULT_PLANT})")
    run.add_argument("--controller", type=Path, help=f"controller FMU (default {DEFAULT_CONTROLLER})")
    run.add_argument("--connections", type=Path, help="connection table (default: the package's hexapod.toml)")
    run.add_argument("--start", type=float, help="start time [s] (default 0)")
    run.add_argument("--stop", type=float, help="stop time [s] (required without a scenario)")
    run.add_argument("--step", type=float, help="communication step [s] (default: controller control.period)")
    add_sets(run, "set a parameter, e.g. plant.contact.friction=0.35 (repeatable; overrides the scenario)")
    run.add_argument(
        "--quantize",
        action="append",
        default=[],
        type=_assignment,
        metavar="SELECTOR=RESOLUTION",
        help="quantise an exchanged value, e.g. plant.body.pitch=0.001 (repeatable)",
    )
    run.add_argument(
        "--bus-quantization",
        nargs="?",
        const="dbc",
        choices=["dbc", "canopen"],
        help="quantise every exchanged value as can-bridge's DBC and motor drivers do "
        "(the direct counterpart of a lockstep run over the CAN bus); canopen: as with "
        "--drives canopen (the drive objects' units)",
    )
    run.add_argument(
        "--scheme", choices=["jacobi", "gauss-seidel"], default="jacobi", help="coupling scheme (default jacobi)"
    )
    run.add_argument(
        "--order",
        type=lambda s: [r.strip() for r in s.split(",")],
        help="Gauss-Seidel order of the roles, e.g. plant,controller (default: plant,controller)",
    )
    run.add_argument("--out", type=Path, help="write the result as CSV to this file")
    run.add_argument("--rerun", type=Path, metavar="FILE.rrd", help="also write a Rerun recording of the run")
    bar = run.add_mutually_exclusive_group()
    bar.add_argument(
        "--progress", dest="progress", action="store_true", default=None, help="always show a progress bar"
    )
    bar.add_argument("--no-progress", dest="progress", action="store_false", help="never show a progress bar")
    run.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS)

    animate = sub.add_parser(
        "animate",
        help="pictures of a run: its animation, or stills at chosen times (--at), and a Rerun recording (--rerun)",
    )
    animate.add_argument("csv", type=Path, help="result CSV of 'run'")
    animate.add_argument(
        "--out",
        type=Path,
        help="the animation (MP4 with ffmpeg, else WebP; default: next to the CSV), or with --at the stills (PNG)",
    )
    animate.add_argument("--at", metavar="T1,T2,...", help="write side and top views at these times (s) instead")
    animate.add_argument("--rerun", type=Path, metavar="FILE.rrd", help="also write a Rerun recording")
    animate.add_argument("--no-animation", action="store_true", help="write only what --at and --rerun ask for")
    animate.add_argument("--scenario", help="the run's scenario (its terrain and geometry; default: flat ground)")
    add_sets(animate, "a parameter of the run, e.g. plant.terrain.bump.enabled=true (repeatable)")
    animate.add_argument("--speed", type=float, default=10.0, help="times real time (default 10)")
    animate.add_argument("--fps", type=float, default=20.0, help="frames per second (default 20)")
    animate.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS)

    plot = sub.add_parser("plot", help="PNG plots of a result CSV")
    plot.add_argument("csv", type=Path, help="result CSV of 'run'")
    plot.add_argument("--out", type=Path, default=Path("report"), help="output folder (default report/)")
    plot.add_argument("--leg", type=int, action="append", help="leg(s) whose joints to plot (default 1)")
    plot.add_argument("--title", help="title prefix (default: the CSV's name)")
    plot.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS)

    report = sub.add_parser(
        "report",
        help="run the Sec. 5 scenarios, write CSVs, the figures and metrics.md",
        description="Run the bump pair of Sec. 5.2 (and with --all Cases A, B, C of Sec. 5.1) in "
        "parallel, then write each run's CSV, the figures fig14..fig22 and metrics.md.",
    )
    report.add_argument(
        "--all",
        dest="include_even",
        action="store_true",
        help="also run the even-terrain Cases A, B, C (Figs. 14-19) and Case C's control runs",
    )
    report.add_argument("--out", type=Path, default=Path("report"), help="output folder (default report/)")
    report.add_argument(
        "--design", type=Path, help="design JSON of `cargo xtask design` (default report/design.json, if present)"
    )
    report.add_argument("--workers", type=int, help="worker processes (default 2; 1 runs serially)")
    report.add_argument("--plant", type=Path, help=f"plant FMU (default {DEFAULT_PLANT})")
    report.add_argument("--controller", type=Path, help=f"controller FMU (default {DEFAULT_CONTROLLER})")
    add_sets(report, "set a parameter in every run (repeatable; overrides the scenarios)")
    report.add_argument("--stop", type=float, help="stop every run at this time [s] (for a quick look)")
    report.add_argument(
        "--replicates",
        type=int,
        help="replicates per coupling scheme of the ensemble the claims are judged over (default 2; 8 with --all)",
    )
    report.add_argument(
        "--reuse",
        action="store_true",
        help="reuse the CSVs of earlier successful runs in the output folder (runs.json)",
    )
    report.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS)

    sweep = sub.add_parser(
        "sweep",
        help="run a parameter sweep (grid, random draws, replicates) on Dask; one results table",
        description="Run the sweep of SPEC.toml (hexapod_cosim.sweep): its base scenario over a grid and/or "
        "random draws of plant and controller parameters, each point under replicates and coupling schemes, "
        "on a Dask cluster (default: a local one sized to this machine). Writes DIR/results.csv (one row per "
        "run; resumed when run again), DIR/sweep.json and the plots.",
    )
    sweep.add_argument("spec", type=Path, help="the sweep spec (TOML), e.g. scenarios/sweep_smoke.toml")
    sweep.add_argument(
        "--scheduler", help="address of an existing Dask scheduler, e.g. tcp://host:8786 (default: a local cluster)"
    )
    sweep.add_argument("--out", type=Path, help="output folder (default build/sweeps/<spec name>/)")
    sweep.add_argument(
        "--workers",
        type=int,
        help="worker processes of the local cluster (default: this machine's CPUs; 1 runs serially)",
    )
    sweep.add_argument("--plant", type=Path, help="plant FMU (default: the spec's, the scenario's or build/fmu/)")
    sweep.add_argument(
        "--controller", type=Path, help="controller FMU (default: the spec's, the scenario's or build/fmu/)"
    )
    sweep.add_argument("--no-plots", dest="plots", action="store_false", help="write the table only")
    sbar = sweep.add_mutually_exclusive_group()
    sbar.add_argument(
        "--progress", dest="progress", action="store_true", default=None, help="always show the progress bar"
    )
    sbar.add_argument("--no-progress", dest="progress", action="store_false", help="never show the progress bar")
    sweep.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS)

    ssp = sub.add_parser("ssp", help="write the coupled system as an SSP 1.0 file (both FMUs, the connections)")
    ssp.add_argument("--out", type=Path, required=True, help="the .ssp file to write")
    ssp.add_argument("--scenario", help="bind this scenario's parameters and times (default: the start values)")
    ssp.add_argument("--plant", type=Path, help=f"plant FMU (default {DEFAULT_PLANT})")
    ssp.add_argument("--controller", type=Path, help=f"controller FMU (default {DEFAULT_CONTROLLER})")
    ssp.add_argument("--connections", type=Path, help="connection table (default: the package's hexapod.toml)")
    ssp.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS)

    info = sub.add_parser("info", help="list the variables of an FMU")
    info.add_argument("fmu", type=Path)
    info.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS)
    return parser


def _cmd_run(args) -> int:
    from .master import run_cosimulation
    from .scenario import check_bump_in_run, load_scenario, resolve_fmus, scenario_parameters

    scenario = load_scenario(args.scenario) if args.scenario else None
    fmus = resolve_fmus(scenario, {"plant": args.plant, "controller": args.controller})
    stop = args.stop if args.stop is not None else (scenario.stop if scenario else None)
    if stop is None:
        raise ConfigError("no stop time: give --stop SECONDS or --scenario NAME")
    start = args.start if args.start is not None else (scenario.start if scenario else 0.0)
    step = args.step if args.step is not None else (scenario.step if scenario else None)
    connections = args.connections or (scenario.connections if scenario else None)
    parameters = scenario_parameters(scenario, args.sets)
    quantize = dict(scenario.quantize) if scenario else {}
    if args.bus_quantization:
        from .canbus import bus_quantization

        quantize.update(bus_quantization(drives=args.bus_quantization))
    quantize.update(dict(args.quantize))

    result = run_cosimulation(
        fmus,
        stop_time=stop,
        step=step,
        start_time=start,
        parameters=parameters,
        connections=connections,
        quantize=quantize,
        progress=args.progress,
        output=args.out,
        check=check_bump_in_run,
        scheme=args.scheme,
        order=args.order,
    )
    where = f", written to {args.out}" if args.out else ""
    print(
        f"simulated {result.stop_time - result.start_time:g} s in {len(result.data) - 1} steps of "
        f"{result.step:g} s ({result.wall_time:.1f} s wall time){where}",
        file=sys.stderr,
    )
    if args.rerun:
        import tempfile

        from .visualize import Job, draw

        with tempfile.TemporaryDirectory(prefix="hexapod-run-") as tmp:
            csv = args.out or result.write_csv(Path(tmp) / "run.csv")
            plant = dict(result.parameters.get("plant", {}))
            name = scenario.name if scenario else "run"
            for path in draw(Job(name, Path(csv), plant, recording=args.rerun)):
                print(f"Rerun recording written to {path} (open it with: rerun {path})", file=sys.stderr)
    return 0


def _cmd_animate(args) -> int:
    from .scenario import load_scenario, scenario_parameters
    from .visualize import Job, draw, parse_times, plant_parameters

    if not args.csv.is_file():
        raise ConfigError(f"result file not found: {args.csv}")
    scenario = load_scenario(args.scenario) if args.scenario else None
    plant = plant_parameters(scenario_parameters(scenario, args.sets))
    at = parse_times(args.at) if args.at else ()
    job = Job(args.csv.stem, args.csv, plant, speed=args.speed, fps=args.fps, recording=args.rerun)
    if at:
        job.stills, job.at = args.out or args.csv.with_name(f"{args.csv.stem}_stills.png"), at
    elif not args.no_animation:
        job.animation = args.out or args.csv.with_suffix(".mp4")
    if job.stills is None and job.animation is None and job.recording is None:
        raise ConfigError("nothing to write: --no-animation without --at or --rerun")
    for path in draw(job, progress=None):
        print(path)
    return 0


def _cmd_plot(args) -> int:
    from .plot import plot_result

    files = plot_result(args.csv, args.out, legs=args.leg or [1], title=args.title)
    for path in files:
        print(path)
    return 0


def _cmd_report(args) -> int:
    from .ensemble import FULL, SMALL
    from .report import make_report

    if args.workers is not None and args.workers < 1:
        raise ConfigError(f"--workers must be at least 1, got {args.workers}")
    replicates = args.replicates if args.replicates is not None else (FULL if args.include_even else SMALL)
    if replicates < 1:
        raise ConfigError(f"--replicates must be at least 1, got {replicates}")
    outcomes, files = make_report(
        args.out,
        include_even=args.include_even,
        design=args.design,
        workers=args.workers,
        fmus={"plant": args.plant, "controller": args.controller},
        overrides=args.sets,
        reuse=args.reuse,
        stop=args.stop,
        replicates=replicates,
    )
    for path in files:
        print(path)
    failed = [name for name, o in outcomes.items() if not o.ok]
    if failed:
        print(
            f"error: {len(failed)} run(s) failed: {', '.join(failed)} (see {args.out / 'metrics.md'})", file=sys.stderr
        )
        return EXIT_FAILED
    return 0


def _cmd_sweep(args) -> int:
    from .sweep import run_sweep

    summary = run_sweep(
        args.spec,
        out_dir=args.out,
        workers=args.workers,
        scheduler=args.scheduler,
        fmus={"plant": args.plant, "controller": args.controller},
        progress=args.progress,
        plots=args.plots,
    )
    print(summary.table)
    for path in summary.files:
        print(path)
    if summary.lost:
        print(
            f"error: {len(summary.lost)} run(s) lost (no result from the cluster); run the same command again "
            "to run them",
            file=sys.stderr,
        )
        return EXIT_FAILED
    return 0


def _cmd_ssp(args) -> int:
    from .master import normalize_parameters
    from .scenario import load_scenario, resolve_fmus, scenario_parameters
    from .ssp import write_ssp

    scenario = load_scenario(args.scenario) if args.scenario else None
    fmus = resolve_fmus(scenario, {"plant": args.plant, "controller": args.controller})
    parameters = normalize_parameters(scenario_parameters(scenario, []), fmus) if scenario else None
    out = write_ssp(
        args.out,
        fmus,
        connections=args.connections or (scenario.connections if scenario else None),
        parameters=parameters,
        start=scenario.start if scenario else 0.0,
        stop=scenario.stop if scenario else None,
    )
    print(out)
    return 0


def _cmd_info(args) -> int:
    from .fmu import Fmu

    with Fmu(args.fmu, "fmu") as fmu:
        md = fmu.model_description
        print(f"{md.modelName}  FMI {md.fmiVersion}  guid {md.guid}")
        for v in md.modelVariables:
            unit = v.unit or (v.declaredType.unit if v.declaredType is not None else None) or ""
            start = "" if v.start is None else f"start={v.start}"
            print(
                f"  {v.valueReference:4d}  {v.causality:<12} {v.variability:<10} {v.type:<8} {v.name:<32} {unit:<8} {start}"
            )
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    debug = args.debug
    try:
        if args.command == "run":
            return _cmd_run(args)
        if args.command == "plot":
            return _cmd_plot(args)
        if args.command == "animate":
            return _cmd_animate(args)
        if args.command == "report":
            return _cmd_report(args)
        if args.command == "sweep":
            return _cmd_sweep(args)
        if args.command == "ssp":
            return _cmd_ssp(args)
        return _cmd_info(args)
    except HexapodCosimError as exc:
        if debug:
            raise
        text = " ".join(str(exc).split())
        print(f"error: {text}", file=sys.stderr)
        return EXIT_BAD_INPUT if isinstance(exc, ConfigError) else EXIT_FAILED
    except BrokenPipeError:  # e.g. `info ... | head`
        sys.stderr.close()
        return 0
    except KeyboardInterrupt:
        print("error: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # an unexpected failure: still one line unless --debug
        if debug:
            raise
        text = " ".join(f"{type(exc).__name__}: {exc}".split())
        print(f"error: {text} (run with --debug for the traceback)", file=sys.stderr)
        return EXIT_FAILED
