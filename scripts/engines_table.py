#!/usr/bin/env python3
"""The cross-validation's metrics for every engine side by side: a Markdown table.

For each scenario of the cross-validation (tests/crossval.py: the same members, physics step,
metrics and tolerances as tests/test_engines.py and tests/test_engines_mujoco.py) and each
metric: the range [min, max] over the ensemble of the reduced engine, rapier and MuJoCo's body
(scripts/mujoco_plant.py, both friction variants), and for each engine but the reduced one
whether its widened range overlaps the reduced engine's ("ok") or by how much it misses (the
gap beyond the tolerance). Printed, never asserted: the verdicts are the tests'.

    .venv/bin/python scripts/engines_table.py [--replicates N] [--engines reduced,rapier,mujoco]
"""

from __future__ import annotations

import argparse
import datetime
import os
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
FMUS = {"plant": REPO / "build/fmu/HexapodPlant.fmu", "controller": REPO / "build/fmu/HexapodController.fmu"}
ENGINES = ("reduced", "rapier", "mujoco")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--replicates", type=int, default=1, help="replicates per coupling scheme (default 1)")
    parser.add_argument("--engines", default=",".join(ENGINES), help=f"comma-separated, of {', '.join(ENGINES)}")
    args = parser.parse_args()
    engines = [e for e in args.engines.split(",") if e]
    unknown = [e for e in engines if e not in ENGINES]
    if unknown or "reduced" not in engines:
        parser.error(f"--engines: {', '.join(unknown) or 'reduced is required'} (known: {', '.join(ENGINES)})")
    if args.replicates < 1:
        parser.error("--replicates must be >= 1")
    missing = [str(p) for p in FMUS.values() if not p.is_file()]
    if missing:
        print(f"error: {', '.join(missing)} missing (make fmus)", file=sys.stderr)
        return 1
    os.environ["HEXAPOD_ENGINES_REPLICATES"] = str(args.replicates)
    sys.path[:0] = [str(REPO / "tests"), str(REPO / "scripts")]
    import crossval as cv
    from hexapod_cosim import ensemble as ens

    runs: dict[str, dict] = {}
    for engine in engines:
        t0 = time.perf_counter()
        if engine == "mujoco":
            for label, stick in (("MuJoCo, impratio 1", False), ("MuJoCo, stick damper", True)):
                runs[label], tracking = cv.mujoco_ensemble(FMUS, stick_damping=stick)
                print(f"{label}: servo error <= {tracking:.1e} rad", file=sys.stderr)
        else:
            runs[engine] = cv.plant_ensemble(engine, FMUS)
        print(f"{engine}: {time.perf_counter() - t0:.0f} s wall", file=sys.stderr)

    others = [name for name in runs if name != "reduced"]
    print(
        f"Engines over {len(cv.MEMBERS)} members ({args.replicates} per coupling scheme), physics step "
        f"{cv.PHYSICS_STEP * 1e3:g} ms, {datetime.date.today()}: range [min, max]; beside each "
        "engine but the reduced one, 'ok' when its range widened by the tolerance meets the reduced "
        "engine's, else the gap beyond the tolerance. Values in mm, mrad, mm/s and mm per cycle.\n"
    )
    print("| scenario, metric | tolerance | " + " | ".join(runs) + " |")
    print("|---|---|" + "---|" * len(runs))
    for scenario in cv.SCENARIOS:
        per_engine = {name: cv.values(runs[name][scenario], scenario) for name in runs}
        values, tolerance = per_engine["reduced"]
        for metric in values:
            tol, scale = tolerance[metric], 1e3
            cells = []
            ref = np.array(values[metric])
            for name in runs:
                v = np.array(per_engine[name][0][metric])
                cell = f"{v.min() * scale:.4g}, {v.max() * scale:.4g}"
                if name in others:
                    gap = ens.range_gap(ref, v) - tol
                    cell += " ok" if gap <= 0 else f" (+{gap * scale:.3g})"
                cells.append(cell)
            print(f"| {scenario}: {metric} | {tol * scale:g} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
