"""The plant's damper ramp, `contact.damping_depth`, as an importer sees it (docs/decisions.md,
"The damper at zero depth").

With the default (0, the literal spring-damper of the paper) the contact solve stops short in a
few landings of a walk, because the damper's force jumps by c |v| where a closing sole point
reaches the ground, and the plant says so at info level. With a 1 um ramp it does not. The
messages are read through the master, from a plant instantiated with logging on.
"""

from __future__ import annotations

import pytest
from hexapod_cosim import ConfigError, CosimError, load_scenario
from hexapod_cosim.fmu import Fmu
from hexapod_cosim.master import Master

SHORT = "contact solve stopped short of its tolerance"


class _LoggingFmu(Fmu):
    """An FMU instantiated with logging on, so that its info messages are kept."""

    def instantiate(self, logging_on: bool = True, visible: bool = False) -> None:
        super().instantiate(logging_on=True, visible=visible)


def _short_step_messages(fmus, depth: float) -> list[str]:
    scenario = load_scenario("walk_pd")
    parameters = {role: dict(values) for role, values in scenario.parameters.items()}
    parameters.setdefault("plant", {})["contact.damping_depth"] = depth
    plant = _LoggingFmu(fmus["plant"], "plant")
    with Master({"plant": plant, "controller": fmus["controller"]}, None, parameters) as master:
        master.run(scenario.stop, None, 0.0, False, "jacobi", None)
        return [m.message for m in master.fmus["plant"].log if SHORT in m.message]


def test_the_literal_law_leaves_landings_unsolved_and_says_so(fmus):
    messages = _short_step_messages(fmus, 0.0)
    # measured 2026-12-25: 25 messages, 30 steps of the 40 000
    assert messages, "no 'stopped short' message in the PD walk with the literal law: the ramp shows nothing"
    assert "physics step(s)" in messages[-1]


def test_the_ramp_solves_every_step_of_the_walk(fmus):
    assert _short_step_messages(fmus, 1e-6) == []


@pytest.mark.parametrize("value", [-1e-6, 0.1, float("nan")])
def test_a_bad_ramp_is_refused(fmus, value):
    with pytest.raises((ConfigError, CosimError), match="contact.damping_depth"):
        with Master(fmus, None, {"plant": {"contact.damping_depth": value}}) as master:
            master.run(0.02, 0.01)
