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

Variable names contain dots, so quote them (``"gait.cycles" = 4``); unquoted dotted keys
(``gait.cycles = 4``) are TOML sub-tables and are joined back with dots, which gives the same
name. Names with brackets (``"leg[1].thigh.current"``) must be quoted.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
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

    return Scenario(
        name=name,
        stop=stop,
        start=start,
        step=step,
        description=description,
        path=path,
        connections=connections,
        fmus={role: Path(p) for role, p in fmus.items()},
        parameters={role: _flatten(values) for role, values in parameters.items()},
        quantize=quantize_flat,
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
