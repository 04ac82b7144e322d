"""Ensembles: the same runs under every coupling scheme an importer may use, each with tiny
perturbations of the initial state.

The closed loop is chaotic at the millimetre level: a 1e-12 change of one input grows to about
1 mm and 3-4 mrad over 20 s, and FMI leaves the coupling order to the importer. One trajectory is
therefore no evidence for a statement about the controller; an ensemble is. A *member* is one
coupling scheme (:data:`SCHEMES`) and one replicate; replicate 0 is the unperturbed run, replicate
``r > 0`` starts with the initial yaw moved by :func:`perturbation` (``r`` nrad, alternating in
sign: +1, -1, +2, -2, ... nrad). The same member is used for every run of a set (Cases A, B, C,
...), so that claims comparing two runs compare them under the same conditions.

A claim's verdict over the ensemble (:func:`verdicts`): **met** when it holds in at least
:data:`MET_FRACTION` of the members, **fragile** from :data:`FRAGILE_FRACTION`, **not met**
below. Both fractions are ours (issue 9): 90 % tolerates one member in ten on the wrong side of
a threshold, 50 % says the claim holds as often as not.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

#: coupling schemes: name -> (master scheme, Gauss-Seidel order)
SCHEMES: dict[str, tuple[str, tuple[str, ...] | None]] = {
    "jacobi": ("jacobi", None),
    "gs-plant-first": ("gauss-seidel", ("plant", "controller")),
    "gs-controller-first": ("gauss-seidel", ("controller", "plant")),
}
#: the perturbed parameter and the size of one perturbation step
PERTURBED = "plant.initial.yaw"
PERTURBATION_STEP = 1e-9  # rad
#: ours: the fraction of members a claim must hold in to be met, and to be fragile
MET_FRACTION = 0.9
FRAGILE_FRACTION = 0.5
#: ensemble sizes: the tests (CI) and `report --all` (make report-all)
SMALL = 2
FULL = 8


def perturbation(replicate: int) -> float:
    """The initial-yaw offset of a replicate (rad): 0, +1, -1, +2, -2, ... nrad."""
    if replicate < 0:
        raise ValueError(f"a replicate is a number >= 0, got {replicate}")
    k = (replicate + 1) // 2
    return PERTURBATION_STEP * (k if replicate % 2 == 1 else -k)


@dataclass(frozen=True)
class Member:
    """One member of an ensemble: a coupling scheme and a replicate."""

    scheme: str
    replicate: int

    def __post_init__(self):
        if self.scheme not in SCHEMES:
            raise ValueError(f"unknown coupling scheme '{self.scheme}' (known: {', '.join(SCHEMES)})")

    @property
    def label(self) -> str:
        return f"{self.scheme}#{self.replicate}"

    @property
    def coupling(self) -> tuple[str, tuple[str, ...] | None]:
        return SCHEMES[self.scheme]

    @property
    def perturbation(self) -> float:
        """The initial-yaw offset of this member (rad)."""
        return perturbation(self.replicate)

    def labels(self) -> dict[str, Any]:
        """The member's columns in a results table (:mod:`hexapod_cosim.results`)."""
        return {"scheme": self.scheme, "replicate": self.replicate, "perturbation [rad]": self.perturbation}

    def overrides(self, base_yaw: float = 0.0) -> list[tuple[str, Any]]:
        """The parameter overrides of this member (none for replicate 0)."""
        if self.replicate == 0:
            return []
        return [(PERTURBED, base_yaw + perturbation(self.replicate))]


def members(replicates: int, schemes: Iterable[str] = SCHEMES) -> list[Member]:
    """Every scheme x replicates 0 .. replicates-1."""
    if replicates < 1:
        raise ValueError(f"an ensemble needs at least one replicate, got {replicates}")
    return [Member(s, r) for s in schemes for r in range(replicates)]


def job_name(run: str, member: Member) -> str:
    return f"{run}@{member.label}"


def base_yaw(scenario: str, overrides: Sequence[tuple[str, Any]] = ()) -> float:
    """The initial yaw (rad) that a scenario and ``overrides`` set (0, the plant's start value,
    when they set none): a member's perturbation is added to it."""
    from .scenario import load_scenario, scenario_parameters

    return float(scenario_parameters(load_scenario(scenario), overrides).get(PERTURBED, 0.0))


def jobs(runs: Sequence[str], ensemble: Sequence[Member], overrides: Sequence[tuple[str, Any]] = (), **job_args):
    """:class:`~hexapod_cosim.runner.Job` s for every run x member (longest runs first, as given),
    labelled with the run and the member (their columns in a results table).

    ``overrides`` apply to every job (like ``--set``); a member's perturbation is added to the
    initial yaw the scenario and ``overrides`` give.
    """
    from .runner import Job

    out = []
    for run in runs:
        base = base_yaw(run, list(overrides))
        for member in ensemble:
            scheme, order = member.coupling
            out.append(
                Job(
                    job_name(run, member),
                    run,
                    [*overrides, *member.overrides(base)],
                    scheme=scheme,
                    order=order,
                    labels={"run": run, "scenario": run, **member.labels()},
                    **job_args,
                )
            )
    return out


def by_member(
    outcomes: Mapping[str, Any], runs: Sequence[str], ensemble: Sequence[Member]
) -> dict[Member, dict[str, Any]]:
    """job name -> outcome, regrouped as member -> run -> outcome."""
    return {m: {r: outcomes[job_name(r, m)] for r in runs if job_name(r, m) in outcomes} for m in ensemble}


@dataclass(frozen=True)
class Spread:
    """The distribution of a value over an ensemble."""

    n: int
    median: float
    p05: float
    p95: float

    @classmethod
    def of(cls, values: Iterable[float]) -> Spread:
        v = np.asarray([x for x in values if x is not None and np.isfinite(x)], dtype=float)
        if v.size == 0:
            return cls(0, float("nan"), float("nan"), float("nan"))
        return cls(int(v.size), float(np.median(v)), float(np.percentile(v, 5)), float(np.percentile(v, 95)))

    def text(self, unit: str = "") -> str:
        if self.n == 0:
            return "-"
        u = f" {unit}" if unit else ""
        return f"{self.median:.3g}{u} [{self.p05:.3g}, {self.p95:.3g}]"


def range_gap(a: Sequence[float], b: Sequence[float]) -> float:
    """How far apart two ensembles' ranges [min, max] of a metric are: > 0 when they do not
    overlap, the distance between them; <= 0 when they do. The engines' cross-validation
    (tests/test_engines*.py) calls two ensembles apart when this exceeds the metric's tolerance."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(max(a.min(), b.min()) - min(a.max(), b.max()))


def status(n_met: int, n: int) -> str:
    """'met', 'fragile' or 'not met' from the number of members a claim holds in."""
    if n == 0:
        return "not evaluated"
    fraction = n_met / n
    if fraction >= MET_FRACTION:
        return "met"
    if fraction >= FRAGILE_FRACTION:
        return "fragile"
    return "not met"
