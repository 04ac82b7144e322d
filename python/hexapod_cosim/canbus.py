"""The CAN bus's quantisation of the exchanged values, for a direct co-simulation.

``can-bridge`` carries every exchanged value as a DBC signal (``can-bridge/hexapod.dbc``), and the
robot side's motor drivers limit the commanded currents. :func:`bus_quantization` turns the two
mappings of the bridge pair into a quantisation specification for the master
(:mod:`hexapod_cosim.quantize`): with it, a direct co-simulation exchanges exactly the values the
bridge pair exchanges in lockstep mode.

For each mapped signal (or CANopen drive object): ``resolution`` = the DBC factor (the object's unit), ``offset`` = the DBC offset, ``min``/``max``
= the DBC physical range; for the plant's current inputs also the driver's ``current_limit``.

The mapping format (a small TOML with ``foreach`` templates, ``can-bridge/src/mapping.rs``) is
expanded and resolved against the DBC in one place, the bridge itself: this module reads
``can-bridge mapping ROLE --json`` and never parses a mapping file.
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path
from typing import Any

from .errors import ConfigError
from .tools import rust_binary

#: The bridge binary: ``$HEXAPOD_CAN_BRIDGE``, else the repository's release build.
BRIDGE_ENV = "HEXAPOD_CAN_BRIDGE"


def bridge_binary() -> Path:
    return rust_binary("can-bridge", BRIDGE_ENV, "make bridge")


def resolved_mapping(
    role: str, mapping: Path | str | None = None, dbc: Path | str | None = None, drives: str = "dbc"
) -> dict[str, Any]:
    """The mapping of ``role`` (the shipped one of the drives' protocol ``drives``, ``dbc`` or
    ``canopen``, or ``mapping``) as the bridge expands and resolves it: ``{"node", "layout",
    "role", "driver", "drives", "rx": [{"variable", "message", "signal", "factor", "offset", "min",
    "max", "unit"}, ...], "tx": [...]}`` (with CANopen drives the links of the PDO objects too)."""
    cmd = [str(bridge_binary()), "mapping", role, "--json", "--drives", drives]
    if mapping is not None:
        cmd += ["--mapping", str(mapping)]
    if dbc is not None:
        cmd += ["--dbc", str(dbc)]
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    except subprocess.TimeoutExpired:
        raise ConfigError(f"`{' '.join(cmd)}` did not answer within 60 s") from None
    if r.returncode != 0:
        raise ConfigError(f"`{' '.join(cmd)}` failed: {r.stderr.strip()}")
    return json.loads(r.stdout)


def _spec(link: dict[str, Any], limit: float | None = None) -> dict[str, float]:
    lo, hi = float(link["min"]), float(link["max"])
    if limit is not None:
        lo, hi = max(lo, -limit), min(hi, limit)
    return {"resolution": float(link["factor"]), "offset": float(link["offset"]), "min": lo, "max": hi}


def bus_quantization(
    dbc: Path | str | None = None,
    controller_mapping: Path | str | None = None,
    robot_mapping: Path | str | None = None,
    drives: str = "dbc",
) -> dict[str, dict[str, float]]:
    """Quantisation specification (destination selector -> table) of the bridge pair; the
    shipped DBC and mappings of the drives' protocol (``dbc`` or ``canopen``: then the target
    torque's 10 mA and the position actual's 1e-5 rad) unless others are given."""
    spec: dict[str, dict[str, float]] = {}
    for link in resolved_mapping("controller", controller_mapping, dbc, drives)["rx"]:
        spec[f"controller.{link['variable']}"] = _spec(link)
    robot = resolved_mapping("robot", robot_mapping, dbc, drives)
    limit = float(robot["driver"]["current_limit"])
    for link in robot["rx"]:
        spec[f"plant.{link['variable']}"] = _spec(link, limit)
    return spec
