"""Connection tables, quantisation and scenario files, without any FMU."""

from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np
import pytest
from hexapod_cosim import ConfigError, load_table, parse_table, validate
from hexapod_cosim.connections import HEXAPOD_TABLE, Connection
from hexapod_cosim.quantize import Quantization, Quantizer, resolve
from hexapod_cosim.scenario import find_scenario, load_scenario, parse_scenario

LEGS = range(1, 7)
JOINTS = ("rotating", "thigh", "shank")


def _fake_fmu(label: str, variables: dict[str, tuple[str, str]]):
    """An object with what validate() needs: .label and .variables (name -> causality/type)."""
    return SimpleNamespace(
        label=label,
        variables={
            name: SimpleNamespace(name=name, causality=causality, type=kind)
            for name, (causality, kind) in variables.items()
        },
    )


def _hexapod_fakes():
    plant, controller = {}, {}
    for i in LEGS:
        for j in JOINTS:
            plant[f"leg[{i}].{j}.angle"] = ("output", "Real")
            plant[f"leg[{i}].{j}.current"] = ("input", "Real")
            controller[f"leg[{i}].{j}.angle"] = ("input", "Real")
            controller[f"leg[{i}].{j}.current"] = ("output", "Real")
        plant[f"leg[{i}].foot.force"] = ("output", "Real")
        controller[f"leg[{i}].foot.force"] = ("input", "Real")
    for name in ("body.pitch", "body.roll", "body.yaw", "body.x", "body.y", "body.height"):
        plant[name] = ("output", "Real")
        controller[name] = ("input", "Real")
    controller["control.period"] = ("parameter", "Real")
    return {"plant": _fake_fmu("plant (P)", plant), "controller": _fake_fmu("controller (C)", controller)}


def test_hexapod_table_has_the_48_connections():
    table = load_table()
    assert table.source == str(HEXAPOD_TABLE)
    assert table.default_step == "controller.control.period"
    assert len(table) == 48
    pairs = {(c.source, c.destination) for c in table}
    assert len(pairs) == 48
    for i in LEGS:
        for j in JOINTS:
            assert (f"plant.leg[{i}].{j}.angle", f"controller.leg[{i}].{j}.angle") in pairs
            assert (f"controller.leg[{i}].{j}.current", f"plant.leg[{i}].{j}.current") in pairs
        assert (f"plant.leg[{i}].foot.force", f"controller.leg[{i}].foot.force") in pairs
    for name in ("body.pitch", "body.roll", "body.yaw", "body.x", "body.y", "body.height"):
        assert (f"plant.{name}", f"controller.{name}") in pairs
    validate(table, _hexapod_fakes())


def test_json_table_and_templates(tmp_path):
    data = {
        "master": {"step": 0.005},
        "connection": [
            {"from": "a.y[{k}]", "to": "b.u[{k}]", "foreach": {"k": [1, 2]}},
            {"from": "b", "to": "a", "names": ["z"]},
        ],
    }
    path = tmp_path / "t.json"
    path.write_text(json.dumps(data))
    table = load_table(path)
    assert table.default_step == 0.005
    assert [str(c) for c in table] == ["a.y[1] -> b.u[1]", "a.y[2] -> b.u[2]", "b.z -> a.z"]
    assert table.roles == {"a", "b"}


@pytest.mark.parametrize(
    "data, message",
    [
        ({}, "no [[connection]]"),
        ({"connection": [{"from": "a.x"}]}, "'from' and 'to'"),
        ({"connection": [{"from": "ax", "to": "b.u"}]}, "<fmu role>.<variable name>"),
        ({"connection": [{"from": "a.x", "to": "b.u", "extra": 1}]}, "unknown key"),
        ({"connection": [{"from": "a.x{n}", "to": "b.u{n}"}]}, "cannot expand"),
        ({"connection": [{"from": "a.x{n}", "to": "b.u{n}", "foreach": {"n": []}}]}, "non-empty list"),
        ({"master": {"step": -1}, "connection": [{"from": "a.x", "to": "b.u"}]}, "positive"),
        ({"master": {"dt": 1}, "connection": [{"from": "a.x", "to": "b.u"}]}, "only contain 'step'"),
        ({"conection": []}, "unknown top-level"),
    ],
)
def test_bad_tables_are_rejected(data, message):
    with pytest.raises(ConfigError, match=message.replace("[", r"\[").replace("]", r"\]")):
        parse_table(data, "t.toml")


def test_bad_toml_file(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[[connection]\nfrom = ")
    with pytest.raises(ConfigError, match="cannot be parsed"):
        load_table(path)
    with pytest.raises(ConfigError, match="not found"):
        load_table(tmp_path / "missing.toml")


@pytest.mark.parametrize(
    "entry, message",
    [
        (
            {"from": "plant.leg[7].thigh.angle", "to": "controller.leg[1].thigh.angle"},
            r"unknown variable 'leg\[7\].thigh.angle' in the plant \(P\) FMU",
        ),
        (
            {"from": "plant.body.pitch", "to": "controller.body.pich"},
            r"unknown variable 'body.pich' in the controller \(C\) FMU.*did you mean 'body.pitch'",
        ),
        (
            {"from": "plant.leg[1].thigh.current", "to": "controller.leg[1].thigh.angle"},
            "is a input of the plant .* not an output",
        ),
        ({"from": "plant.body.x", "to": "controller.control.period"}, "is a parameter .* not an input"),
        ({"from": "robot.body.x", "to": "controller.body.x"}, "unknown FMU role 'robot'"),
    ],
)
def test_validation_names_the_bad_variable(entry, message):
    table = parse_table({"connection": [entry]}, "t.toml")
    with pytest.raises(ConfigError, match=message):
        validate(table, _hexapod_fakes())


def test_validation_rejects_double_feed_and_type_mismatch():
    fakes = _hexapod_fakes()
    table = parse_table({"connection": [{"from": "plant", "to": "controller", "names": ["body.x", "body.x"]}]}, "t")
    with pytest.raises(ConfigError, match="already fed"):
        validate(table, fakes)
    fakes["plant"].variables["body.x"].type = "Integer"
    table = parse_table({"connection": [{"from": "plant", "to": "controller", "names": ["body.x"]}]}, "t")
    with pytest.raises(ConfigError, match="type mismatch"):
        validate(table, fakes)


# -- quantisation ------------------------------------------------------------------------------


def test_quantization_rounds_to_nearest_multiple():
    q = Quantization(0.01)
    assert q.apply(0.123) == pytest.approx(0.12)
    assert q.apply(0.125) == pytest.approx(0.13)  # half away from zero
    assert q.apply(-0.125) == pytest.approx(-0.13)
    assert np.allclose(q.apply(np.array([0.004, 0.006, -0.006])), [0.0, 0.01, -0.01])
    q = Quantization(0.5, offset=0.1, min=-1.0, max=1.0)
    assert q.apply(0.7) == pytest.approx(0.6)
    assert q.apply(5.0) == pytest.approx(1.0)
    assert Quantization.parse({"resolution": 0.1, "min": 0}).min == 0.0
    with pytest.raises(ConfigError):
        Quantization(0.0)
    with pytest.raises(ConfigError):
        Quantization.parse({"step": 0.1})


@pytest.mark.parametrize("positions", ["all", "some"])
def test_vectorised_quantizer_is_bit_identical_to_apply(positions):
    """The master's in-place Quantizer must give exactly Quantization.apply, element by element,
    for every kind of clipping (none, min only, max only, both), offsets and ties."""
    kinds = [
        Quantization(0.01),
        Quantization(0.5, offset=0.1, min=-1.0, max=1.0),
        Quantization(0.001, min=0.0),
        Quantization(0.25, offset=-5.0, max=2.0),
        Quantization(1e-4, min=-3.2767, max=3.2767),
    ]
    rng = np.random.default_rng(15)
    size = 40
    chosen = list(range(size)) if positions == "all" else list(range(1, size, 3))
    quants = [kinds[j % len(kinds)] for j in range(len(chosen))]
    quantizer = Quantizer(chosen, quants, size)
    ties = np.array([0.125, -0.125, 0.005, -0.005, 0.35, -0.0, 0.0, 7.0, -7.0, 1e-300])
    for trial in range(20):
        values = rng.normal(0.0, 3.0, size) * 10.0 ** rng.integers(-4, 2, size)
        values[: len(ties)] = ties if trial % 2 else ties[::-1]
        expected = values.copy()
        for pos, q in zip(chosen, quants):
            expected[pos] = q.apply(values[pos])
        got = values.copy()
        quantizer(got)
        assert got.tobytes() == expected.tobytes()
    with pytest.raises(ValueError, match="distinct"):
        Quantizer([0, 0], kinds[:2], 3)


def test_quantization_selectors():
    conns = [
        Connection("plant", "leg[1].thigh.angle", "controller", "leg[1].thigh.angle"),
        Connection("plant", "leg[2].thigh.angle", "controller", "leg[2].thigh.angle"),
        Connection("plant", "body.pitch", "controller", "body.pitch"),
        Connection("controller", "leg[1].thigh.current", "plant", "leg[1].thigh.current"),
    ]
    got = resolve({"plant.leg[*].thigh.angle": 0.001, "body.pitch": 0.01}, conns)
    assert set(got) == {0, 1, 2}
    assert got[0].resolution == 0.001 and got[2].resolution == 0.01
    assert set(resolve({"plant.leg[1].thigh.current": 0.1}, conns)) == {3}  # destination side
    with pytest.raises(ConfigError, match="matches no exchanged variable"):
        resolve({"leg[7].thigh.angle": 0.1}, conns)
    with pytest.raises(ConfigError, match="quantised by both"):
        resolve({"leg[1].thigh.angle": 0.1, "plant.*.thigh.angle": 0.2}, conns)
    with pytest.raises(ConfigError, match="Integer signal"):
        resolve({"body.pitch": 0.1}, conns, ["Real", "Real", "Integer", "Real"])


# -- scenarios ----------------------------------------------------------------------------------


def test_example_scenarios_parse():
    walk = load_scenario("walk_pd")
    assert walk.stop == 40.0 and walk.step == 0.01
    assert walk.parameters["controller"]["control.mode"] == 1
    stand = load_scenario("stand")
    assert stand.stop == 10.0
    assert stand.parameters["controller"]["gait.cycles"] == 0


def test_scenario_dotted_keys_and_quantize(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(
        'stop = 2\n[parameters.plant]\ncontact.friction = 0.3\n"terrain.bump.height" = 0.05\n'
        '[quantize]\n"plant.body.pitch" = 0.001\n"body.height" = { resolution = 0.001, min = 0.0 }\n'
    )
    s = load_scenario(str(path))
    assert s.parameters["plant"] == {"contact.friction": 0.3, "terrain.bump.height": 0.05}
    assert s.quantize == {"plant.body.pitch": 0.001, "body.height": {"resolution": 0.001, "min": 0.0}}


@pytest.mark.parametrize(
    "data, message",
    [
        ({}, "'stop'"),
        ({"stop": "40"}, "must be a number"),
        ({"stop": -1}, "positive"),
        ({"stop": 1, "start": 2}, "not after start"),
        ({"stop": 1, "stpe": 0.1}, "unknown key"),
        ({"stop": 1, "parameters": {"plant": 3}}, r"\[parameters.plant\]"),
    ],
)
def test_bad_scenarios(data, message):
    with pytest.raises(ConfigError, match=message):
        parse_scenario(data, "x")


def test_missing_scenario(tmp_path):
    with pytest.raises(ConfigError, match="scenario 'nope' not found"):
        find_scenario("nope", [tmp_path])
