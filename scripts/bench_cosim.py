#!/usr/bin/env python3
"""Speed figures of the Python co-simulation (printed, never asserted).

Runs the plant and controller FMUs through hexapod_cosim's master, standing 10 s, walking
(PD, 4 cycles) 40 s and the 150 s bump scenario of Sec. 5.2 (bump_6dof), and prints the wall
time, the real-time factor and its split:

* plant, controller: the time spent inside each FMU's ``fmi2DoStep`` (the C function, timed
  around the ctypes call);
* setup: instantiation, parameters and initialisation of both FMUs (``Master.initialize``);
* master: the rest of the run -- the step loop's ``fmi2Get``/``fmi2Set`` calls (including
  the FMUs' own work in them), the exchange, the recording -- also per communication step.

    .venv/bin/python scripts/bench_cosim.py [--plant FMU] [--controller FMU] [--step H]
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import defaultdict
from pathlib import Path

from hexapod_cosim import HexapodCosimError, run_cosimulation, run_scenario
from hexapod_cosim.fmu import Fmu
from hexapod_cosim.master import Master

RUNS = [("standing", 0, 10.0), ("walking (PD, 4 cycles)", 4, 40.0), ("bump_6dof (scenario)", None, 150.0)]


def _instrument(spent: dict[str, float]):
    """Time every FMU's fmi2DoStep (in ``spent[role]``) and Master.initialize (in
    ``spent["setup"]``); returns the function that undoes it."""
    original_c_function = Fmu.c_function
    original_initialize = Master.initialize
    clock = time.perf_counter

    def c_function(self, name):
        fn = original_c_function(self, name)
        if name != "fmi2DoStep":
            return fn
        role = self.role

        def timed(*args):
            t0 = clock()
            status = fn(*args)
            spent[role] += clock() - t0
            return status

        return timed

    def initialize(self, *args, **kwargs):
        t0 = clock()
        try:
            return original_initialize(self, *args, **kwargs)
        finally:
            spent["setup"] += clock() - t0

    Fmu.c_function = c_function
    Master.initialize = initialize

    def undo():
        Fmu.c_function = original_c_function
        Master.initialize = original_initialize

    return undo


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plant", type=Path, default=Path("build/fmu/HexapodPlant.fmu"))
    parser.add_argument("--controller", type=Path, default=Path("build/fmu/HexapodController.fmu"))
    parser.add_argument("--step", type=float, default=0.01, help="communication step [s]")
    args = parser.parse_args()

    spent: dict[str, float] = defaultdict(float)
    undo = _instrument(spent)
    print(f"communication step {args.step} s, FMUs through hexapod_cosim's master, one core")
    print("split: plant / controller = inside fmi2DoStep; master = the rest of the step loop")
    try:
        from tqdm import tqdm  # noqa: F401 -- imported here, not in the first run's timing

        for label, cycles, seconds in RUNS:
            spent.clear()
            fmus = {"plant": args.plant, "controller": args.controller}
            if cycles is None:
                result = run_scenario("bump_6dof", fmus=fmus, step=args.step, progress=False)
            else:
                result = run_cosimulation(
                    fmus,
                    stop_time=seconds,
                    step=args.step,
                    parameters={"controller": {"gait.cycles": cycles, "control.mode": 1}},
                    progress=False,
                )
            steps = len(result.data) - 1
            plant, controller, setup = spent["plant"], spent["controller"], spent["setup"]
            master = result.wall_time - plant - controller - setup
            print(
                f"{label:24} {result.wall_time:6.2f} s wall for {seconds:5.1f} s simulated = "
                f"{seconds / result.wall_time:5.1f}x real time: plant {plant:5.2f} s, controller "
                f"{controller:5.2f} s, master {master:5.2f} s, setup {setup:5.3f} s; per step "
                f"{plant / steps * 1e6:6.1f} / {controller / steps * 1e6:5.1f} / "
                f"{master / steps * 1e6:5.1f} us (plant / controller / master)"
            )
    except HexapodCosimError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    finally:
        undo()
    return 0


if __name__ == "__main__":
    sys.exit(main())
