"""The coupled system as an SSP 1.0 file (System Structure and Parameterization).

``write_ssp`` packs both FMUs under ``resources/`` and writes ``SystemStructure.ssd``: one
component per role, each with a connector per input and output of its FMU (typed from the model
description), the connections of the one connection table the master uses
(:mod:`hexapod_cosim.connections`, expanded and validated there), and a parameter binding per
component with its parameters' values (the start values, or those of a scenario).
``DefaultExperiment`` carries the scenario's times.

An SSP tool then runs the same system as ``hexapod_cosim``'s master. What differs in fmpy.ssp
(``fmpy.ssp.simulation.simulate_ssp``, measured in tests/test_fmi_interop.py): it starts every
connection at 0 for the first step (the controller's first sample sees zero angles and height),
and applies no parameter binding of the file (only a ParameterSet given to it). Patched to
start the connections from the outputs after initialisation, it is bit-identical to the master.
"""

from __future__ import annotations

import zipfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any
from xml.sax.saxutils import quoteattr

from . import connections as _conn
from .errors import ConfigError
from .fmu import Fmu

SSD = "http://ssp-standard.org/SSP1/SystemStructureDescription"
SSC = "http://ssp-standard.org/SSP1/SystemStructureCommon"
SSV = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"

_SSC_TYPE = {"Real": "Real", "Integer": "Integer", "Boolean": "Boolean", "String": "String"}


def _value_text(kind: str, value: Any) -> str:
    if kind == "Boolean":
        return "true" if value else "false"
    if kind == "Integer":
        return str(int(value))
    return repr(float(value))


def system_structure(
    fmus: Mapping[str, Fmu],
    table: _conn.ConnectionTable,
    parameters: Mapping[str, Mapping[str, Any]] | None = None,
    start: float = 0.0,
    stop: float | None = None,
    name: str = "Hexapod",
) -> str:
    """The text of ``SystemStructure.ssd`` for the FMUs (role -> loaded :class:`Fmu`)."""
    parameters = parameters or {}
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<ssd:SystemStructureDescription xmlns:ssd="{SSD}" xmlns:ssc="{SSC}" xmlns:ssv="{SSV}"',
        f'    version="1.0" name={quoteattr(name)} generationTool="hexapod_cosim">',
        f"  <ssd:System name={quoteattr(name)}>",
        "    <ssd:Elements>",
    ]
    for role, fmu in fmus.items():
        source = f"resources/{Path(fmu.path).name}"
        lines.append(
            f'      <ssd:Component name={quoteattr(role)} type="application/x-fmu-sharedlibrary" source={quoteattr(source)}>'
        )
        lines.append("        <ssd:Connectors>")
        for causality in ("input", "output"):
            for var_name in fmu.names(causality):
                var = fmu.variables[var_name]
                lines.append(
                    f'          <ssd:Connector name={quoteattr(var_name)} kind="{causality}">'
                    f"<ssc:{_SSC_TYPE[var.type]}/></ssd:Connector>"
                )
        lines.append("        </ssd:Connectors>")
        values = {n: fmu.start_value(n) for n in fmu.names("parameter")}
        values.update(parameters.get(role, {}))
        lines += [
            "        <ssd:ParameterBindings>",
            "          <ssd:ParameterBinding>",
            "            <ssd:ParameterValues>",
            f'              <ssv:ParameterSet version="1.0" name={quoteattr(role + " parameters")}>',
            "                <ssv:Parameters>",
        ]
        for var_name, value in values.items():
            kind = fmu.variables[var_name].type
            lines.append(
                f"                  <ssv:Parameter name={quoteattr(var_name)}><ssv:{kind} value="
                f"{quoteattr(_value_text(kind, value))}/></ssv:Parameter>"
            )
        lines += [
            "                </ssv:Parameters>",
            "              </ssv:ParameterSet>",
            "            </ssd:ParameterValues>",
            "          </ssd:ParameterBinding>",
            "        </ssd:ParameterBindings>",
            "      </ssd:Component>",
        ]
    lines += ["    </ssd:Elements>", "    <ssd:Connections>"]
    for c in table:
        lines.append(
            f"      <ssd:Connection startElement={quoteattr(c.src_role)} startConnector={quoteattr(c.src_name)} "
            f"endElement={quoteattr(c.dst_role)} endConnector={quoteattr(c.dst_name)}/>"
        )
    lines += ["    </ssd:Connections>", "  </ssd:System>"]
    stop_attr = f' stopTime="{stop!r}"' if stop is not None else ""
    lines += [f'  <ssd:DefaultExperiment startTime="{start!r}"{stop_attr}/>', "</ssd:SystemStructureDescription>", ""]
    return "\n".join(lines)


def write_ssp(
    out: str | Path,
    fmus: Mapping[str, str | Path],
    connections: _conn.ConnectionTable | str | Path | None = None,
    parameters: Mapping[str, Mapping[str, Any]] | None = None,
    start: float = 0.0,
    stop: float | None = None,
) -> Path:
    """Write the SSP of the FMUs (role -> path) joined by the connection table (default: the
    package's hexapod table) to ``out``; every name is validated first."""
    table = connections if isinstance(connections, _conn.ConnectionTable) else _conn.load_table(connections)
    loaded: dict[str, Fmu] = {}
    try:
        for role, path in fmus.items():
            loaded[role] = Fmu(path, role)
        _conn.validate(table, loaded)
        for role, values in (parameters or {}).items():
            if role not in loaded:
                raise ConfigError(f"parameters for unknown role '{role}'")
            for name in values:
                if loaded[role].variable(name, context="SSP parameter binding").causality != "parameter":
                    raise ConfigError(f"'{role}.{name}' is not a parameter")
        ssd = system_structure(loaded, table, parameters, start, stop)
    finally:
        for fmu in loaded.values():
            fmu.close()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(out.suffix + ".tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", ssd)
        for path in fmus.values():
            z.write(path, f"resources/{Path(path).name}")
    tmp.replace(out)
    return out
