#!/usr/bin/env python3
"""Step-size and engine study of the plant (issue 15, docs/decisions.md "Plant engines").

For each engine and physics.step, runs stand, walk_pd, even_b and bump_6dof under the three
coupling schemes (hexapod_cosim.ensemble, unperturbed) and prints, per scenario, the median and
range over those members of: static sinking and Σ contact force (stand), mean height, advance
per cycle, RMS x / yaw / pitch / roll errors, the 99th percentile of the loaded soles' slip speed
and the median slip per support phase. Prints a Markdown table; asserts nothing.

    .venv/bin/python scripts/step_study.py [--engines reduced,rapier] [--steps 0.25,0.5,1,2,5]
        [--scenarios stand,walk_pd,even_b,bump_6dof] [--replicates 1] [--set plant.NAME=VALUE ...]
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np
from hexapod_cosim import ensemble as ens
from hexapod_cosim import metrics as m
from hexapod_cosim.cli import add_sets
from hexapod_cosim.runner import run_jobs

ENGINES = {"reduced": 1, "rapier": 2}


def figures(scenario: str, d: np.ndarray) -> dict[str, float]:
    if scenario == "stand":
        return {
            "sinking [mm]": 1e3 * float(np.mean([d[f"plant.leg[{i}].foot.penetration"][-1] for i in range(1, 7)])),
            "Σ force / weight": float(sum(d[f"plant.leg[{i}].foot.force"][-1] for i in range(1, 7)) / (24.9 * 9.81)),
            "height [mm]": 1e3 * float(d["plant.body.height"][-1]),
        }
    w = d[m.window(d)]
    cycles = (d["time"][-1] - d["time"][0]) / m.CYCLE
    return {
        "mean height [mm]": 1e3 * float(np.mean(w["plant.body.height"])),
        "advance/cycle [mm]": 1e3 * float((d["plant.body.y"][-1] - d["plant.body.y"][0]) / cycles),
        "RMS x [mm]": 1e3 * m.dof_stats(d, "x").rms,
        "RMS yaw [mrad]": 1e3 * m.dof_stats(d, "yaw").rms,
        "RMS pitch [mrad]": 1e3 * m.dof_stats(d, "pitch").rms,
        "RMS roll [mrad]": 1e3 * m.dof_stats(d, "roll").rms,
        "slip p99 [mm/s]": 1e3 * float(np.percentile(m.loaded_slip_speeds(d), 99)),
        "slip/phase [mm]": 1e3 * float(np.median(m.slip_per_support_phase(d))),
    }


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--engines", default="reduced,rapier")
    p.add_argument("--steps", default="0.25,0.5,1,2,5", help="physics.step values [ms]")
    p.add_argument("--scenarios", default="bump_6dof,even_b,walk_pd,stand")
    p.add_argument("--replicates", type=int, default=1)
    p.add_argument("--workers", type=int, default=2)
    add_sets(p, "a further override of every run, e.g. plant.contact.stick_damping=1e7 (repeatable)")
    a = p.parse_args()
    extra = a.sets
    members = ens.members(a.replicates)
    jobs = []
    for engine in a.engines.split(","):
        for ms in a.steps.split(","):
            for job in ens.jobs(
                a.scenarios.split(","),
                members,
                [("plant.physics.engine", ENGINES[engine]), ("plant.physics.step", float(ms) * 1e-3), *extra],
            ):
                job.name = f"{engine}|{ms}|{job.name}"
                jobs.append(job)
    t0 = time.perf_counter()
    outcomes = run_jobs(jobs, workers=a.workers)
    print(
        f"{len(jobs)} runs in {time.perf_counter() - t0:.0f} s; median [min, max] over {len(members)} members",
        file=sys.stderr,
    )
    table: dict[tuple[str, str, str], dict[str, list[float]]] = {}
    for name, o in outcomes.items():
        engine, ms, job = name.split("|")
        scenario = job.partition("@")[0]
        key = (scenario, engine, ms)
        if not o.ok:
            table.setdefault(key, {}).setdefault("FAILED", []).append(float("nan"))
            print(f"{name}: {o.error}", file=sys.stderr)
            continue
        for k, v in figures(scenario, o.data).items():
            table.setdefault(key, {}).setdefault(k, []).append(v)
    for scenario in a.scenarios.split(","):
        keys = [k for k in table if k[0] == scenario]
        cols = sorted(
            {c for k in keys for c in table[k]},
            key=lambda c: list(table[keys[0]]).index(c) if c in table[keys[0]] else 99,
        )
        print(f"\n### {scenario}\n")
        print("| engine | step [ms] | " + " | ".join(cols) + " |")
        print("|---|---:|" + "---:|" * len(cols))
        for k in keys:
            cells = []
            for c in cols:
                v = np.asarray(table[k].get(c, [np.nan]))
                cells.append(f"{np.median(v):.3g} [{v.min():.3g}, {v.max():.3g}]" if len(v) > 1 else f"{v[0]:.3g}")
            print(f"| {k[1]} | {k[2]} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
