"""The plant's payload parameters through the FMI interface: the feet carry the payload's
weight, and the controller is not told (issue 12's sweeps over body mass/payload)."""

from __future__ import annotations

import fmpy
import pytest

G = 9.81  # m/s², hexapod-model's GRAVITY
TOTAL_MASS = 24.9  # kg, Table 1


@pytest.mark.parametrize("engine", [1, 2])
def test_the_feet_carry_the_payload(plant_fmu, engine):
    forces = [f"leg[{i}].foot.force" for i in range(1, 7)]
    out = {}
    for mass in (0.0, 10.0):
        r = fmpy.simulate_fmu(
            str(plant_fmu),
            stop_time=1.0,
            output_interval=0.1,
            start_values={"payload.mass": mass, "payload.z": 0.05, "physics.engine": engine},
            output=forces + ["body.height"],
        )
        out[mass] = sum(r[f][-1] for f in forces)
    # criterion (ours): within 1 % of the weight, as the Rust contact tests ask of the robot alone
    for mass, force in out.items():
        weight = (TOTAL_MASS + mass) * G
        assert force == pytest.approx(weight, rel=0.01), (engine, mass, force)
    assert out[10.0] - out[0.0] == pytest.approx(10.0 * G, rel=0.01)


def test_a_payload_out_of_range_is_refused_with_a_message(plant_fmu):
    messages = []

    def logger(env, instance, status, category, message):
        messages.append((status, message.decode()))

    with pytest.raises(Exception, match="fmi2SetReal"):
        fmpy.simulate_fmu(str(plant_fmu), stop_time=0.1, start_values={"payload.mass": -1.0}, logger=logger)
    assert any(status == 3 and "'payload.mass' is outside [0.0, 50.0] kg" in m for status, m in messages), messages
