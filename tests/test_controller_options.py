"""The controller's two options that are not in the paper (docs/decisions.md, "The choices
tried"): off by default, and doing what they are for when switched on."""

from __future__ import annotations

import numpy as np
from hexapod_cosim.runner import Job, run_jobs

LEG = 2  # leg II swings first in Case B; its swing phase ends at 4 s


def _run(fmus, scenario: str, stop: float, overrides: dict) -> np.ndarray:
    """One run through the project's runner (the scenario's parameters, then ``overrides``)."""
    job = Job(name=scenario, scenario=scenario, overrides=list(overrides.items()), fmus=fmus, stop=stop)
    outcome = run_jobs([job], workers=1)[scenario]
    assert outcome.ok, outcome.error
    return outcome.data


def _sole_at_swing_end(fmus, **controller) -> float:
    """Leg II's sole height (m) in the sample its first swing phase ends, Case B."""
    d = _run(fmus, "even_b", 5.0, {f"controller.{k}": v for k, v in controller.items()})
    swinging = d[f"controller.leg[{LEG}].swinging"]
    end = int(np.flatnonzero((swinging[:-1] > 0.5) & (swinging[1:] < 0.5))[0])
    return float(d[f"plant.leg[{LEG}].foot.z"][end])


def test_the_feedforward_brings_the_swinging_sole_nearer_its_ground(fmus):
    # Eq. (22) alone lags the swing's ramp by a/(b K_p): the sole is 34 mm up when the swing
    # phase ends (docs/decisions.md). Criterion (ours): the inverse of Eq. (1) at least halves
    # that height (the theory says it removes the ramp lag; what is left is measured there).
    default = _sole_at_swing_end(fmus)
    fed = _sole_at_swing_end(fmus, **{"pd.feedforward": 1.0})
    assert default > 0.02, default
    assert fed < 0.5 * default, (fed, default)


def _height_standing(fmus, **controller) -> float:
    """Body height (m) after 3 s of the stand scenario (PD control alone, no height feedback)."""
    d = _run(fmus, "stand", 3.0, {f"controller.{k}": v for k, v in controller.items()})
    return float(d["plant.body.height"][-1])


def test_the_preload_sets_the_soles_targets_below_the_ground(fmus):
    # Standing on PD control alone, soles that aim 2 mm below the ground lift the body by about
    # that much (the stiff contacts hardly give). Criterion (ours): 1.5-2.5 mm.
    lift = _height_standing(fmus, **{"gait.landing_preload": 0.002}) - _height_standing(fmus)
    assert 0.0015 < lift < 0.0025, lift
