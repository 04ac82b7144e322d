#!/usr/bin/env python3
"""Speed figures of the Python co-simulation (printed, never asserted).

Runs the plant and controller FMUs through hexapod_cosim's master, standing 10 s, walking
(PD, 4 cycles) 40 s and the 150 s bump scenario of Sec. 5.2 (bump_6dof), and prints the wall
time, the real-time factor, the time spent inside each FMU's fmi2DoStep and the rest (the
master: get/set, recording), in total and per communication step.

    .venv/bin/python scripts/bench_cosim.py [--plant FMU] [--controller FMU]
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import defaultdict
from pathlib import Path

from hexapod_cosim import HexapodCosimError, run_cosimulation, run_scenario
from hexapod_cosim.fmu import Fmu

RUNS = [("standing", 0, 10.0), ("walking (PD, 4 cycles)", 4, 40.0), ("bump_6dof (scenario)", None, 150.0)]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plant", type=Path, default=Path("build/fmu/HexapodPlant.fmu"))
    parser.add_argument("--controller", type=Path, default=Path("build/fmu/HexapodController.fmu"))
    parser.add_argument("--step", type=float, default=0.01, help="communication step [s]")
    args = parser.parse_args()

    spent: dict[str, float] = defaultdict(float)
    original = Fmu.do_step

    def timed(self, t, h):
        t0 = time.perf_counter()
        try:
            return original(self, t, h)
        finally:
            spent[self.role] += time.perf_counter() - t0

    Fmu.do_step = timed
    print(f"communication step {args.step} s, FMUs through fmpy's FMU2Slave, one core")
    try:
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
            master = result.wall_time - spent["plant"] - spent["controller"]
            print(
                f"{label:24} {result.wall_time:6.2f} s wall for {seconds:5.1f} s simulated = "
                f"{seconds / result.wall_time:5.1f}x real time: plant {spent['plant']:5.2f} s, controller "
                f"{spent['controller']:5.2f} s, master {master:5.2f} s; per step "
                f"{spent['plant'] / steps * 1e6:6.1f} / {spent['controller'] / steps * 1e6:5.1f} / "
                f"{master / steps * 1e6:5.1f} us"
            )
    except HexapodCosimError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    finally:
        Fmu.do_step = original
    return 0


if __name__ == "__main__":
    sys.exit(main())
