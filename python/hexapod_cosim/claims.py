"""The paper's claims on its Sec. 5 simulations, as checks on our co-simulation results.

Each :class:`Claim` quotes the sentence of the paper it comes from, states the criterion we read
into it (the paper gives numbers only for the posture of Case B; every other threshold is ours and
says so), names the runs it needs, and measures them. ``tests/test_paper_claims.py`` asserts the
same criteria; the report (``python -m hexapod_cosim report``) tabulates them in ``metrics.md``.

Runs are named like the scenarios: ``even_a``, ``even_b``, ``even_c`` (Sec. 5.1, Cases A, B, C)
and ``bump_6dof``, ``bump_posture`` (Sec. 5.2). Errors are measured - reference after the first
support switch (t >= 5 s, :data:`hexapod_cosim.metrics.SETTLE_TIME`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from contextvars import ContextVar
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import metrics as m

#: Sec. 5.1: "the body height amplitude remains within ±0.01 m" (m)
HEIGHT_BOUND = 0.01
#: Sec. 5.1: "the pitch and roll angles are within ±0.02 rad" (rad)
ANGLE_BOUND = 0.02
#: ours, for "the body control values follow the reference signals": |x|, |y| error (m)
POSITION_BOUND = 0.02
#: ours, for the same sentence: |yaw| error (rad)
YAW_BOUND = 0.02
#: ours, for "the body turns rightward": the mean yaw over the last cycle below minus this
#: (rad; a quarter of YAW_BOUND, more than Cases A and B ever hold on average)
TURN = 0.005
#: ours, for "the y-position error increases significantly": mean |e_y| over the last cycle
#: above this x over the first cycle after the support switch
Y_GROWTH = 1.5
#: ours, for "the tracking performance of the y-position is especially improved":
#: RMS y error of Case B < this x Case C's
Y_IMPROVEMENT = 0.5
#: ours, for "the same trajectory tracking performance": RMS error of Case A <= this x Case B's
SAME_FACTOR = 2.0
#: ours: RMS errors below these (m for positions, rad for angles) count as equally good
SAME_FLOOR = {"m": 0.0005, "rad": 0.0005}
#: ours, for "almost the same" on the bump: the two RMS errors within this factor of each other,
ALIKE_FACTOR = 2.0
#: or closer than this (m for height, rad for angles)
ALIKE_FLOOR = {"m": 0.001, "rad": 0.001}

#: Sec. 2: "the maximum slip velocity in the x and y directions is 0.002 m/s" (m/s)
SLIP_SPEED = 0.002
#: Sec. 2: "approximately 0.01 m of slippage occurs in the 5-s support phase" (m); ours: the
#: median phase within a factor SLIP_FACTOR of it
SLIP_PER_PHASE = 0.01
SLIP_FACTOR = 2.0
#: ours, for "land firmly … switching length … to stabilize the posture": six soles loaded for
#: more than this fraction of a switching interval, on average
SIX_LOADED = 0.5
#: ours, for "when the position of the CoG of the body is the same as that of the bump": the
#: height reference steps within this time (s) of the measured CoG crossing the edge (5 mm of
#: travel at 1 cm/s, below which the CoG's sway makes "the same position" ambiguous)
SWITCH_LAG = 0.5

#: ours, for "Body posture oscillations become large in comparison with Case C": Case B's RMS
#: error more than this times Case C's (10 %: more than the ensemble's spread of these RMS values)
OSCILLATION_FACTOR = 1.1
#: Sec. 5.1: "the movement range of the rotating link in Legs II, IV, and VI became 84.7% that
#: of Legs I, III, and V" (Case A); ours: within this many percentage points
RANGE_RATIO = 0.847
RANGE_TOLERANCE = 0.05
#: ours, for "the errors … can be seen to increase" (Case C, x and yaw): last cycle over the
#: first cycle after the switch above this
GROWTH = 1.0
#: ours, for the bump: a deviation "increases" when its max over the bump and after is more than
#: this times its max before the bump
BUMP_GROWTH = 1.5

#: ours, for Fig. 18's "decline to nearly zero": the posture FB current after the switch, averaged,
#: below this fraction of its peak at the switch (an order of magnitude; the median over the switches)
NEARLY_ZERO = 0.1
#: ours, for Fig. 16's "delayed" / "advanced": Case A's rotating angle follows Case B's by more than
#: this (s), later or earlier: one control period, the resolution of the sampled curves
DELAY_FLOOR = 0.01
#: ours, for "reduced" (Case C's posture by the posture control, Case B's x error by the shank
#: correction): the control run's RMS error more than this times the case's (10 %, as
#: OSCILLATION_FACTOR: more than the ensemble's spread of these RMS values)
REDUCTION_FACTOR = 1.1
#: ours, for "generates inputs to eliminate this disturbance": the posture FB current's least-squares
#: slope on Eq. (19)'s interference current at most this (-1 cancels it exactly; -0.5 removes half)
CANCELLED = -0.5

RUN_LABELS = {
    "even_a": "Case A",
    "even_b": "Case B",
    "even_c": "Case C",
    "even_c_equal": "posture only, nominal gains",
    "even_c_loaded": "Case C, loaded rotating links",
    "even_c_equal_loaded": "posture only, nominal gains, loaded rotating links",
    "even_pd_c": "PD only, Case C's gains",
    "even_b_no_kc3": "Case B without the shank correction",
    "bump_6dof": "bump, 6-DoF",
    "bump_posture": "bump, posture only",
}

QUOTE_B_POSTURE = (
    "However, even though the body posture in terms of height, and pitch and roll angles "
    "oscillates, the body height amplitude remains within ±0.01 m, and the pitch and roll angles "
    "are within ±0.02 rad."
)
QUOTE_B_FOLLOWS = (
    "Next, we will consider Case B, in which it can be seen that the body control values follow "
    "the reference signals due to the influence of the posture and walking directional controls."
)
QUOTE_C_POSTURE = (
    "In Fig. 14, where the body height and the pitch and roll angles are controlled by the posture "
    "control, posture variation is reduced."
)
QUOTE_C_TURNS = (
    "However, the body turns rightward because the tracking performance of the rotating links in "
    "the three right legs of the robot declines in comparison with that of the three left legs."
)
QUOTE_C_Y_GROWS = (
    "Furthermore, the y-position error increases significantly because of the error of the "
    "position to land the swing leg and due to support leg slippage."
)
QUOTE_B_Y_IMPROVED = "Note that the tracking performance of the y-position is especially improved."
QUOTE_A_SAME = (
    "Finally, we will consider Case A, where it can be seen that the 6-DoF control shows the same "
    "trajectory tracking performance as Case B."
)
QUOTE_BUMP_ALIKE = (
    "From these figures, it can be seen that results of the body height, and pitch and roll angles "
    "in the 6-DoF control are almost the same as the results for posture control alone."
)
QUOTE_BUMP_DEVIATION = (
    "Regarding the robot's CoG position and yaw angle, it can be seen that the deviation from the "
    "reference signal caused by the bump and slippage only increase in cases when posture control "
    "alone is used."
)
QUOTE_BUMP_6DOF_TRACKS = (
    "When 6-DoF control is utilized, the robot shows good trajectory tracking performance under "
    "walking directional control."
)


QUOTE_LAND_FIRMLY = (
    "An interval of 1 s, when the three support legs switch to the swinging phase after the three "
    "swinging legs land firmly on the ground, is set as the switching length of the support legs to "
    "stabilize the posture."
)
QUOTE_STATIC_STABILITY = (
    "From these figures, it can be seen that static stability is maintained because the body CoG "
    "projection to the walking surface is certain to remain within the polygon created by the support legs."
)
QUOTE_SLIP = (
    "In the simulation, the maximum slip velocity in the x and y directions is 0.002 m/s, and "
    "approximately 0.01 m of slippage occurs in the 5-s support phase."
)
QUOTE_HEIGHT_SWITCH = (
    "In this study, in order to verify the effectiveness of the control method, the reference value of "
    "the body height is automatically changed when the position of the CoG of the body is the same as "
    "that of the bump."
)


QUOTE_B_OSCILLATES = (
    "Body posture oscillations become large in comparison with Case C. This is because the FB control "
    "produced by the posture control generates the control input used to eliminate the disturbance input "
    "created by the walking directional control shown in Eq. (19)."
)
QUOTE_C_ERRORS_GROW = (
    "In addition, since the repair motion works solely on posture control, the errors of the body position "
    "and the yaw angle can be seen to increase."
)
QUOTE_A_RANGE = (
    "In this case, the movement range of the rotating link in Legs II, IV, and VI became 84.7% that of Legs "
    "I, III, and V."
)
QUOTE_FIG19 = (
    "In Fig. 19, the correction force acting on the shank of Leg III is larger than that on the shank of Leg "
    "IV, and the slippage of Leg III is larger than that of Leg IV due to this influence."
)
QUOTE_FIG17 = (
    "This is because the FB control inputs of the rotating links in Legs II, IV, and VI generate negative "
    "inputs when compared with Case B, and the FB control inputs in Legs I and V generate positive inputs, as "
    "shown in Fig. 17."
)
QUOTE_FIG18 = (
    "The FB control inputs produced by posture control shown in Fig. 18 are generated largely at the time of "
    "support leg switching. After the support leg switching process is allowed to continue for a while, the FB "
    "control inputs decline to nearly zero."
)
QUOTE_FIG16 = (
    "Therefore, it can be seen that the trajectory responses of rotating links in the support phase of Legs I and "
    "V are delayed, and the trajectory responses of Legs II and VI are advanced, as shown in Fig. 16."
)
QUOTE_CANCELS = (
    "The FB control input of the walking directional control interferes with the FB control input of the posture "
    "control, but the posture control detects the walking directional control input as a disturbance, and "
    "generates inputs to eliminate this disturbance."
)
QUOTE_SHANK_X = (
    "As a result, the robot follows the target trajectory, and the error in the x-direction is reduced by the FB "
    "control input of the shank link."
)


def fmt(value: float, unit: str) -> str:
    """A value with 3 significant digits and its unit."""
    return f"{value:.3g} {unit}"


@dataclass(frozen=True)
class Claim:
    """One checkable statement of the paper.

    Attributes:
        key: short identifier, e.g. ``"B.height"``.
        section: where in the paper (``"5.1"``, ``"5.2"``).
        quote: the sentence of the paper.
        criterion: what we check, with the threshold.
        runs: the runs it needs.
        measure: data by run name -> (measured value as text, met?, the value compared with
            the threshold: a max error, a mean yaw, a ratio).
    """

    key: str
    section: str
    quote: str
    criterion: str
    runs: tuple[str, ...]
    measure: Callable[[Mapping[str, np.ndarray]], tuple[str, bool, float]]


@dataclass(frozen=True)
class Verdict:
    claim: Claim
    measured: str
    status: str  # "met", "not met", or "not evaluated: ..."
    value: float | None = None


@dataclass(frozen=True)
class EnsembleVerdict:
    """A claim judged over an ensemble (:mod:`hexapod_cosim.ensemble`).

    Attributes:
        claim: the claim.
        n, n_met: members evaluated, members in which it holds.
        spread: median and 5-95 % range of the compared value.
        status: "met", "fragile", "not met" (:func:`hexapod_cosim.ensemble.status`).
        nominal: the verdict of the first member (Jacobi, unperturbed), for its text.
    """

    claim: Claim
    n: int
    n_met: int
    spread: Any
    status: str
    nominal: Verdict

    @property
    def fraction(self) -> float:
        return self.n_met / self.n if self.n else float("nan")


def _bound(run: str, dof: str, bound: float) -> Callable:
    def measure(data):
        s = m.dof_stats(data[run], dof)
        return f"max |e| = {fmt(s.max_abs, s.unit)}", s.max_abs <= bound, s.max_abs

    return measure


def _yaw_right(run: str) -> Callable:
    def measure(data):
        yaw = m.final_mean(data[run], "plant.body.yaw", span=m.CYCLE)
        return f"mean yaw over the last cycle = {fmt(yaw, 'rad')}", yaw < -TURN, yaw

    return measure


def _turns_further(run: str, control: str) -> Callable:
    def measure(data):
        yaw, base = (m.final_mean(data[r], "plant.body.yaw", span=m.CYCLE) for r in (run, control))
        return (
            f"mean yaw over the last cycle: {RUN_LABELS[run]} {fmt(yaw, 'rad')}, {RUN_LABELS[control]} "
            f"{fmt(base, 'rad')}",
            yaw - base < -TURN,
            yaw - base,
        )

    return measure


def _y_grows(run: str) -> Callable:
    def measure(data):
        d = data[run]
        end = float(d["time"][-1])
        first = m.mean_abs_error(d, "y", m.SETTLE_TIME, m.SETTLE_TIME + m.CYCLE)
        last = m.mean_abs_error(d, "y", end - m.CYCLE)
        return (
            f"mean |e_y| {fmt(first, 'm')} (5-15 s) -> {fmt(last, 'm')} (last cycle)",
            last > Y_GROWTH * first,
            last / first if first > 0 else float("inf"),
        )

    return measure


def _ratio_below(run: str, base: str, dof: str, factor: float) -> Callable:
    def measure(data):
        a, b = m.dof_stats(data[run], dof).rms, m.dof_stats(data[base], dof).rms
        ratio = a / b if b > 0 else float("inf")
        return (
            f"RMS {RUN_LABELS[run]} {fmt(a, m.DOF_UNITS[dof])}, {RUN_LABELS[base]} "
            f"{fmt(b, m.DOF_UNITS[dof])}: ratio {ratio:.2f}",
            a < factor * b,
            ratio,
        )

    return measure


def _same(run: str, base: str, dof: str) -> Callable:
    unit = m.DOF_UNITS[dof]

    def measure(data):
        a, b = m.dof_stats(data[run], dof).rms, m.dof_stats(data[base], dof).rms
        ratio = a / b if b > 0 else float("inf")
        return (
            f"RMS {RUN_LABELS[run]} {fmt(a, unit)}, {RUN_LABELS[base]} {fmt(b, unit)}: ratio {ratio:.2f}",
            a <= max(SAME_FACTOR * b, SAME_FLOOR[unit]),
            ratio,
        )

    return measure


def _alike(run: str, other: str, dof: str) -> Callable:
    unit = m.DOF_UNITS[dof]

    def measure(data):
        a, b = m.dof_stats(data[run], dof).rms, m.dof_stats(data[other], dof).rms
        lo, hi = min(a, b), max(a, b)
        ok = hi <= ALIKE_FACTOR * lo or hi - lo <= ALIKE_FLOOR[unit]
        return f"RMS 6-DoF {fmt(a, unit)}, posture only {fmt(b, unit)}", ok, hi / lo if lo > 0 else float("inf")

    return measure


def _larger(run: str, other: str, dof: str) -> Callable:
    unit = m.DOF_UNITS[dof]

    def measure(data):
        a, b = m.dof_stats(data[run], dof).max_abs, m.dof_stats(data[other], dof).max_abs
        return f"max |e| posture only {fmt(a, unit)}, 6-DoF {fmt(b, unit)}", a > b, a / b if b > 0 else float("inf")

    return measure


def _touchdown(run: str, force: float = m.LANDED_FORCE, event: str = "landing") -> Callable:
    """The latest of the swings' `event`s (the sole carrying `force`) against the switching interval."""

    def measure(data):
        d = m.touchdown_delays(data[run], force=force)
        late = float(d.max()) if d.size else float("nan")
        return (
            f"{d.size} swings: {event} {np.median(d):+.2f} s after the swing phase (median), latest {late:+.2f} s",
            bool(d.size) and late < m.SWITCH_INTERVAL,
            late,
        )

    return measure


def _six_loaded(run: str) -> Callable:
    def measure(data):
        f = m.six_feet_loaded_fraction(data[run])
        mean = float(f.mean()) if f.size else float("nan")
        return (
            f"{f.size} intervals: six soles loaded {mean:.0%} of the time (mean)",
            bool(f.size) and mean > SIX_LOADED,
            mean,
        )

    return measure


def _stable(run: str) -> Callable:
    def measure(data):
        margin = m.stability_margins(data[run])
        worst = float(margin.min())
        return (
            f"least margin {fmt(worst, 'm')}; outside the polygon {np.mean(margin < 0):.1%} of the time",
            worst >= 0.0,
            worst,
        )

    return measure


def _slip_speed(run: str) -> Callable:
    def measure(data):
        v = m.loaded_slip_speeds(data[run])
        peak = float(v.max())
        return (
            f"max {fmt(peak, 'm/s')}, 99th percentile {fmt(float(np.percentile(v, 99)), 'm/s')}",
            peak <= SLIP_SPEED,
            peak,
        )

    return measure


def _slip_per_phase(run: str) -> Callable:
    def measure(data):
        s = m.slip_per_support_phase(data[run])
        med = float(np.median(s))
        ok = SLIP_PER_PHASE / SLIP_FACTOR <= med <= SLIP_PER_PHASE * SLIP_FACTOR
        return f"{s.size} phases: median {fmt(med, 'm')}, max {fmt(float(s.max()), 'm')}", ok, med

    return measure


def _rms_larger(run: str, other: str, dof: str, factor: float) -> Callable:
    unit = m.DOF_UNITS[dof]

    def measure(data):
        a, b = m.dof_stats(data[run], dof).rms, m.dof_stats(data[other], dof).rms
        return (
            f"RMS {RUN_LABELS[run]} {fmt(a, unit)}, {RUN_LABELS[other]} {fmt(b, unit)}",
            a > factor * b,
            a / b if b > 0 else float("inf"),
        )

    return measure


def _grows(run: str, dof: str, factor: float) -> Callable:
    unit = m.DOF_UNITS[dof]

    def measure(data):
        d = data[run]
        end = float(d["time"][-1])
        first = m.mean_abs_error(d, dof, m.SETTLE_TIME, m.SETTLE_TIME + m.CYCLE)
        last = m.mean_abs_error(d, dof, end - m.CYCLE)
        ratio = last / first if first > 0 else float("inf")
        return f"mean |e| {fmt(first, unit)} (5-15 s) -> {fmt(last, unit)} (last cycle)", ratio > factor, ratio

    return measure


def _range_ratio(run: str) -> Callable:
    def measure(data):
        ratio = m.rotating_range_ratio(data[run])
        return f"right / left range {ratio:.1%}", abs(ratio - RANGE_RATIO) <= RANGE_TOLERANCE, ratio

    return measure


def _shank_force(run: str) -> Callable:
    def measure(data):
        f3, f4 = (m.support_rms(data[run], f"controller.leg[{leg}].fb_force_xy", leg) for leg in (3, 4))
        return (
            f"RMS over the support phases: leg III {fmt(f3, 'N')}, leg IV {fmt(f4, 'N')}",
            f3 > f4,
            f3 / f4 if f4 else float("inf"),
        )

    return measure


def _fb_torque_sign(run: str, base: str, leg: int, sign: float) -> Callable:
    def measure(data):
        diff = m.support_mean(data[run], f"controller.leg[{leg}].rotating.fb_torque", leg) - m.support_mean(
            data[base], f"controller.leg[{leg}].rotating.fb_torque", leg
        )
        return f"mean tau_{leg}1 in support, Case A - Case B = {fmt(diff, 'N m')}", sign * diff > 0, diff

    return measure


def _fb_decays(run: str) -> Callable:
    def measure(data):
        r = m.fb_current_decay(data[run])
        med = float(np.median(r))
        return (
            f"{r.size} switches: mean |i_ai2| 2-4 s after the switch / its peak at the switch = {med:.2f} (median), "
            f"{float(r.max()):.2f} (largest)",
            med < NEARLY_ZERO,
            med,
        )

    return measure


def _delay(run: str, base: str, leg: int, sign: float) -> Callable:
    def measure(data):
        d = m.support_delay(data[run], data[base], leg)
        return (
            f"leg {leg}'s rotating angle in support, Case A against Case B: {d * 1e3:+.1f} ms (+: delayed)",
            sign * d > DELAY_FLOOR,
            d,
        )

    return measure


def _cancels(run: str) -> Callable:
    def measure(data):
        slope, r = m.interference_rejection(data[run], _controller_parameter(run, "posture.Kt"))
        return (
            f"slope of i_ai2 on the interference current {slope:+.2f}, correlation {r:+.2f}",
            slope <= CANCELLED,
            slope,
        )

    return measure


def _controller_parameter(run: str, name: str) -> float:
    """A controller parameter of the run: the run's own value when :func:`evaluate` was given
    the run's parameters (a run measured in a worker, which has no scenario files), else the
    value in ``scenarios/RUN.toml``."""
    lookup = _PARAMETER.get()
    if lookup is not None:
        value = lookup(f"controller.{name}")
        if value is not None:
            return float(value)
    from .scenario import load_scenario

    return float(load_scenario(run).parameters["controller"][name])


def _bump_growth(run: str, dof: str, grows: bool) -> Callable:
    """max |error| from the bump's leading edge on over its max before the bump: above
    BUMP_GROWTH (``grows``) or not."""
    unit = m.DOF_UNITS[dof]

    def measure(data):
        before, over = m.bump_deviation(data[run], dof, *_bump_edges())
        g = over / before if before > 0 else (1.0 if over == 0 else float("inf"))
        text = f"max |e| before the bump {fmt(before, unit)}, from the bump on {fmt(over, unit)}: x{g:.2f}"
        return text, (g > BUMP_GROWTH) if grows else (g <= BUMP_GROWTH), g

    return measure


#: the bump's (start_y, length) (m) that :func:`evaluate` was given, else None: the bump of
#: ``scenarios/bump_6dof.toml``
_EDGES: ContextVar[tuple[float, float] | None] = ContextVar("bump_edges", default=None)

#: the parameter lookup of the run that :func:`evaluate` was given ("role.name" -> its value in
#: the run, None when unknown), else None
_PARAMETER: ContextVar[Callable[[str], Any] | None] = ContextVar("run_parameter", default=None)


def _bump_edges() -> tuple[float, float]:
    given = _EDGES.get()
    if given is not None:
        return given
    from .scenario import load_scenario

    p = load_scenario("bump_6dof").parameters["plant"]
    return float(p["terrain.bump.start_y"]), float(p["terrain.bump.length"])


def _height_switch(run: str) -> Callable:
    def measure(data):
        lags = m.height_switch_lags(data[run], *_bump_edges())
        worst = max((abs(x) for x in lags), default=float("nan"))
        text = ", ".join(f"{k} {x:+.2f} s" for k, x in zip(("up", "down"), lags))
        return (
            f"reference step after the CoG crossed the edge: {text}",
            bool(np.isfinite(worst)) and worst <= SWITCH_LAG,
            worst,
        )

    return measure


def _claims() -> list[Claim]:
    claims: list[Claim] = []
    posture = (("height", HEIGHT_BOUND), ("pitch", ANGLE_BOUND), ("roll", ANGLE_BOUND))
    position = (("x", POSITION_BOUND), ("y", POSITION_BOUND), ("yaw", YAW_BOUND))
    # (claim id prefix, quote, run, the bounded DoFs, note after the threshold)
    bounded = (
        ("B", QUOTE_B_POSTURE, "even_b", posture, ""),
        ("B.follows", QUOTE_B_FOLLOWS, "even_b", position, " (our threshold)"),
        ("C", QUOTE_C_POSTURE, "even_c", posture, " (Case B's bound)"),
    )
    for prefix, quote, run, dofs, note in bounded:
        case = run[-1].upper()
        for dof, bound in dofs:
            claims.append(
                Claim(
                    f"{prefix}.{dof}",
                    "5.1",
                    quote,
                    f"Case {case}, t >= 5 s: max |{dof} - reference| <= {bound:g} {m.DOF_UNITS[dof]}{note}",
                    (run,),
                    _bound(run, dof, bound),
                )
            )
    claims.append(
        Claim(
            "C.turns_right",
            "5.1",
            QUOTE_C_TURNS,
            f"Case C: mean yaw over the last cycle < -{TURN:g} rad (our threshold; yaw is positive counter-clockwise)",
            ("even_c",),
            _yaw_right("even_c"),
        )
    )
    claims.append(
        Claim(
            "C.turn_from_gains",
            "5.1",
            QUOTE_C_TURNS,
            f"Case C's mean yaw over the last cycle < the control run's (posture only, nominal gains) "
            f"- {TURN:g} rad: the halved gains of the right legs cause the turn (our threshold)",
            ("even_c", "even_c_equal"),
            _turns_further("even_c", "even_c_equal"),
        )
    )
    claims.append(
        Claim(
            "C.turn_from_gains.loaded",
            "5.1",
            QUOTE_C_TURNS,
            f"The same on a plant whose load slows the rotating links (actuator.rotating_load, "
            f"actuator.Kt = 1 N m/A; not the default plant): Case C's mean yaw over the last cycle < "
            f"its control run's - {TURN:g} rad",
            ("even_c_loaded", "even_c_equal_loaded"),
            _turns_further("even_c_loaded", "even_c_equal_loaded"),
        )
    )
    claims.append(
        Claim(
            "C.y_grows",
            "5.1",
            QUOTE_C_Y_GROWS,
            f"Case C: mean |y error| over the last cycle > {Y_GROWTH:g} x over the first cycle after the switch (5-15 s; our factor)",
            ("even_c",),
            _y_grows("even_c"),
        )
    )
    claims.append(
        Claim(
            "B.y_improved",
            "5.1",
            QUOTE_B_Y_IMPROVED,
            f"RMS y error, t >= 5 s: Case B < {Y_IMPROVEMENT:g} x Case C (our factor)",
            ("even_b", "even_c"),
            _ratio_below("even_b", "even_c", "y", Y_IMPROVEMENT),
        )
    )
    for run in ("even_b", "bump_6dof", "bump_posture"):
        section = "5.1" if run.startswith("even") else "5.2"
        claims.append(
            Claim(
                f"gait.touches_down.{run}",
                section,
                QUOTE_LAND_FIRMLY,
                f"{RUN_LABELS[run]}, swings ending at t >= 5 s: every sole first carries > {m.TOUCH_FORCE:g} N (ours: "
                f"the first contact) less than {m.SWITCH_INTERVAL:g} s after its swing phase ends (the paper's "
                "switching interval)",
                (run,),
                _touchdown(run, m.TOUCH_FORCE, "first contact"),
            )
        )
        claims.append(
            Claim(
                f"gait.lands_firmly.{run}",
                section,
                QUOTE_LAND_FIRMLY,
                f"{RUN_LABELS[run]}, swings ending at t >= 5 s: every sole carries >= {m.LANDED_FORCE:g} N (our "
                f"'firmly': the touchdown force) less than {m.SWITCH_INTERVAL:g} s after its swing phase ends (the "
                "paper's switching interval)",
                (run,),
                _touchdown(run),
            )
        )
        claims.append(
            Claim(
                f"gait.six_loaded.{run}",
                section,
                QUOTE_LAND_FIRMLY,
                f"{RUN_LABELS[run]}: all six soles carry >= {m.LANDED_FORCE:g} N for more than {SIX_LOADED:.0%} of the "
                "switching intervals, on average (ours: the interval is a six-leg stance)",
                (run,),
                _six_loaded(run),
            )
        )
        claims.append(
            Claim(
                f"gait.static_stability.{run}",
                section,
                QUOTE_STATIC_STABILITY,
                f"{RUN_LABELS[run]}, t >= 5 s: the body CoG's ground projection never leaves the convex polygon of the "
                f"soles carrying >= {m.LOADED_FORCE:.3g} N (1 % of the weight; the paper: 'certain to remain within')",
                (run,),
                _stable(run),
            )
        )
    claims.append(
        Claim(
            "slip.speed",
            "2",
            QUOTE_SLIP,
            f"Case B, t >= 5 s: slip speed of the soles carrying >= {m.LOADED_FORCE:.3g} N <= {SLIP_SPEED:g} m/s "
            "(the paper's maximum)",
            ("even_b",),
            _slip_speed("even_b"),
        )
    )
    claims.append(
        Claim(
            "slip.per_phase",
            "2",
            QUOTE_SLIP,
            f"Case B: the median support phase (from the contact, >= 2 s) slips within a factor {SLIP_FACTOR:g} of "
            f"{SLIP_PER_PHASE:g} m (ours: 'approximately')",
            ("even_b",),
            _slip_per_phase("even_b"),
        )
    )
    for run in ("bump_6dof", "bump_posture"):
        claims.append(
            Claim(
                f"bump.height_switch.{run}",
                "5.2",
                QUOTE_HEIGHT_SWITCH,
                f"{RUN_LABELS[run]}: each 0.04 m step of the height reference comes within {SWITCH_LAG:g} s of the "
                "measured CoG crossing the bump's edge (ours)",
                (run,),
                _height_switch(run),
            )
        )
    for dof in ("height", "pitch", "roll"):
        claims.append(
            Claim(
                f"B.oscillates_more.{dof}",
                "5.1",
                QUOTE_B_OSCILLATES,
                f"RMS {dof} error, t >= 5 s: Case B > {OSCILLATION_FACTOR:g} x Case C (our factor)",
                ("even_b", "even_c"),
                _rms_larger("even_b", "even_c", dof, OSCILLATION_FACTOR),
            )
        )
    for dof in ("x", "yaw"):
        claims.append(
            Claim(
                f"C.{dof}_grows",
                "5.1",
                QUOTE_C_ERRORS_GROW,
                f"Case C: mean |{dof} error| over the last cycle > {GROWTH:g} x over the first cycle after the switch "
                "(5-15 s; ours: any growth)",
                ("even_c",),
                _grows("even_c", dof, GROWTH),
            )
        )
    claims.append(
        Claim(
            "A.range",
            "5.1",
            QUOTE_A_RANGE,
            f"Case A, t >= 5 s: the mean range of the rotating angles of legs II, IV, VI over that of legs I, III, V "
            f"within {RANGE_TOLERANCE:.0%} of {RANGE_RATIO:.1%} (ours: the tolerance)",
            ("even_a",),
            _range_ratio("even_a"),
        )
    )
    claims.append(
        Claim(
            "B.fig19",
            "5.1",
            QUOTE_FIG19,
            "Case B: RMS of F_ixy over the support phases (t >= 5 s), leg III > leg IV",
            ("even_b",),
            _shank_force("even_b"),
        )
    )
    for leg, sign in ((2, -1.0), (4, -1.0), (6, -1.0), (1, 1.0), (5, 1.0)):
        claims.append(
            Claim(
                f"A.fig17.leg{leg}",
                "5.1",
                QUOTE_FIG17,
                f"mean tau_{leg}1 over leg {leg}'s support phases (t >= 5 s): Case A {'<' if sign < 0 else '>'} Case B",
                ("even_a", "even_b"),
                _fb_torque_sign("even_a", "even_b", leg, sign),
            )
        )
    for leg, sign in ((1, 1.0), (5, 1.0), (2, -1.0), (6, -1.0)):
        claims.append(
            Claim(
                f"A.fig16.leg{leg}",
                "5.1",
                QUOTE_FIG16,
                f"leg {leg}'s rotating angle over its support phases (t >= 5 s): Case A follows Case B "
                f"{'later' if sign > 0 else 'earlier'} by more than {DELAY_FLOOR * 1e3:g} ms (the least-squares shift; "
                "ours: one control period)",
                ("even_a", "even_b"),
                _delay("even_a", "even_b", leg, sign),
            )
        )
    for run in ("even_c", "even_b"):
        claims.append(
            Claim(
                f"{run[-1].upper()}.fig18",
                "5.1",
                QUOTE_FIG18,
                f"{RUN_LABELS[run]}: the posture FB current i_ai2 (largest |i| of the legs) averaged 2 s to 4 s after "
                f"each support switch < {NEARLY_ZERO:g} x its peak from 1 s before to 1 s after the switch (median "
                "over the switches; ours: 'nearly zero' an order of magnitude below)",
                (run,),
                _fb_decays(run),
            )
        )
    claims.append(
        Claim(
            "B.cancels_interference",
            "5.1",
            QUOTE_CANCELS,
            "Case B, support legs, 2 s to 4 s after each support switch (t >= 5 s; away from Fig. 18's switching "
            "transients): the least-squares slope of the posture FB current i_ai2 on the interference current "
            f"-s J_11 F_ixy / K_t of Eq. (19) <= {CANCELLED:g} (ours: at least half of it cancelled; -1 cancels it "
            "exactly)",
            ("even_b",),
            _cancels("even_b"),
        )
    )
    for dof in ("height", "pitch", "roll"):
        claims.append(
            Claim(
                f"C.posture_reduced.{dof}",
                "5.1",
                QUOTE_C_POSTURE,
                f"RMS {dof} error, t >= 5 s: PD only with Case C's gains > {REDUCTION_FACTOR:g} x Case C (our "
                "factor for 'reduced' by the posture control)",
                ("even_pd_c", "even_c"),
                _rms_larger("even_pd_c", "even_c", dof, REDUCTION_FACTOR),
            )
        )
    claims.append(
        Claim(
            "B.shank_reduces_x",
            "5.1",
            QUOTE_SHANK_X,
            f"RMS x error, t >= 5 s: Case B without the shank correction (K_c3 = 0) > {REDUCTION_FACTOR:g} x Case B "
            "(our factor for 'reduced')",
            ("even_b_no_kc3", "even_b"),
            _rms_larger("even_b_no_kc3", "even_b", "x", REDUCTION_FACTOR),
        )
    )
    for dof in m.DOF_NAMES:
        unit = m.DOF_UNITS[dof]
        claims.append(
            Claim(
                f"A.same.{dof}",
                "5.1",
                QUOTE_A_SAME,
                f"RMS {dof} error, t >= 5 s: Case A <= {SAME_FACTOR:g} x Case B, or <= "
                f"{SAME_FLOOR[unit]:g} {unit} (our factor and floor)",
                ("even_a", "even_b"),
                _same("even_a", "even_b", dof),
            )
        )
    for dof in ("height", "pitch", "roll"):
        unit = m.DOF_UNITS[dof]
        claims.append(
            Claim(
                f"bump.alike.{dof}",
                "5.2",
                QUOTE_BUMP_ALIKE,
                f"RMS {dof} error, t >= 5 s: 6-DoF and posture only within a factor {ALIKE_FACTOR:g} "
                f"of each other, or within {ALIKE_FLOOR[unit]:g} {unit} (our factor and floor)",
                ("bump_6dof", "bump_posture"),
                _alike("bump_6dof", "bump_posture", dof),
            )
        )
    for dof in ("x", "y", "yaw"):
        claims.append(
            Claim(
                f"bump.deviation.{dof}",
                "5.2",
                QUOTE_BUMP_DEVIATION,
                f"max |{dof} error|, t >= 5 s: posture only > 6-DoF",
                ("bump_6dof", "bump_posture"),
                _larger("bump_posture", "bump_6dof", dof),
            )
        )
    for dof in ("x", "y", "yaw"):
        for run, grows in (("bump_posture", True), ("bump_6dof", False)):
            claims.append(
                Claim(
                    f"bump.{'grows' if grows else 'steady'}.{run}.{dof}",
                    "5.2",
                    QUOTE_BUMP_DEVIATION,
                    f"{RUN_LABELS[run]}: max |{dof} error| from the bump's leading edge on "
                    f"{'>' if grows else '<='} {BUMP_GROWTH:g} x its max before the bump (t >= 5 s; ours)",
                    (run,),
                    _bump_growth(run, dof, grows),
                )
            )
    for dof, bound in (("x", POSITION_BOUND), ("y", POSITION_BOUND), ("yaw", YAW_BOUND)):
        unit = m.DOF_UNITS[dof]
        claims.append(
            Claim(
                f"bump.6dof_tracks.{dof}",
                "5.2",
                QUOTE_BUMP_6DOF_TRACKS,
                f"bump, 6-DoF, t >= 5 s: max |{dof} - reference| <= {bound:g} {unit} (Case B's threshold)",
                ("bump_6dof",),
                _bound("bump_6dof", dof, bound),
            )
        )
    return claims


#: Every claim, in the order of the paper.
CLAIMS: tuple[Claim, ...] = tuple(_claims())


def evaluate(
    data: Mapping[str, np.ndarray],
    missing: Mapping[str, str] | None = None,
    bump_edges: tuple[float, float] | None = None,
    known: Mapping[str, Verdict] | None = None,
    parameter: Callable[[str], Any] | None = None,
) -> list[Verdict]:
    """Measure every claim on ``data`` (run name -> result table). A claim whose runs are not all
    in ``data`` is "not evaluated", with the reason from ``missing`` (run name -> why).

    ``bump_edges``: the bump's leading edge and length (m) that the bump claims measure against;
    default: the bump of ``scenarios/bump_6dof.toml`` (a sweep passes each run's own).
    ``known``: claim key -> the verdict already measured on these runs (the rows of the runner,
    :func:`hexapod_cosim.results.known_verdicts`), taken instead of measuring again.
    ``parameter``: "role.name" -> the value the (one) run had, for claims that need one of its
    parameters (default: read from the scenario file)."""
    token = _EDGES.set(None if bump_edges is None else (float(bump_edges[0]), float(bump_edges[1])))
    ptoken = _PARAMETER.set(parameter)
    try:
        return _evaluate(data, missing or {}, known or {})
    finally:
        _PARAMETER.reset(ptoken)
        _EDGES.reset(token)


def _evaluate(
    data: Mapping[str, np.ndarray], missing: Mapping[str, str], known: Mapping[str, Verdict]
) -> list[Verdict]:
    verdicts = []
    for claim in CLAIMS:
        absent = [r for r in claim.runs if r not in data]
        if absent:
            why = "; ".join(f"{RUN_LABELS[r]} {missing.get(r, 'not run')}" for r in absent)
            verdicts.append(Verdict(claim, "-", f"not evaluated: {why}"))
            continue
        if claim.key in known:
            verdicts.append(known[claim.key])
            continue
        try:
            measured, ok, value = claim.measure(data)
        except (KeyError, ValueError) as exc:  # a missing column, an empty window
            verdicts.append(Verdict(claim, "-", f"not evaluated: {exc}"))
            continue
        verdicts.append(Verdict(claim, measured, "met" if ok else "not met", float(value)))
    return verdicts


def evaluate_ensemble(
    members: Sequence[Mapping[str, np.ndarray]],
    missing: Mapping[str, str] | None = None,
    known: Sequence[Mapping[str, Verdict]] | None = None,
) -> list[EnsembleVerdict]:
    """Every claim over an ensemble: ``members`` is one run name -> data mapping per member (the
    first is the nominal one; ``missing`` says why its absent runs are absent). A member whose
    runs are missing does not count for the claim. ``known``: per member, the verdicts already
    measured (see :func:`evaluate`)."""
    from .ensemble import Spread, status

    known = list(known) if known is not None else [{} for _ in members]
    if len(known) != len(members):
        raise ValueError(f"{len(members)} members but known verdicts for {len(known)}")
    per_member = [evaluate(d, missing if k == 0 else None, known=kn) for k, (d, kn) in enumerate(zip(members, known))]
    out = []
    for k, claim in enumerate(CLAIMS):
        judged = [v[k] for v in per_member if v[k].status in ("met", "not met")]
        n_met = sum(v.status == "met" for v in judged)
        spread = Spread.of(v.value for v in judged)
        nominal = per_member[0][k] if per_member else Verdict(claim, "-", "not evaluated: no member")
        out.append(EnsembleVerdict(claim, len(judged), n_met, spread, status(n_met, len(judged)), nominal))
    return out
