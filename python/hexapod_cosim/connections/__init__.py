"""Connection tables: which output of which FMU feeds which input of which FMU.

The master hard-codes no variable name; it reads a table like ``hexapod.toml`` (this folder) and
validates every name against the model descriptions of the FMUs before anything is simulated.

File format (TOML, or JSON with the same structure)::

    [master]
    # default communication step (s): a number, or "<role>.<parameter>" whose value is used
    step = "controller.control.period"

    # one variable to one variable, names qualified with the FMU's role
    [[connection]]
    from = "plant.body.pitch"
    to = "controller.body.pitch"

    # a template expanded over the Cartesian product of the lists in `foreach`
    # (Python str.format fields; write {{ and }} for literal braces)
    [[connection]]
    from = "plant.leg[{i}].{joint}.angle"
    to = "controller.leg[{i}].{joint}.angle"
    foreach = { i = [1, 2, 3, 4, 5, 6], joint = ["rotating", "thigh", "shank"] }

    # same-named variables between two roles (names may be templates too)
    [[connection]]
    from = "plant"
    to = "controller"
    names = ["body.x", "body.y", "body.height"]

Roles (``plant``, ``controller``) are the keys under which the FMUs are given to the master.
:func:`validate` checks that every source is an *output* and every destination an *input* of the
named FMU, that both have the same type and that no input is fed twice.
"""

from __future__ import annotations

import itertools
import json
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import ConfigError

#: The connection table of the hexapod plant/controller pair shipped with the package.
HEXAPOD_TABLE = Path(__file__).with_name("hexapod.toml")


@dataclass(frozen=True)
class Connection:
    """``src_role.src_name`` (an output) feeds ``dst_role.dst_name`` (an input)."""

    src_role: str
    src_name: str
    dst_role: str
    dst_name: str

    @property
    def source(self) -> str:
        return f"{self.src_role}.{self.src_name}"

    @property
    def destination(self) -> str:
        return f"{self.dst_role}.{self.dst_name}"

    def __str__(self) -> str:
        return f"{self.source} -> {self.destination}"


@dataclass
class ConnectionTable:
    """The connections and master settings read from one file."""

    connections: list[Connection]
    #: default communication step: a number (s), ``"<role>.<parameter>"`` or ``None``
    default_step: float | str | None = None
    source: str = "<memory>"
    roles: set[str] = field(default_factory=set)

    def __iter__(self):
        return iter(self.connections)

    def __len__(self) -> int:
        return len(self.connections)


def split_qualified(name: str, roles=None, context: str = "") -> tuple[str, str]:
    """``"plant.body.x"`` -> ``("plant", "body.x")``; checks the role if ``roles`` is given."""
    role, dot, rest = name.partition(".")
    where = f" ({context})" if context else ""
    if not dot or not role or not rest:
        raise ConfigError(f"'{name}' is not of the form <fmu role>.<variable name>{where}")
    if roles is not None and role not in roles:
        raise ConfigError(f"unknown FMU role '{role}' in '{name}'{where}; known roles: {', '.join(sorted(roles))}")
    return role, rest


def _expand(template: str, foreach: Mapping[str, list], context: str) -> list[str]:
    if not foreach:
        combos = [{}]
    else:
        keys = list(foreach)
        for key in keys:
            if not isinstance(foreach[key], list) or not foreach[key]:
                raise ConfigError(f"{context}: foreach.{key} must be a non-empty list")
        combos = [dict(zip(keys, values)) for values in itertools.product(*foreach.values())]
    try:
        return [template.format(**combo) for combo in combos]
    except (KeyError, IndexError, ValueError) as exc:
        raise ConfigError(f"{context}: cannot expand '{template}': {exc!r}") from None


def parse_table(data: Mapping[str, Any], source: str = "<memory>") -> ConnectionTable:
    """Build a :class:`ConnectionTable` from the parsed file contents (see the module doc)."""
    if not isinstance(data, Mapping):
        raise ConfigError(f"{source}: the connection table must be a table/object")
    unknown = set(data) - {"master", "connection"}
    if unknown:
        raise ConfigError(f"{source}: unknown top-level key(s) {', '.join(sorted(unknown))}")
    master = data.get("master", {})
    if not isinstance(master, Mapping) or set(master) - {"step"}:
        raise ConfigError(f"{source}: [master] may only contain 'step'")
    step = master.get("step")
    if isinstance(step, bool) or (step is not None and not isinstance(step, (int, float, str))):
        raise ConfigError(f"{source}: master.step must be a number or '<role>.<parameter>'")
    if isinstance(step, (int, float)) and not step > 0:
        raise ConfigError(f"{source}: master.step must be positive, got {step}")
    if isinstance(step, str):
        split_qualified(step, context=f"{source}, master.step")

    entries = data.get("connection", [])
    if not isinstance(entries, list) or not entries:
        raise ConfigError(f"{source}: no [[connection]] entries")
    connections: list[Connection] = []
    for number, entry in enumerate(entries, start=1):
        ctx = f"{source}, connection #{number}"
        if not isinstance(entry, Mapping):
            raise ConfigError(f"{ctx}: must be a table")
        unknown = set(entry) - {"from", "to", "names", "foreach"}
        if unknown:
            raise ConfigError(f"{ctx}: unknown key(s) {', '.join(sorted(unknown))}")
        if not isinstance(entry.get("from"), str) or not isinstance(entry.get("to"), str):
            raise ConfigError(f"{ctx}: needs string values 'from' and 'to'")
        foreach = entry.get("foreach", {})
        if not isinstance(foreach, Mapping):
            raise ConfigError(f"{ctx}: foreach must be a table of lists")
        if "names" in entry:
            names = entry["names"]
            if not isinstance(names, list) or not all(isinstance(n, str) for n in names) or not names:
                raise ConfigError(f"{ctx}: names must be a non-empty list of strings")
            src_role, dst_role = entry["from"], entry["to"]
            for role in (src_role, dst_role):
                if not role or "." in role:
                    raise ConfigError(f"{ctx}: with 'names', from/to are FMU roles, got '{role}'")
            for template in names:
                for name in _expand(template, foreach, ctx):
                    connections.append(Connection(src_role, name, dst_role, name))
        else:
            sources = _expand(entry["from"], foreach, ctx)
            destinations = _expand(entry["to"], foreach, ctx)
            for src, dst in zip(sources, destinations):
                connections.append(Connection(*split_qualified(src, context=ctx), *split_qualified(dst, context=ctx)))
    roles = {c.src_role for c in connections} | {c.dst_role for c in connections}
    return ConnectionTable(connections, step, source, roles)


def load_table(path: str | Path | None = None) -> ConnectionTable:
    """Read a connection table (``.toml`` or ``.json``); default: the hexapod table."""
    path = HEXAPOD_TABLE if path is None else Path(path)
    if not path.is_file():
        raise ConfigError(f"connection table not found: {path}")
    try:
        if path.suffix.lower() == ".json":
            data = json.loads(path.read_text(encoding="utf-8"))
        else:
            data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ConfigError(f"connection table {path} cannot be parsed: {exc}") from None
    return parse_table(data, str(path))


def validate(table: ConnectionTable, fmus: Mapping[str, Any]) -> None:
    """Check every connection against the FMUs' model descriptions.

    ``fmus`` maps each role to an object with ``variables`` (name -> fmpy ``ScalarVariable``) and
    ``label`` (e.g. :class:`hexapod_cosim.fmu.Fmu`). Raises :class:`ConfigError` naming the first
    unknown or mismatched variable.
    """
    fed: dict[str, Connection] = {}
    for conn in table:
        ctx = f"connection table {table.source}: {conn}"
        for role in (conn.src_role, conn.dst_role):
            if role not in fmus:
                raise ConfigError(f"{ctx}: unknown FMU role '{role}'; the FMUs given are {', '.join(sorted(fmus))}")
        src_fmu, dst_fmu = fmus[conn.src_role], fmus[conn.dst_role]
        src = _lookup(src_fmu, conn.src_name, ctx)
        dst = _lookup(dst_fmu, conn.dst_name, ctx)
        if src.causality != "output":
            raise ConfigError(
                f"{ctx}: '{conn.src_name}' is a {src.causality} of the {src_fmu.label} FMU, not an output"
            )
        if dst.causality != "input":
            raise ConfigError(f"{ctx}: '{conn.dst_name}' is a {dst.causality} of the {dst_fmu.label} FMU, not an input")
        if src.type != dst.type:
            raise ConfigError(f"{ctx}: type mismatch, {src.type} output feeds {dst.type} input")
        if conn.destination in fed:
            raise ConfigError(f"{ctx}: input already fed by {fed[conn.destination]}")
        fed[conn.destination] = conn


def _lookup(fmu, name: str, ctx: str):
    variables = fmu.variables
    if name in variables:
        return variables[name]
    import difflib

    close = difflib.get_close_matches(name, list(variables), n=3, cutoff=0.6)
    hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
    raise ConfigError(f"{ctx}: unknown variable '{name}' in the {fmu.label} FMU{hint}")
