"""Tracking errors of the body's six degrees of freedom in a result table.

The error of a DoF is *measured - reference*: the plant's ``body.<dof>`` against the controller's
``ref.<dof>`` (``body.height`` is the ideal height sensor, referenced to the starting ground
level z = 0, see docs/decisions.md). Yaw errors are wrapped to (-pi, pi].

Statistics are taken over a window, by default t >= :data:`SETTLE_TIME` = 5 s: the first support
switch (tripod B swings for 4 s, then all six feet stand for 1 s) is over at 5 s, and the
paper's figures are read after it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

#: The six body DoFs in the order of Figs. 14 and 22: (name, unit, label)
DOFS = (
    ("x", "m", "CoG x (lateral)"),
    ("y", "m", "CoG y (travel direction)"),
    ("yaw", "rad", "yaw angle"),
    ("height", "m", "body height"),
    ("pitch", "rad", "pitch angle"),
    ("roll", "rad", "roll angle"),
)
DOF_NAMES = tuple(d[0] for d in DOFS)
DOF_UNITS = {d[0]: d[1] for d in DOFS}
#: s, statistics start here: after the first support switch
SETTLE_TIME = 5.0
#: s, the walking cycle T of the scenarios (gait.period)
CYCLE = 10.0


def measured(data: np.ndarray, dof: str) -> np.ndarray:
    """The plant's value of a DoF (m or rad)."""
    return np.asarray(data[f"plant.body.{dof}"], dtype=float)


def reference(data: np.ndarray, dof: str) -> np.ndarray:
    """The controller's reference of a DoF (m or rad)."""
    return np.asarray(data[f"controller.ref.{dof}"], dtype=float)


def error(data: np.ndarray, dof: str) -> np.ndarray:
    """measured - reference of a DoF (m or rad; yaw wrapped to (-pi, pi])."""
    e = measured(data, dof) - reference(data, dof)
    if dof == "yaw":
        e = np.angle(np.exp(1j * e))
    return e


def window(data: np.ndarray, t0: float = SETTLE_TIME, t1: float | None = None) -> np.ndarray:
    """Boolean mask of the rows with t0 <= t (< t1)."""
    t = np.asarray(data["time"], dtype=float)
    mask = t >= t0 - 1e-9
    if t1 is not None:
        mask &= t < t1 - 1e-9
    if not mask.any():
        raise ValueError(f"no samples in the window t >= {t0} s" + (f", t < {t1} s" if t1 is not None else ""))
    return mask


@dataclass(frozen=True)
class DofStats:
    """Error statistics of one DoF over a window (m or rad)."""

    dof: str
    max_abs: float
    rms: float
    mean: float
    final: float

    @property
    def unit(self) -> str:
        return DOF_UNITS[self.dof]


def dof_stats(data: np.ndarray, dof: str, t0: float = SETTLE_TIME, t1: float | None = None) -> DofStats:
    """max |e|, RMS e, mean e and the last e of a DoF over t0 <= t (< t1)."""
    e = error(data, dof)[window(data, t0, t1)]
    return DofStats(dof, float(np.max(np.abs(e))), float(np.sqrt(np.mean(e**2))), float(np.mean(e)), float(e[-1]))


def all_stats(data: np.ndarray, t0: float = SETTLE_TIME, t1: float | None = None) -> dict[str, DofStats]:
    """:func:`dof_stats` of every DoF of :data:`DOFS`."""
    return {dof: dof_stats(data, dof, t0, t1) for dof in DOF_NAMES}


def mean_abs_error(data: np.ndarray, dof: str, t0: float, t1: float | None = None) -> float:
    """Mean |e| of a DoF over t0 <= t (< t1)."""
    return float(np.mean(np.abs(error(data, dof)[window(data, t0, t1)])))


def final_mean(data: np.ndarray, column: str, span: float = 1.0) -> float:
    """Mean of a column over the last ``span`` seconds (smooths the gait's ripple)."""
    t = np.asarray(data["time"], dtype=float)
    return float(np.mean(np.asarray(data[column], dtype=float)[t >= t[-1] - span - 1e-9]))


def height_switch_lags(data: np.ndarray, start_y: float, length: float) -> list[float]:
    """Sec. 5.2's height reference "is automatically changed when the position of the CoG of the
    body is the same as that of the bump": for each step of ``controller.ref.height`` (up, then
    down), the time (s) from the measured CoG (``plant.body.y``) first crossing the bump's edge
    (start, then end) to the step; negative when the reference stepped first. A step that never
    came, or an edge the CoG never crossed, gives nan."""
    t = np.asarray(data["time"], dtype=float)
    y = np.asarray(data["plant.body.y"], dtype=float)
    ref = np.asarray(data["controller.ref.height"], dtype=float)
    steps = np.flatnonzero(np.abs(np.diff(ref)) > 0.02)  # the 0.04 m steps, not the ramps
    out = []
    for k, edge in enumerate((start_y, start_y + length)):
        crossed = np.flatnonzero(y >= edge)
        if k >= len(steps) or crossed.size == 0:
            out.append(float("nan"))
            continue
        out.append(float(t[steps[k] + 1] - t[crossed[0]]))
    return out


def over_interval(data: np.ndarray, start_y: float, length: float) -> tuple[float, float] | None:
    """First and last time (s) at which the CoG (``plant.body.y``) is over [start_y, start_y +
    length], or ``None`` if it never is."""
    y = np.asarray(data["plant.body.y"], dtype=float)
    inside = (y >= start_y) & (y <= start_y + length)
    if not inside.any():
        return None
    t = np.asarray(data["time"], dtype=float)[inside]
    return float(t[0]), float(t[-1])


# ------------------------------------------------------------------------------------------------
# The walk's conditions the paper states (Sec. 2, 3, 4.4), measured from the contact
# ------------------------------------------------------------------------------------------------

LEGS = 6
#: N, a sole "lands firmly" once it carries this much: the controller's touchdown force
#: (gait.touchdown_force, the force at which Sec. 5.2 stops a swing leg); ours
LANDED_FORCE = 20.0
#: N, a sole "carries load" above this (1 % of the robot's weight; ours, above the contact
#: model's numerical noise and below any force that matters for the balance)
LOADED_FORCE = 0.01 * 24.9 * 9.81
#: N, a sole "touches down" once it carries more than this (ours, issue 9: the first contact,
#: well above the contact model's numerical noise and far below any load that matters)
TOUCH_FORCE = 1.0
#: s, Sec. 4.4: "An interval of 1 s … is set as the switching length of the support legs"
SWITCH_INTERVAL = 1.0


def runs_of(flags: np.ndarray) -> list[tuple[int, int]]:
    """[start, end) index pairs of the runs of True in a boolean array."""
    f = np.concatenate(([False], np.asarray(flags, dtype=bool), [False]))
    edges = np.flatnonzero(np.diff(f.astype(np.int8)))
    return list(zip(edges[::2], edges[1::2]))


def touchdown_delays(data: np.ndarray, t0: float = SETTLE_TIME, force: float = LANDED_FORCE) -> np.ndarray:
    """For every swing (controller ``leg[i].swinging``) that ends at t >= t0: the time from the
    end of the swing phase to the first instant the sole carries ``force`` (s; negative when it
    landed before the phase ended, inf when it never did). Contact is looked for from the swing's
    second half on; a swing that ends less than two switching intervals before the run ends and
    has not landed yet is left out (its landing cannot be seen)."""
    t = np.asarray(data["time"], dtype=float)
    out = []
    for leg in range(1, LEGS + 1):
        swinging = np.asarray(data[f"controller.leg[{leg}].swinging"]) > 0.5
        f = np.asarray(data[f"plant.leg[{leg}].foot.force"], dtype=float)
        for i0, i1 in runs_of(swinging):
            if i1 >= len(t) or t[i1] < t0:
                continue
            half = i0 + (i1 - i0) // 2
            landed = np.flatnonzero(f[half:] >= force)
            if landed.size:
                out.append(t[half + landed[0]] - t[i1])
            elif t[-1] - t[i1] >= 2 * SWITCH_INTERVAL:
                out.append(np.inf)
    return np.asarray(out, dtype=float)


def loaded_feet_count(data: np.ndarray, t0: float = SETTLE_TIME, force: float = LOADED_FORCE) -> np.ndarray:
    """How many soles carry ``force`` at each sample t >= t0."""
    mask = window(data, t0)
    return sum(
        (np.asarray(data[f"plant.leg[{leg}].foot.force"], dtype=float)[mask] >= force).astype(int)
        for leg in range(1, LEGS + 1)
    )


def switching_intervals(data: np.ndarray, t0: float = SETTLE_TIME) -> list[tuple[int, int]]:
    """[start, end) index pairs of the support-switching intervals (no leg swinging) that start
    at t >= t0 and end before the run does."""
    t = np.asarray(data["time"], dtype=float)
    any_swing = np.zeros(len(t), dtype=bool)
    for leg in range(1, LEGS + 1):
        any_swing |= np.asarray(data[f"controller.leg[{leg}].swinging"]) > 0.5
    return [(i0, i1) for i0, i1 in runs_of(~any_swing) if t[i0] >= t0 and i1 < len(t)]


def six_feet_loaded_fraction(data: np.ndarray, t0: float = SETTLE_TIME, force: float = LANDED_FORCE) -> np.ndarray:
    """For every support-switching interval: the fraction of it during which all six soles carry
    ``force``."""
    forces = np.stack([np.asarray(data[f"plant.leg[{leg}].foot.force"], dtype=float) for leg in range(1, LEGS + 1)])
    all_six = (forces >= force).all(axis=0)
    return np.asarray([all_six[i0:i1].mean() for i0, i1 in switching_intervals(data, t0)], dtype=float)


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Convex hull of 2-D points, counter-clockwise (Andrew's monotone chain)."""
    pts = sorted(map(tuple, points))
    if len(pts) <= 2:
        return np.asarray(pts, dtype=float)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.asarray(lower[:-1] + upper[:-1], dtype=float)


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    s = 0.0 if not ab.any() else float(np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + s * ab)))


def support_margin(point: np.ndarray, feet: np.ndarray) -> float:
    """Signed distance (m) of ``point`` from the boundary of the convex hull of ``feet`` (2-D):
    positive inside, negative outside; a hull of fewer than three feet has no inside."""
    if len(feet) == 0:
        return -np.inf
    hull = convex_hull(feet)
    if len(hull) == 1:
        return -float(np.linalg.norm(point - hull[0]))
    edges = [(hull[k], hull[(k + 1) % len(hull)]) for k in range(len(hull))]
    dist = min(_segment_distance(point, a, b) for a, b in edges)
    if len(hull) < 3:
        return -dist
    inside = all((b[0] - a[0]) * (point[1] - a[1]) - (b[1] - a[1]) * (point[0] - a[0]) >= 0 for a, b in edges)
    return dist if inside else -dist


def stability_margins(data: np.ndarray, t0: float = SETTLE_TIME, force: float = LOADED_FORCE) -> np.ndarray:
    """Sec. 3's static stability at every sample t >= t0: the signed distance (m) of the body
    CoG's ground projection (``body.x``, ``body.y``) inside the polygon of the soles that carry
    ``force`` (positive inside)."""
    mask = window(data, t0)
    cog = np.stack([np.asarray(data["plant.body.x"])[mask], np.asarray(data["plant.body.y"])[mask]], axis=1)
    feet = np.stack(
        [
            np.stack([np.asarray(data[f"plant.leg[{leg}].foot.{a}"])[mask] for a in ("x", "y")], axis=1)
            for leg in range(1, LEGS + 1)
        ],
        axis=1,
    )
    loaded = np.stack(
        [np.asarray(data[f"plant.leg[{leg}].foot.force"])[mask] >= force for leg in range(1, LEGS + 1)], axis=1
    )
    return support_margins(cog, feet, loaded)


def support_margins(points: np.ndarray, feet: np.ndarray, loaded: np.ndarray) -> np.ndarray:
    """:func:`support_margin` of many samples at once: ``points`` (K, 2), ``feet`` (K, n, 2), ``loaded``
    (K, n) which feet count. A directed pair of feet (i, j) is an edge of the counter-clockwise hull
    when every other counted foot lies on its left (or on its line); the point is inside when it lies
    left of every edge, and its distance is the smallest to an edge segment (a hull with collinear
    feet has no inside)."""
    points, feet, loaded = np.asarray(points, float), np.asarray(feet, float), np.asarray(loaded, bool)
    k, n = loaded.shape

    def cross(a, b):
        return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]

    def segment_distance(a, b, p):
        ab, ap = b - a, p - a
        length2 = np.einsum("...i,...i", ab, ab)
        s = np.clip(
            np.divide(np.einsum("...i,...i", ap, ab), length2, out=np.zeros_like(length2), where=length2 > 0), 0, 1
        )
        return np.linalg.norm(ap - s[..., None] * ab, axis=-1)

    pairs = [(i, j) for i in range(n) for j in range(n) if i != j]
    count = loaded.sum(axis=1)
    edge_dist = np.full((k, len(pairs)), np.inf)
    any_dist = np.full((k, len(pairs) + n), np.inf)  # to every counted foot and pair: the hull of < 3
    inside = count >= 3
    area = np.zeros(k)
    scale = np.abs(feet).max() if feet.size else 1.0
    for q, (i, j) in enumerate(pairs):
        a, b = feet[:, i], feet[:, j]
        both = loaded[:, i] & loaded[:, j]
        side = cross((b - a)[:, None, :], feet - a[:, None, :])  # (k, n): > 0 left of i -> j
        others = loaded.copy()
        others[:, [i, j]] = False
        is_edge = both & np.all(~others | (side >= -1e-12 * scale**2), axis=1)
        dist = segment_distance(a, b, points)
        edge_dist[is_edge, q] = dist[is_edge]
        any_dist[both, q] = dist[both]
        inside &= ~is_edge | (cross(b - a, points - a) >= 0)
        area = np.maximum(area, np.where(both, np.abs(side).max(axis=1, where=others, initial=0.0), 0.0))
    for i in range(n):
        d = np.linalg.norm(points - feet[:, i], axis=1)
        any_dist[loaded[:, i], len(pairs) + i] = d[loaded[:, i]]
    polygon = (count >= 3) & (area > 1e-12 * scale**2)
    out = np.where(polygon, np.where(inside, 1.0, -1.0) * edge_dist.min(axis=1), -any_dist.min(axis=1))
    return np.where(count == 0, -np.inf, out)


def loaded_slip_speeds(data: np.ndarray, t0: float = SETTLE_TIME, force: float = LOADED_FORCE) -> np.ndarray:
    """Slip speeds (m/s) of the soles that carry ``force``, t >= t0, all legs pooled."""
    mask = window(data, t0)
    return np.concatenate(
        [
            np.asarray(data[f"plant.leg[{leg}].foot.slip_speed"], dtype=float)[mask][
                np.asarray(data[f"plant.leg[{leg}].foot.force"], dtype=float)[mask] >= force
            ]
            for leg in range(1, LEGS + 1)
        ]
    )


def slip_per_support_phase(
    data: np.ndarray, t0: float = SETTLE_TIME, force: float = LOADED_FORCE, min_duration: float = 2.0
) -> np.ndarray:
    """For every support phase taken from the contact (a sole carrying ``force`` for at least
    ``min_duration`` s, starting at t >= t0 and ended before the run ends): the distance (m) its
    sole slipped, the integral of its slip speed."""
    t = np.asarray(data["time"], dtype=float)
    out = []
    for leg in range(1, LEGS + 1):
        f = np.asarray(data[f"plant.leg[{leg}].foot.force"], dtype=float)
        v = np.asarray(data[f"plant.leg[{leg}].foot.slip_speed"], dtype=float)
        for i0, i1 in runs_of(f >= force):
            if t[i0] < t0 or i1 >= len(t) or t[i1 - 1] - t[i0] < min_duration:
                continue
            out.append(float(np.trapezoid(v[i0:i1], t[i0:i1])))
    return np.asarray(out, dtype=float)


def two_feet_time(data: np.ndarray, t0: float = SETTLE_TIME, share: float = 0.99) -> float:
    """Time (s, t >= t0) during which the two most loaded soles carry at least ``share`` of the soles'
    total normal force (the robot balances on a line)."""
    mask = window(data, t0)
    f = np.sort(
        np.stack([np.asarray(data[f"plant.leg[{leg}].foot.force"], dtype=float)[mask] for leg in range(1, LEGS + 1)]), 0
    )
    total = f.sum(axis=0)
    on_two = (f[-2:].sum(axis=0) >= share * total) & (total > 0)
    t = np.asarray(data["time"], dtype=float)[mask]
    return float(np.sum(np.diff(t, append=t[-1])[on_two]))


def walk_conditions(data: np.ndarray, t0: float = SETTLE_TIME) -> dict[str, float]:
    """The walk's conditions of Sec. 2, 3 and 4.4 measured from the contact, t >= t0 (s, m, m/s):
    touchdown (first contact > :data:`TOUCH_FORCE`) and firm landing (:data:`LANDED_FORCE`) after the
    swing phase ends, median and latest; the mean fraction of the switching intervals with six soles
    at :data:`LANDED_FORCE`; the shares of time with exactly three and with at most two soles at
    :data:`LOADED_FORCE`, and the time on two feet (:func:`two_feet_time`); the least static-stability
    margin and the share of time outside the polygon; the loaded soles' largest and 99th-percentile
    slip speed; the median and largest slip per support phase."""
    touch, firm = touchdown_delays(data, t0, TOUCH_FORCE), touchdown_delays(data, t0, LANDED_FORCE)
    loaded = loaded_feet_count(data, t0)
    margin = stability_margins(data, t0)
    slip, phases = loaded_slip_speeds(data, t0), slip_per_support_phase(data, t0)
    six = six_feet_loaded_fraction(data, t0)

    def stat(values, f):
        return float(f(values)) if len(values) else float("nan")

    return {
        "touch_median": stat(touch, np.median),
        "touch_latest": stat(touch, np.max),
        "firm_median": stat(firm, np.median),
        "firm_latest": stat(firm, np.max),
        "six_loaded": stat(six, np.mean),
        "three_loaded": float(np.mean(loaded == 3)),
        "two_or_fewer": float(np.mean(loaded <= 2)),
        "two_feet_time": two_feet_time(data, t0),
        "least_margin": float(margin.min()),
        "outside": float(np.mean(margin < 0)),
        "slip_max": stat(slip, np.max),
        "slip_p99": stat(slip, lambda v: np.percentile(v, 99)),
        "slip_phase_median": stat(phases, np.median),
        "slip_phase_max": stat(phases, np.max),
    }


# ------------------------------------------------------------------------------------------------
# Quantities of Figs. 16-19 and of the bump run
# ------------------------------------------------------------------------------------------------


def _support(data: np.ndarray, leg: int, t0: float) -> np.ndarray:
    return window(data, t0) & (np.asarray(data[f"controller.leg[{leg}].swinging"]) < 0.5)


def support_mean(data: np.ndarray, column: str, leg: int, t0: float = SETTLE_TIME) -> float:
    """Mean of ``column`` over leg ``leg``'s support phases (t >= t0)."""
    return float(np.mean(np.asarray(data[column], dtype=float)[_support(data, leg, t0)]))


def support_rms(data: np.ndarray, column: str, leg: int, t0: float = SETTLE_TIME) -> float:
    """RMS of ``column`` over leg ``leg``'s support phases (t >= t0)."""
    return float(np.sqrt(np.mean(np.asarray(data[column], dtype=float)[_support(data, leg, t0)] ** 2)))


def rotating_range_ratio(data: np.ndarray, t0: float = SETTLE_TIME) -> float:
    """Mean movement range (max - min, t >= t0) of the rotating angles of legs II, IV, VI over
    that of legs I, III, V (Sec. 5.1's 84.7 % for Case A)."""
    w = window(data, t0)
    span = {leg: float(np.ptp(np.asarray(data[f"plant.leg[{leg}].rotating.angle"])[w])) for leg in range(1, LEGS + 1)}
    return float(np.mean([span[k] for k in (2, 4, 6)]) / np.mean([span[k] for k in (1, 3, 5)]))


def bump_deviation(
    data: np.ndarray, dof: str, start_y: float, length: float, t0: float = SETTLE_TIME
) -> tuple[float, float]:
    """max |error| of ``dof`` from t0 until the measured CoG reaches the bump's leading edge, and
    from then on (m or rad)."""
    t = np.asarray(data["time"], dtype=float)
    y = np.asarray(data["plant.body.y"], dtype=float)
    reached = np.flatnonzero(y >= start_y)
    t_edge = t[reached[0]] if reached.size else t[-1]
    e = np.abs(error(data, dof))
    before = e[(t >= t0) & (t < t_edge)]
    after = e[t >= t_edge]
    return (float(before.max()) if before.size else float("nan"), float(after.max()) if after.size else float("nan"))


# ------------------------------------------------------------------------------------------------
# One run's summary: the numbers the report tabulates per run, as named values
# ------------------------------------------------------------------------------------------------

#: the statistics of :class:`DofStats` in a summary: (name in the summary, attribute)
SUMMARY_STATS = (("max_abs_error", "max_abs"), ("rms_error", "rms"), ("mean_error", "mean"), ("final_error", "final"))


def _peak(template: str) -> Callable[[np.ndarray], float | None]:
    def peak(data: np.ndarray) -> float | None:
        names = data.dtype.names
        cols = [template.format(i=i) for i in range(1, LEGS + 1) if template.format(i=i) in names]
        return max(float(np.abs(data[c]).max()) for c in cols) if cols else None

    return peak


#: the report's further quantities of one run: (name, label in metrics.md, unit, function of the
#: result table; None when the table lacks its columns)
EXTRAS: tuple[tuple[str, str, str, Callable[[np.ndarray], float | None]], ...] = (
    ("yaw.final_mean", "yaw at the end (mean of the last 1 s)", "rad", lambda d: final_mean(d, "plant.body.yaw")),
    ("y.advanced", "y advanced", "m", lambda d: float(d["plant.body.y"][-1] - d["plant.body.y"][0])),
    ("foot.max_slip_speed", "max foot slip speed", "m/s", _peak("plant.leg[{i}].foot.slip_speed")),
    ("foot.max_penetration", "max foot penetration", "m", _peak("plant.leg[{i}].foot.penetration")),
    ("rotating.max_abs_fb_torque", "max |τ_i1| (Fig. 17)", "N m", _peak("controller.leg[{i}].rotating.fb_torque")),
    ("thigh.max_abs_fb_current", "max |i_ai2| (Fig. 18)", "A", _peak("controller.leg[{i}].thigh.fb_current")),
    ("leg.max_abs_fb_force_xy", "max |F_ixy| (Fig. 19)", "N", _peak("controller.leg[{i}].fb_force_xy")),
)


def summary_names() -> list[tuple[str, str]]:
    """(name, unit) of every value of :func:`summary`, in its order."""
    names = [(f"{dof}.{name}", DOF_UNITS[dof]) for dof in DOF_NAMES for name, _ in SUMMARY_STATS]
    return names + [(name, unit) for name, _, unit, _ in EXTRAS]


def summary(data: np.ndarray, t0: float = SETTLE_TIME) -> dict[str, float | None]:
    """One run's numbers, by the names of :func:`summary_names`: the error statistics of every
    DoF over t >= ``t0`` (:func:`all_stats`) and the quantities of :data:`EXTRAS` (None where
    the table lacks their columns). Raises ValueError for a run that ends before ``t0``."""
    out: dict[str, float | None] = {}
    for dof, stats in all_stats(data, t0).items():
        for name, attr in SUMMARY_STATS:
            out[f"{dof}.{name}"] = float(getattr(stats, attr))
    for name, _, _, fn in EXTRAS:
        out[name] = fn(data)
    return out


# ------------------------------------------------------------------------------------------------
# Figs. 16 and 18 and Eq. (19)'s interference
# ------------------------------------------------------------------------------------------------

#: m, Table 1's l_2, l_3, l_4 and our l_is (blank in Table 1; docs/decisions.md, Geometry): the
#: controller's Eq. (17) with the foot rigid with the shank (erratum 9)
L2, L3, L4, LIS = 0.168, 0.287, 0.025, 0.0


def support_switches(data: np.ndarray, t0: float = SETTLE_TIME) -> np.ndarray:
    """Times (s, t >= t0) at which the controller's support set (``gait.support_set``) changes."""
    t = np.asarray(data["time"], dtype=float)
    s = np.asarray(data["controller.gait.support_set"], dtype=float)
    k = np.flatnonzero(np.diff(s) != 0) + 1
    return t[k][t[k] >= t0 - 1e-9]


def fb_current_decay(data: np.ndarray, t0: float = SETTLE_TIME, half: float = CYCLE / 2) -> np.ndarray:
    """Fig. 18: for every support switch at t_s >= t0 that is followed by a whole support phase, the
    posture control's thigh FB current (``leg[i].thigh.fb_current``, largest |i| over the legs at
    each sample) averaged over [t_s + 2 s, t_s + half - 1 s) (:func:`between_switches`: "after the
    support leg switching process is allowed to continue for a while", until the next switching
    interval), over its peak within [t_s - 1 s, t_s + 1 s), the switching interval and the first
    second of the new support set."""
    t = np.asarray(data["time"], dtype=float)
    i = np.max(
        np.abs(np.stack([np.asarray(data[f"controller.leg[{leg}].thigh.fb_current"]) for leg in range(1, LEGS + 1)])), 0
    )
    out = []
    for ts in support_switches(data, t0):
        if ts + half > t[-1] + 1e-9:
            continue
        near = (t >= ts - SWITCH_INTERVAL - 1e-9) & (t < ts + SWITCH_INTERVAL - 1e-9)
        late = _after_switch(t, ts, half)
        peak = float(i[near].max())
        out.append(float(i[late].mean()) / peak if peak > 0 else float("nan"))
    return np.asarray(out, dtype=float)


def support_delay(data: np.ndarray, base: np.ndarray, leg: int, t0: float = SETTLE_TIME) -> float:
    """Fig. 16: the time (s) by which leg ``leg``'s rotating angle in ``data`` follows the one in
    ``base`` during the leg's support phases (not swinging in either run, t >= t0): the least-squares
    d of θ(t) ≈ θ_base(t) − d θ̇_base(t), with θ̇_base the plant's rate. Positive: delayed."""
    col = f"plant.leg[{leg}].rotating.angle"
    n = min(len(data), len(base))
    t = np.asarray(base["time"], dtype=float)[:n]
    if not np.allclose(np.asarray(data["time"], dtype=float)[:n], t, atol=1e-9):
        raise ValueError("the two runs are not on the same time grid")
    mask = (t >= t0 - 1e-9) & (np.asarray(data[f"controller.leg[{leg}].swinging"])[:n] < 0.5)
    mask &= np.asarray(base[f"controller.leg[{leg}].swinging"])[:n] < 0.5
    diff = np.asarray(data[col], dtype=float)[:n][mask] - np.asarray(base[col], dtype=float)[:n][mask]
    rate = np.asarray(base[f"plant.leg[{leg}].rotating.rate"], dtype=float)[:n][mask]
    return float(-np.dot(diff, rate) / np.dot(rate, rate))


def interference_current(data: np.ndarray, leg: int, kt: float) -> np.ndarray:
    """Eq. (19)'s interference as the controller adds it to a support thigh (A): −s J_11 F_ixy / K_t,
    with J_11 of Eq. (17) at the measured thigh and shank angles and s = +1 for the right legs (II,
    IV, VI), −1 for the left (docs/decisions.md, "Reference correction")."""
    th2 = np.asarray(data[f"plant.leg[{leg}].thigh.angle"], dtype=float)
    th3 = np.asarray(data[f"plant.leg[{leg}].shank.angle"], dtype=float)
    j11 = -L2 * np.sin(th2) - LIS * np.cos(th2) - (L3 + L4) * np.cos(th2 + th3)
    s = 1.0 if leg % 2 == 0 else -1.0
    return -s * j11 * np.asarray(data[f"controller.leg[{leg}].fb_force_xy"], dtype=float) / kt


def between_switches(data: np.ndarray, t0: float = SETTLE_TIME, half: float = CYCLE / 2) -> np.ndarray:
    """Mask of the samples from 2 s after each support switch t_s (t_s >= t0) until the next
    switching interval starts, [t_s + 2 s, t_s + half − 1 s): away from the switching transients."""
    t = np.asarray(data["time"], dtype=float)
    mask = np.zeros(len(t), dtype=bool)
    for ts in support_switches(data, t0):
        mask |= _after_switch(t, ts, half)
    return mask


def _after_switch(t: np.ndarray, ts: float, half: float) -> np.ndarray:
    return (t >= ts + 2 * SWITCH_INTERVAL - 1e-9) & (t < ts + half - SWITCH_INTERVAL - 1e-9)


def interference_rejection(data: np.ndarray, kt: float, t0: float = SETTLE_TIME) -> tuple[float, float]:
    """How the posture control's thigh FB current i_ai2 answers Eq. (19)'s interference current
    (:func:`interference_current`) between the switches (:func:`between_switches`; the switching
    transients of Fig. 18 are two orders of magnitude larger than the interference and unrelated to
    it), pooled over the legs' samples where both act: the least-squares slope of i_ai2 on the
    interference, each leg's means removed (−1: cancelled exactly), and their correlation."""
    mask = between_switches(data, t0)
    xs, ys = [], []
    for leg in range(1, LEGS + 1):
        x = interference_current(data, leg, kt)[mask]
        y = np.asarray(data[f"controller.leg[{leg}].thigh.fb_current"], dtype=float)[mask]
        on = (x != 0) & (y != 0)
        if on.sum() > 1:
            xs.append(x[on] - x[on].mean())
            ys.append(y[on] - y[on].mean())
    if not xs:
        raise ValueError("no samples where the interference and the posture FB act together")
    x, y = np.concatenate(xs), np.concatenate(ys)
    return float(np.dot(x, y) / np.dot(x, x)), float(np.dot(x, y) / np.sqrt(np.dot(x, x) * np.dot(y, y)))
