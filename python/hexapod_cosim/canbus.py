"""The CAN bus's quantisation of the exchanged values, for a direct co-simulation.

``can-bridge`` carries every exchanged value as a DBC signal (``can-bridge/hexapod.dbc``), and the
robot side's motor drivers limit the commanded currents. :func:`bus_quantization` turns the DBC
and the two shipped mapping files (``can-bridge/mappings/{controller,robot}.toml``) into a
quantisation specification for the master (:mod:`hexapod_cosim.quantize`): with it, a direct
co-simulation exchanges exactly the values the bridge pair exchanges in lockstep mode.

For each mapped signal: ``resolution`` = the DBC factor, ``offset`` = the DBC offset, ``min``/``max``
= the DBC physical range; for the plant's current inputs also the driver's ``current_limit``.

The mapping format (a small TOML with ``foreach`` templates) is documented in
``can-bridge/src/mapping.rs``; :func:`expand` reads it the same way.
"""

from __future__ import annotations

import itertools
import tomllib
from pathlib import Path
from typing import Any

from .errors import ConfigError

REPO = Path(__file__).resolve().parents[2]
DBC = REPO / "can-bridge" / "hexapod.dbc"
MAPPINGS = REPO / "can-bridge" / "mappings"


def load_dbc(path: Path | str = DBC):
    import cantools

    try:
        return cantools.database.load_file(str(path))
    except Exception as exc:  # cantools raises several kinds
        raise ConfigError(f"cannot load DBC {path}: {exc}") from None


def expand(entries: list[dict[str, Any]]) -> list[tuple[str, str]]:
    """(signal, variable) pairs of ``[[rx]]``/``[[tx]]`` entries, ``foreach`` expanded (the
    first key varies slowest, keys in sorted order as the Rust side does)."""
    out = []
    for e in entries:
        keys = sorted(e.get("foreach", {}))
        lists = [[str(v) for v in e["foreach"][k]] for k in keys]
        for combo in itertools.product(*lists):
            sig, var = e["signal"], e["variable"]
            for k, v in zip(keys, combo):
                sig = sig.replace("{" + k + "}", v)
                var = var.replace("{" + k + "}", v)
            out.append((sig, var))
    return out


def load_mapping(path: Path | str) -> dict[str, Any]:
    with open(path, "rb") as f:
        m = tomllib.load(f)
    m["rx_pairs"] = expand(m.get("rx", []))
    m["tx_pairs"] = expand(m.get("tx", []))
    return m


def find_signal(db, layout: str, name: str):
    """A signal of the layout ('classic' or 'fd') by bare or Message.signal name."""
    fd = layout == "fd"
    messages = [m for m in db.messages if bool(m.is_fd) == fd]
    if "." in name:
        msg, sig = name.split(".", 1)
        for m in messages:
            if m.name == msg:
                return m, m.get_signal_by_name(sig)
        raise ConfigError(f"unknown message {msg}")
    hits = [(m, s) for m in messages for s in m.signals if s.name == name and s.name not in ("Counter", "CRC")]
    if len(hits) != 1:
        raise ConfigError(f"signal '{name}' found {len(hits)} times in the {layout} layout")
    return hits[0]


def _spec(sig, limit: float | None = None) -> dict[str, float]:
    lo, hi = float(sig.minimum), float(sig.maximum)
    if limit is not None:
        lo, hi = max(lo, -limit), min(hi, limit)
    return {"resolution": float(sig.scale), "offset": float(sig.offset), "min": lo, "max": hi}


def bus_quantization(
    dbc: Path | str = DBC,
    controller_mapping: Path | str = MAPPINGS / "controller.toml",
    robot_mapping: Path | str = MAPPINGS / "robot.toml",
) -> dict[str, dict[str, float]]:
    """Quantisation specification (destination selector -> table) of the bridge pair."""
    db = load_dbc(dbc)
    spec: dict[str, dict[str, float]] = {}
    ctrl = load_mapping(controller_mapping)
    for sig, var in ctrl["rx_pairs"]:
        _, s = find_signal(db, ctrl.get("layout", "classic"), sig)
        spec[f"controller.{var}"] = _spec(s)
    robot = load_mapping(robot_mapping)
    limit = float(robot["driver"]["current_limit"])
    for sig, var in robot["rx_pairs"]:
        _, s = find_signal(db, robot.get("layout", "classic"), sig)
        spec[f"plant.{var}"] = _spec(s, limit)
    return spec
