"""Scenario files: a named co-simulation set-up in TOML (``scenarios/NAME.toml``).

Format (every key is optional except ``stop``)::

    description = "PD-only tripod walking on flat ground, 4 gait cycles"
    start = 0.0            # s, start time
    stop = 40.0            # s, stop time
    step = 0.01            # s, communication step (default: the connection table's, i.e. the
                           #    controller's control.period)
    connections = "my_table.toml"   # connection table, relative to the scenario file
                                    # (default: the hexapod table of the package)

    [fmus]                 # FMU files per role, relative to the current directory
    plant = "build/fmu/HexapodPlant.fmu"
    controller = "build/fmu/HexapodController.fmu"

    [parameters.plant]     # parameters per FMU role: variable name = value
    "contact.friction" = 0.35
    "terrain.bump.enabled" = true

    [parameters.controller]
    "control.mode" = 1
    "gait.cycles" = 4

    [quantize]             # quantisation of exchanged values, see hexapod_cosim.quantize
    "plant.body.pitch" = 0.001

The bump (Sec. 5.2) exists on both FMUs: the plant has the box, the controller raises its height
reference while the CoG is over it. When the bump is enabled on either FMU, every
``terrain.bump.*`` parameter that both FMUs have (``enabled``, ``start_y``, ``length``, and
``height`` if the controller has it) must have the same value on both, counting start values: a
scenario sets them on both, and the run refuses a mismatch (:func:`check_bump_consistency` when
the file is read, :func:`check_bump_in_run` before the run). ``terrain.bump.width`` is the plant's
alone.

Variable names contain dots, so quote them (``"gait.cycles" = 4``); unquoted dotted keys
(``gait.cycles = 4``) are TOML sub-tables and are joined back with dots, which gives the same
name. Names with brackets (``"leg[1].thigh.current"``) must be quoted.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .errors import ConfigError

_TOP_KEYS = {"description", "start", "stop", "step", "connections", "fmus", "parameters", "quantize"}


@dataclass
class Scenario:
    """A parsed scenario file."""

    name: str
    stop: float
    start: float = 0.0
    step: float | None = None
    description: str = ""
    path: Path | None = None
    connections: Path | None = None
    fmus: dict[str, Path] = field(default_factory=dict)
    parameters: dict[str, dict[str, Any]] = field(default_factory=dict)
    quantize: dict[str, Any] = field(default_factory=dict)


def _flatten(table: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    flat: dict[str, Any] = {}
    for key, value in table.items():
        name = f"{prefix}.{key}" if prefix else key
        if isinstance(value, Mapping):
            flat.update(_flatten(value, name))
        else:
            flat[name] = value
    return flat


def _number(data: Mapping, key: str, where: str, positive: bool = True) -> float | None:
    if key not in data:
        return None
    value = data[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ConfigError(f"{where}: '{key}' must be a number (s), got {value!r}")
    if positive and value <= 0:
        raise ConfigError(f"{where}: '{key}' must be positive, got {value}")
    return float(value)


def parse_scenario(data: Mapping[str, Any], name: str, path: Path | None = None) -> Scenario:
    """Build a :class:`Scenario` from parsed TOML (see the module doc)."""
    where = f"scenario {path or name}"
    if "scenario" in data:
        raise ConfigError(
            f"{path or name} is a sweep spec (it names a base scenario), not a scenario: run it with "
            f"python -m hexapod_cosim sweep {path or name}"
        )
    unknown = set(data) - _TOP_KEYS
    if unknown:
        raise ConfigError(f"{where}: unknown key(s) {', '.join(sorted(unknown))}")
    stop = _number(data, "stop", where)
    if stop is None:
        raise ConfigError(f"{where}: 'stop' (stop time in s) is missing")
    start = _number(data, "start", where, positive=False) or 0.0
    if stop <= start:
        raise ConfigError(f"{where}: stop {stop} s is not after start {start} s")
    step = _number(data, "step", where)
    description = data.get("description", "")
    if not isinstance(description, str):
        raise ConfigError(f"{where}: 'description' must be a string")
    base = path.parent if path is not None else Path.cwd()

    connections = None
    if "connections" in data:
        if not isinstance(data["connections"], str):
            raise ConfigError(f"{where}: 'connections' must be a file name")
        connections = base / data["connections"]

    fmus = data.get("fmus", {})
    if not isinstance(fmus, Mapping) or not all(isinstance(v, str) for v in fmus.values()):
        raise ConfigError(f"{where}: [fmus] must map FMU roles to file names")

    parameters = data.get("parameters", {})
    if not isinstance(parameters, Mapping) or not all(isinstance(v, Mapping) for v in parameters.values()):
        raise ConfigError(f"{where}: [parameters] must hold one table per FMU role, e.g. [parameters.plant]")

    quantize = data.get("quantize", {})
    if not isinstance(quantize, Mapping):
        raise ConfigError(f"{where}: [quantize] must be a table")
    # a quantisation spec may itself be a table {resolution = ...}: do not flatten those
    quantize_flat: dict[str, Any] = {}
    for key, value in quantize.items():
        if isinstance(value, Mapping) and "resolution" not in value:
            for sub, spec in _flatten_specs(value, key).items():
                quantize_flat[sub] = spec
        else:
            quantize_flat[key] = value

    nested = {role: _flatten(values) for role, values in parameters.items()}
    check_bump_consistency(nested, where)

    return Scenario(
        name=name,
        stop=stop,
        start=start,
        step=step,
        description=description,
        path=path,
        connections=connections,
        fmus={role: Path(p) for role, p in fmus.items()},
        parameters=nested,
        quantize=quantize_flat,
    )


#: Bump parameters that the plant and the controller must agree on, where both FMUs have them.
BUMP_SHARED = ("terrain.bump.enabled", "terrain.bump.height", "terrain.bump.start_y", "terrain.bump.length")
_BUMP_ROLES = ("plant", "controller")


def normal_value(value: Any) -> Any:
    """A parameter value (Python or command-line text) in a comparable form."""
    if isinstance(value, bool):
        return value
    if isinstance(value, str):
        text = value.strip().lower()
        if text in ("true", "false"):
            return text == "true"
        try:
            return float(text)
        except ValueError:
            return text
    if isinstance(value, (int, float)):
        return float(value)
    return value


def check_bump_consistency(parameters: Mapping[str, Mapping[str, Any]], where: str = "parameters") -> None:
    """Refuse bump parameters that a scenario sets differently on the plant and the controller.

    ``parameters``: role -> name -> value. Only names of :data:`BUMP_SHARED` set on *both* roles are
    compared here; :func:`check_bump_in_run` compares the values the FMUs will actually use
    (set or start value). Raises :class:`ConfigError`.
    """
    plant = parameters.get("plant", {}) or {}
    controller = parameters.get("controller", {}) or {}
    for name in BUMP_SHARED:
        if name in plant and name in controller and normal_value(plant[name]) != normal_value(controller[name]):
            raise ConfigError(
                f"{where}: '{name}' differs between the plant ({plant[name]!r}) and the "
                f"controller ({controller[name]!r}); the bump must be the same on both FMUs"
            )


def check_bump_in_run(master) -> None:
    """Refuse a run in which the plant's bump and the controller's differ.

    ``master``: a :class:`~hexapod_cosim.master.Master` (its FMUs loaded, its parameters typed).
    When the bump is enabled on the plant or the controller (as set, else by start value), the
    other must have ``terrain.bump.enabled`` too, and every name of :data:`BUMP_SHARED` that both
    FMUs have must have the same value on both (``terrain.bump.height`` is the plant's alone when
    the controller has no such parameter). Does nothing unless both roles exist.
    """
    if not all(role in master.fmus for role in _BUMP_ROLES):
        return

    def value(role: str, name: str):
        fmu = master.fmus[role]
        if name not in fmu.variables:
            return None
        set_values = master.parameters.get(role, {})
        return normal_value(set_values[name] if name in set_values else fmu.start_value(name))

    enabled = {role: value(role, "terrain.bump.enabled") for role in _BUMP_ROLES}
    if not any(v is True for v in enabled.values()):
        return
    for role in _BUMP_ROLES:
        if enabled[role] is None:
            other = "controller" if role == "plant" else "plant"
            raise ConfigError(
                f"the bump is enabled on the {other}, but the {role} FMU "
                f"({master.fmus[role].path}) has no parameter terrain.bump.enabled: it cannot know "
                f"about the bump (rebuild the FMUs: cargo xtask fmus)"
            )
    for name in BUMP_SHARED:
        a, b = value("plant", name), value("controller", name)
        if a is None or b is None:
            continue
        same = (
            a == b
            if isinstance(a, (bool, str)) or isinstance(b, (bool, str))
            else abs(a - b) <= 1e-12 * max(1.0, abs(a))
        )
        if not same:
            raise ConfigError(
                f"'{name}' is {a!r} on the plant but {b!r} on the controller: the bump must be the "
                f"same on both FMUs (set it on both)"
            )


def _flatten_specs(table: Mapping[str, Any], prefix: str) -> dict[str, Any]:
    flat: dict[str, Any] = {}
    for key, value in table.items():
        name = f"{prefix}.{key}"
        if isinstance(value, Mapping) and "resolution" not in value:
            flat.update(_flatten_specs(value, name))
        else:
            flat[name] = value
    return flat


def find_scenario(name: str, search_dirs: list[Path] | None = None) -> Path:
    """The file of a scenario: ``name`` itself if it is a file, else ``<dir>/scenarios/NAME.toml``
    for the current directory and then the repository this package lives in."""
    candidate = Path(name)
    if candidate.suffix == ".toml" and candidate.is_file():
        return candidate
    if search_dirs is None:
        repo = Path(__file__).resolve().parents[2]
        search_dirs = [Path.cwd() / "scenarios", repo / "scenarios"]
    for folder in search_dirs:
        path = folder / f"{name}.toml"
        if path.is_file():
            return path
    looked = ", ".join(str(d / f"{name}.toml") for d in search_dirs)
    raise ConfigError(f"scenario '{name}' not found (looked for {looked})")


def load_scenario(name: str, search_dirs: list[Path] | None = None) -> Scenario:
    """Find (see :func:`find_scenario`) and parse a scenario file."""
    path = find_scenario(name, search_dirs)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ConfigError(f"scenario {path} is not valid TOML: {exc}") from None
    return parse_scenario(data, path.stem, path)


#: The FMU files of each role when neither the caller nor the scenario names them (relative to
#: the current directory, i.e. the repository root for ``make`` and the command line).
DEFAULT_FMUS = {
    "plant": Path("build/fmu/HexapodPlant.fmu"),
    "controller": Path("build/fmu/HexapodController.fmu"),
}


def scenario_parameters(
    scenario: Scenario | None, overrides: Iterable[tuple[str, Any]] | Mapping[str, Any] = ()
) -> dict[str, Any]:
    """The flat ``{"role.name": value}`` parameters of a scenario, then ``overrides`` (pairs or a
    mapping of ``"role.name"`` -> value, e.g. from ``--set``) on top. When a scenario is given, the
    merged set is checked again with :func:`check_bump_consistency`."""
    flat: dict[str, Any] = {}
    if scenario is not None:
        for role, values in scenario.parameters.items():
            for name, value in values.items():
                flat[f"{role}.{name}"] = value
    items = overrides.items() if isinstance(overrides, Mapping) else overrides
    for name, value in items:
        flat[name] = value
    if scenario is not None:
        nested: dict[str, dict[str, Any]] = {}
        for key, value in flat.items():
            role, _, name = key.partition(".")
            nested.setdefault(role, {})[name] = value
        check_bump_consistency(nested, f"scenario {scenario.path or scenario.name} with overrides")
    return flat


def resolve_fmus(scenario: Scenario | None, fmus: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """role -> FMU path: ``fmus`` (entries that are not None), else the scenario's ``[fmus]``,
    else :data:`DEFAULT_FMUS`. An entry of ``fmus`` may be a loaded
    :class:`~hexapod_cosim.fmu.Fmu` instead of a path (the master takes it as it is). Raises
    :class:`ConfigError` for an unknown role or a missing file."""
    from .fmu import Fmu

    given = {role: p if isinstance(p, Fmu) else Path(p) for role, p in (fmus or {}).items() if p is not None}
    resolved: dict[str, Any] = {}
    for role, default in DEFAULT_FMUS.items():
        resolved[role] = given.get(role) or (scenario.fmus.get(role) if scenario else None) or default
    if scenario is not None:
        unknown = set(scenario.fmus) - set(resolved)
        if unknown:
            raise ConfigError(f"scenario {scenario.path}: unknown FMU role(s) {', '.join(sorted(unknown))}")
        for role in scenario.parameters:
            if role not in resolved:
                raise ConfigError(f"scenario {scenario.path}: [parameters.{role}] names no FMU role")
    for role, path in resolved.items():
        if not isinstance(path, Fmu) and not path.is_file():
            raise ConfigError(f"{role} FMU not found: {path} (build the FMUs first: cargo xtask fmus)")
    return resolved


def run_scenario(
    scenario: Scenario | str,
    fmus: Mapping[str, Any] | None = None,
    overrides: Iterable[tuple[str, Any]] | Mapping[str, Any] = (),
    output: str | Path | None = None,
    progress: bool | None = False,
    stop: float | None = None,
    step: float | None = None,
    scheme: str = "jacobi",
    order: Iterable[str] | None = None,
):
    """Run a scenario (a :class:`Scenario` or a name for :func:`load_scenario`) through
    :func:`~hexapod_cosim.master.run_cosimulation` and return its
    :class:`~hexapod_cosim.master.CosimResult`.

    ``fmus``: role -> FMU file (or loaded :class:`~hexapod_cosim.fmu.Fmu`), overriding the
    scenario's; ``overrides``: ``"role.name"`` ->
    value on top of the scenario's parameters; ``stop``/``step`` override the scenario's times;
    ``scheme``/``order``: the coupling (:mod:`hexapod_cosim.master`); ``output``: also write the
    CSV there.
    """
    from .master import run_cosimulation

    if isinstance(scenario, str):
        scenario = load_scenario(scenario)
    return run_cosimulation(
        resolve_fmus(scenario, fmus),
        stop_time=scenario.stop if stop is None else stop,
        step=scenario.step if step is None else step,
        start_time=scenario.start,
        parameters=scenario_parameters(scenario, overrides),
        connections=scenario.connections,
        quantize=dict(scenario.quantize),
        progress=progress,
        output=output,
        check=check_bump_in_run,
        scheme=scheme,
        order=order,
    )
