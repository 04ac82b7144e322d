#!/usr/bin/env python3
"""The paper's claims judged over an ensemble under parameter variants (issue 9).

For each variant (a name and parameter overrides set on every run, like ``--set``), runs what the
selected claims need under every member of the ensemble (hexapod_cosim.ensemble: the three coupling
schemes x --replicates), one run at a time by default, judges the claims (hexapod_cosim.claims) and
prints Markdown: per variant the verdict counts, the verdict and "holds in" of every claim whose
verdict is not the same in all variants, and the walk's conditions of Sec. 2, 3, 4.4 (medians over
the members, hexapod_cosim.metrics.walk_conditions). Asserts nothing.

    # the six swing profiles of docs/reproduction.md ("How much this depends on the swing profile")
    .venv/bin/python scripts/claims_under.py --profiles --replicates 2
    # the gait conditions with doubled PD gains
    .venv/bin/python scripts/claims_under.py --claims gait.,slip. \
        --variant "defaults" \
        --variant "K_p, K_v x 2: controller.pd.kp[1]=53.4 controller.pd.kv[1]=0.534 ..."

A variant is ``NAME`` or ``NAME: role.parameter=value ...`` (values as for ``--set``).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
from hexapod_cosim import claims as cl
from hexapod_cosim import ensemble as ens
from hexapod_cosim import metrics as m
from hexapod_cosim.runner import run_jobs

#: docs/reproduction.md's swing profiles (descent, travel end; rise 0.35, travel start 0.2 in each)
PROFILES = ((0.35, 0.8), (0.35, 0.9), (0.35, 1.0), (0.2, 0.85), (0.2, 0.9), (0.15, 0.95))
WALK_RUNS = ("even_b", "bump_6dof", "bump_posture")
WALK_KEYS = (
    ("touch_median", "touchdown median [s]", 1.0),
    ("touch_latest", "touchdown latest [s]", 1.0),
    ("six_loaded", "six loaded", 1.0),
    ("outside", "outside the polygon", 1.0),
    ("slip_max", "slip max [mm/s]", 1e3),
    ("slip_phase_median", "slip per phase [mm]", 1e3),
)
LONGEST_FIRST = ("bump_6dof", "bump_posture")


def _value(text: str):
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return {"true": True, "false": False}.get(text.lower(), text)


def parse_variant(text: str) -> tuple[str, list[tuple[str, object]]]:
    name, _, rest = text.partition(":")
    overrides = []
    for item in rest.split():
        key, eq, value = item.partition("=")
        if not eq:
            raise SystemExit(f"error: '{item}' in variant '{name}' is not role.parameter=value")
        overrides.append((key, _value(value)))
    return name.strip(), overrides


def profile_variants() -> list[tuple[str, list[tuple[str, object]]]]:
    out = []
    for descent, travel_end in PROFILES:
        default = (descent, travel_end) == (0.15, 0.95)
        out.append(
            (
                f"descent {descent:g}, travel end {travel_end:g}" + (" (default)" if default else ""),
                [
                    ("controller.gait.swing_rise", 0.35),
                    ("controller.gait.swing_travel_start", 0.2),
                    ("controller.gait.swing_descent", descent),
                    ("controller.gait.swing_travel_end", travel_end),
                ],
            )
        )
    return out


def judge(overrides, claims, replicates: int, workers: int, fmus, log) -> tuple[list, dict]:
    """The ensemble verdicts of ``claims`` and the walk's conditions under ``overrides``."""
    runs = sorted({r for c in claims for r in c.runs} | set(WALK_RUNS), key=lambda r: (r not in LONGEST_FIRST, r))
    members = ens.members(replicates)
    t0 = time.perf_counter()
    outcomes = run_jobs(ens.jobs(runs, members, overrides, fmus=fmus), workers=workers)
    failed = {k: o.error for k, o in outcomes.items() if not o.ok}
    if failed:
        log(f"  failed runs: {failed}")
    grouped = ens.by_member(outcomes, runs, members)
    data = [{r: o.data for r, o in g.items() if o.ok} for g in grouped.values()]
    log(f"  {len(outcomes)} runs in {time.perf_counter() - t0:.0f} s")
    by_key = {c.key: c for c in claims}
    verdicts = [v for v in cl.evaluate_ensemble(data) if v.claim.key in by_key]
    walk = {}
    for run in WALK_RUNS:
        per = [m.walk_conditions(d[run]) for d in data if run in d]
        walk[run] = {k: float(np.median([p[k] for p in per])) for k, _, _ in WALK_KEYS} if per else {}
    return verdicts, walk


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--variant", action="append", default=[], help="NAME[: role.parameter=value ...]")
    ap.add_argument("--profiles", action="store_true", help="the six swing profiles of docs/reproduction.md")
    ap.add_argument("--claims", help="only the claims whose key starts with one of these (comma-separated)")
    ap.add_argument("--replicates", type=int, default=ens.SMALL, help=f"replicates per scheme (default {ens.SMALL})")
    ap.add_argument("--workers", type=int, default=1, help="worker processes (default 1)")
    ap.add_argument("--plant", default="build/fmu/HexapodPlant.fmu")
    ap.add_argument("--controller", default="build/fmu/HexapodController.fmu")
    ap.add_argument("--json", type=Path, help="also write the results here")
    args = ap.parse_args(argv)
    variants = (profile_variants() if args.profiles else []) + [parse_variant(v) for v in args.variant]
    if not variants:
        ap.error("give --profiles or at least one --variant")
    prefixes = tuple(args.claims.split(",")) if args.claims else ("",)
    claims = [c for c in cl.CLAIMS if c.key.startswith(prefixes)]

    def log(s):
        print(s, file=sys.stderr, flush=True)

    fmus = {"plant": args.plant, "controller": args.controller}
    results = []
    for name, overrides in variants:
        log(f"{name}: {overrides}")
        verdicts, walk = judge(overrides, claims, args.replicates, args.workers, fmus, log)
        results.append((name, overrides, verdicts, walk))

    n_members = len(ens.SCHEMES) * args.replicates
    print(f"Ensemble of {n_members} members ({len(ens.SCHEMES)} coupling schemes x {args.replicates} replicates).\n")
    print("| variant | met | fragile | not met |")
    print("|---|---|---|---|")
    for name, _, verdicts, _ in results:
        counts = [sum(v.status == s for v in verdicts) for s in ("met", "fragile", "not met")]
        print(f"| {name} | " + " | ".join(map(str, counts)) + " |")
    keys = [c.key for c in claims]
    status = {name: {v.claim.key: v for v in verdicts} for name, _, verdicts, _ in results}
    differ = [k for k in keys if len({status[n][k].status for n in status if k in status[n]}) > 1]
    if differ:
        print("\nClaims whose verdict differs between the variants (verdict, holds in, median value):\n")
        print("| claim | " + " | ".join(n for n, *_ in results) + " |")
        print("|---|" + "---|" * len(results))
        for k in differ:
            cells = []
            for n, *_ in results:
                v = status[n].get(k)
                cells.append(f"{v.status} {v.n_met}/{v.n}, {v.spread.median:.3g}" if v else "-")
            print(f"| {k} | " + " | ".join(cells) + " |")
    print("\nThe walk's conditions (median over the members):\n")
    header = [f"{run}: {label}" for run in WALK_RUNS for _, label, _ in WALK_KEYS]
    print("| variant | " + " | ".join(header) + " |")
    print("|---|" + "---|" * len(header))
    for name, _, _, walk in results:
        cells = [
            f"{walk[run][k] * scale:.3g}" if walk.get(run) else "-" for run in WALK_RUNS for k, _, scale in WALK_KEYS
        ]
        print(f"| {name} | " + " | ".join(cells) + " |")
    if args.json:
        args.json.write_text(
            json.dumps(
                [
                    {
                        "variant": name,
                        "overrides": overrides,
                        "members": n_members,
                        "claims": {
                            v.claim.key: {
                                "status": v.status,
                                "n_met": v.n_met,
                                "n": v.n,
                                "median": v.spread.median,
                                "p05": v.spread.p05,
                                "p95": v.spread.p95,
                            }
                            for v in verdicts
                        },
                        "walk": walk,
                    }
                    for name, overrides, verdicts, walk in results
                ],
                indent=1,
                default=str,
            )
            + "\n"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
