"""A fixed-step FMI 2.0 Co-Simulation master (Jacobi or Gauss-Seidel scheme).

Sequence of FMI calls, for every FMU (the roles in the order given):

1. ``fmi2Instantiate`` (with a logger that keeps the FMU's messages),
2. ``fmi2Set<Type>`` of the parameters (typed by the model description),
3. ``fmi2SetupExperiment(tStart, tStop)``, ``fmi2EnterInitializationMode``,
   ``fmi2ExitInitializationMode``,
4. the loop over the communication points ``t_k = t_start + k*h``, ``k = 0 .. N-1``:

   a. read **all** outputs of **all** FMUs at ``t_k`` (they are also the recorded row ``k``),
   b. set **all** connected inputs from those values (quantised where asked),
   c. ``fmi2DoStep(t_k, t_{k+1} - t_k)`` on every FMU,

5. read and record the outputs at ``t_N``, ``fmi2Terminate``, ``fmi2FreeInstance``.

This is the *Jacobi* (parallel) scheme: during the step ``[t_k, t_{k+1}]`` every FMU sees only
values that the other FMUs produced at ``t_k`` -- no FMU sees a value of the same step, and the
result does not depend on the order in which the FMUs are stepped. For the hexapod loop it means
that the currents the plant applies during ``[t_k, t_{k+1}]`` are the controller's outputs at
``t_k``, which the controller computed in its step ``[t_{k-1}, t_k]`` from the angles at
``t_{k-1}``: one communication step of computation delay, as in a digital controller that
writes its output one sample after it read the sensors. The communication points are computed as
``t_start + k*h`` (as :func:`fmpy.simulate_fmu` does), not by summing ``h``, so that no error
accumulates over a long run.

FMI leaves the coupling scheme to the importer, and the closed loop is chaotic at the millimetre
level, so a statement about it should hold under every scheme an importer may use. With
``scheme="gauss-seidel"`` (and ``order``, default the roles' order) step 4 becomes sequential:
for each FMU in ``order``, set its inputs from the newest values (the outputs at ``t_{k+1}`` of
the FMUs already stepped, at ``t_k`` of the others), ``fmi2DoStep``, then read its outputs.
Plant first, the controller sees the angles at ``t_{k+1}`` (no computation delay); controller
first, the plant sees the currents computed in the same step.

Every output of every FMU is recorded (column ``"<role>.<name>"``, plus ``"time"``) into a numpy
structured array of ``float64``; Integer and Boolean outputs are stored as their numeric values.

The step loop costs little beside the FMUs' own work: per step and FMU it makes one
``fmi2Set<Type>`` per type of its inputs, ``fmi2DoStep`` and one ``fmi2Get<Type>`` per type of
its outputs (FMI 2.0 has no call for several types: the hexapod controller's Real, Integer and
Boolean outputs take three gets), each a prepared call of :class:`~hexapod_cosim.fmu.Fmu` with
value-reference and value arrays allocated before the loop. The Real outputs are written by the
FMU straight into the master's working row, the inputs are gathered from it (and quantised,
where asked, by one vectorised :class:`~hexapod_cosim.quantize.Quantizer` per buffer), and each
recorded row is one gather from it into the preallocated result.
"""

from __future__ import annotations

import ctypes
import math
import sys
import time as _time
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from fmpy.fmi2 import fmi2Real

from . import connections as _conn
from .errors import ConfigError, CosimError
from .fmu import Fmu, ValueBuffer, claim_logger
from .quantize import Quantization, Quantizer, resolve
from .table import write_csv

#: The coupling schemes :meth:`Master.run` knows.
SCHEMES = ("jacobi", "gauss-seidel")

#: On a terminal, a run of more than this many communication steps shows its progress bar at once;
PROGRESS_MIN_STEPS = 20_000
#: a shorter one only once it has taken this long (wall-clock seconds).
PROGRESS_DELAY_S = 2.0
#: The progress bar is updated once per this many communication steps.
PROGRESS_CHUNK = 256


@dataclass
class CosimResult:
    """What :func:`run_cosimulation` returns.

    Attributes:
        data: structured array, one row per communication point; fields ``"time"`` (s) and
            ``"<role>.<output name>"`` for every output of every FMU.
        step: the communication step (s).
        start_time, stop_time: the simulated interval (s).
        parameters: the parameters that were set, per role (typed values).
        quantize: connection (as text) -> the quantisation applied to it.
        wall_time: wall-clock duration of the run (s).
        start_values: the start values of every parameter of every FMU (role -> name -> value)
            from the model descriptions (e.g. the controller's ``gait.stride``).
    """

    data: np.ndarray
    step: float
    start_time: float
    stop_time: float
    parameters: dict[str, dict[str, Any]] = field(default_factory=dict)
    quantize: dict[str, Quantization] = field(default_factory=dict)
    wall_time: float = 0.0
    start_values: dict[str, dict[str, Any]] = field(default_factory=dict)

    @property
    def columns(self) -> list[str]:
        return list(self.data.dtype.names)

    @property
    def time(self) -> np.ndarray:
        return self.data["time"]

    def __getitem__(self, column: str) -> np.ndarray:
        try:
            return self.data[column]
        except (KeyError, ValueError):
            raise KeyError(f"no column '{column}' in the result") from None

    def parameter(self, qualified: str) -> Any:
        """The value a parameter had in the run: the one set, else its start value."""
        role, name = _conn.split_qualified(qualified, self.start_values)
        if name in self.parameters.get(role, {}):
            return self.parameters[role][name]
        return self.start_values[role][name]

    def write_csv(self, path: str | Path) -> Path:
        return write_csv(self.data, path)


def _check_range(var, value, label: str) -> None:
    """Reject a value outside the variable's [min, max] of the model description."""
    if var.type not in ("Real", "Integer"):
        return
    low = var.min if var.min is not None else getattr(var.declaredType, "min", None)
    high = var.max if var.max is not None else getattr(var.declaredType, "max", None)
    if low is not None and value < float(low) or high is not None and value > float(high):
        raise ConfigError(
            f"{label} = {value} is outside its range [{low if low is not None else '-inf'}, "
            f"{high if high is not None else 'inf'}]"
        )


def normalize_parameters(parameters: Mapping[str, Any] | None, roles: Iterable[str]) -> dict[str, dict[str, Any]]:
    """Accept ``{"plant": {"contact.friction": 0.35}}`` and/or flat ``{"plant.contact.friction":
    0.35}``; return the nested form. Raises :class:`ConfigError` for an unknown role."""
    roles = set(roles)
    nested: dict[str, dict[str, Any]] = {role: {} for role in roles}
    for key, value in (parameters or {}).items():
        if key in roles and isinstance(value, Mapping):
            nested[key].update(value)
        else:
            role, name = _conn.split_qualified(key, roles, context="parameter")
            nested[role][name] = value
    return nested


class Master:
    """The co-simulation of several FMUs joined by a connection table.

    Args:
        fmus: role -> path of the ``.fmu`` (e.g. ``{"plant": ..., "controller": ...}``), or an
            :class:`~hexapod_cosim.fmu.Fmu` loaded for that role (a subclass may change what a
            call does, e.g. ``scripts/mujoco_plant.py``); the master owns and closes it. The FMUs
            are stepped in this order (irrelevant for the result, see the module doc).
        connections: a :class:`~hexapod_cosim.connections.ConnectionTable`, a path to one, or
            ``None`` for the hexapod table shipped with the package.
        parameters: values to set before initialisation, ``{role: {name: value}}`` or flat
            ``{"role.name": value}``; strings are converted by the variable's type.
        quantize: quantisation of exchanged values (see :mod:`hexapod_cosim.quantize`).

    Construction loads the FMUs and validates every name (connections, parameters, quantisation
    selectors); nothing is instantiated until :meth:`initialize`. Use as a context manager or call
    :meth:`close`.
    """

    def __init__(
        self,
        fmus: Mapping[str, str | Path | Fmu],
        connections: _conn.ConnectionTable | str | Path | None = None,
        parameters: Mapping[str, Any] | None = None,
        quantize: Mapping[str, Any] | None = None,
    ):
        if not fmus:
            raise ConfigError("no FMU given")
        self.table = connections if isinstance(connections, _conn.ConnectionTable) else _conn.load_table(connections)
        self.fmus: dict[str, Fmu] = {}
        try:
            for role, fmu in fmus.items():
                if isinstance(fmu, Fmu):
                    if fmu.role != role:
                        raise ConfigError(f"the {fmu.label} FMU was given for the role '{role}'")
                    self.fmus[role] = fmu
                else:
                    self.fmus[role] = Fmu(fmu, role)
            _conn.validate(self.table, self.fmus)
            self.parameters = self._check_parameters(normalize_parameters(parameters, self.fmus))
            self._build_exchange(quantize)
        except BaseException:
            self.close()
            for fmu in fmus.values():  # the loaded FMUs given, also those not taken
                if isinstance(fmu, Fmu):
                    fmu.close()
            raise
        self.time: float | None = None

    # -- set-up ----------------------------------------------------------------------------------

    def _check_parameters(self, nested: dict[str, dict[str, Any]]) -> dict[str, dict[str, Any]]:
        from .fmu import coerce_value

        typed: dict[str, dict[str, Any]] = {}
        for role, values in nested.items():
            fmu = self.fmus[role]
            typed[role] = {}
            for name, value in values.items():
                var = fmu.variable(name, context="parameter setting")
                if var.causality not in ("parameter", "input") or var.variability == "constant":
                    raise ConfigError(
                        f"'{role}.{name}' is a {var.variability} {var.causality} of the "
                        f"{fmu.label} FMU and cannot be set"
                    )
                typed[role][name] = coerce_value(var, value, fmu.label)
                _check_range(var, typed[role][name], f"'{role}.{name}'")
        return typed

    def _build_exchange(self, quantize) -> None:
        # Columns: time, then every output of every FMU in model-description order.
        self.columns = ["time"]
        col_of: dict[str, int] = {}
        groups: list[tuple[Fmu, str, list[str]]] = []  # the outputs of one FMU and type
        for role, fmu in self.fmus.items():
            outputs = [n for n in fmu.names("output") if fmu.variables[n].type != "String"]
            first = len(self.columns)
            for offset, name in enumerate(outputs):
                col_of[f"{role}.{name}"] = first + offset
            self.columns += [f"{role}.{n}" for n in outputs]
            for kind in ("Real", "Integer", "Boolean"):
                names = [n for n in outputs if fmu.variables[n].type == kind]
                if names:
                    groups.append((fmu, kind, names))

        # The working row ("slots"): one float64 per column holding the newest output values,
        # those of one FMU and type side by side (slot 0, the time's, stays unused). fmi2GetReal
        # writes straight into it; an Integer/Boolean get is copied into it; the inputs are
        # gathered from it; a recorded row is one gather from it into the column order.
        width = len(self.columns)
        self._slots_c = (fmi2Real * width)()
        self._slots = np.ctypeslib.as_array(self._slots_c)
        self._slot_of_column = np.zeros(width, dtype=np.intp)
        #: (fmu, buffer, slots to copy an Integer/Boolean buffer into, or None for Real)
        self._outputs: list[tuple[Fmu, ValueBuffer, np.ndarray | None]] = []
        slot = 1
        for fmu, kind, names in groups:
            n = len(names)
            self._slot_of_column[[col_of[f"{fmu.role}.{name}"] for name in names]] = np.arange(slot, slot + n)
            if kind == "Real":
                storage = (fmi2Real * n).from_buffer(self._slots_c, slot * ctypes.sizeof(fmi2Real))
                self._outputs.append((fmu, fmu.buffer(names, kind, storage), None))
            else:
                self._outputs.append((fmu, fmu.buffer(names, kind), self._slots[slot : slot + n]))
            slot += n

        types = [self.fmus[c.src_role].variables[c.src_name].type for c in self.table]
        self.quantization = resolve(quantize, self.table.connections, types)

        # Inputs: per destination FMU and type, a gather from the slots (quantised where asked).
        #: (fmu, buffer, source slots, quantiser or None)
        self._inputs: list[tuple[Fmu, ValueBuffer, np.ndarray, Quantizer | None]] = []
        for role, fmu in self.fmus.items():
            for kind in ("Real", "Integer", "Boolean"):
                conns = [
                    (k, c)
                    for k, c in enumerate(self.table)
                    if c.dst_role == role and fmu.variables[c.dst_name].type == kind
                ]
                if not conns:
                    continue
                buf = fmu.buffer([c.dst_name for _, c in conns], kind)
                src = self._slot_of_column[[col_of[c.source] for _, c in conns]]
                quant = [(j, self.quantization[k]) for j, (k, _) in enumerate(conns) if k in self.quantization]
                quantizer = Quantizer([j for j, _ in quant], [q for _, q in quant], buf.n) if quant else None
                self._inputs.append((fmu, buf, src, quantizer))

    def default_step(self) -> float:
        """The communication step (s) the connection table names (e.g. the value of
        ``controller.control.period``, as set or as its start value)."""
        ref = self.table.default_step
        if ref is None:
            raise ConfigError(f"no communication step given and the connection table {self.table.source} names none")
        if isinstance(ref, (int, float)):
            return float(ref)
        role, name = _conn.split_qualified(ref, self.fmus, context=f"{self.table.source}, master.step")
        if name in self.parameters.get(role, {}):
            value = self.parameters[role][name]
        else:
            value = self.fmus[role].start_value(name)
        if not isinstance(value, (int, float)) or isinstance(value, bool) or not value > 0:
            raise ConfigError(f"the default step '{ref}' = {value!r} is not a positive number")
        return float(value)

    def start_values(self) -> dict[str, dict[str, Any]]:
        """role -> parameter name -> start value (typed) from the model descriptions."""
        return {role: {n: fmu.start_value(n) for n in fmu.names("parameter")} for role, fmu in self.fmus.items()}

    # -- running ---------------------------------------------------------------------------------

    def initialize(self, start_time: float = 0.0, stop_time: float | None = None) -> None:
        """Instantiate, set parameters, set up the experiment and initialise every FMU."""
        for role, fmu in self.fmus.items():
            fmu.instantiate()
            fmu.set(self.parameters.get(role, {}))
            fmu.setup_experiment(start_time, stop_time)
            fmu.enter_initialization_mode()
            fmu.exit_initialization_mode()
        self.time = float(start_time)

    def _prepare(self) -> dict[Fmu, tuple[list, Any, list]]:
        """The prepared calls of the step loop, per FMU: (input setters, stepper, output
        getters), each a call without arguments but the stepper's ``(time, h)``: one
        ``fmi2Set<Type>`` / ``fmi2Get<Type>`` per FMU and type (FMI 2.0 has no call for
        several types). The FMUs must be instantiated."""
        plan: dict[Fmu, tuple[list, Any, list]] = {fmu: ([], fmu.stepper(), []) for fmu in self.fmus.values()}
        take = self._slots.take
        for fmu, buf, src, quantizer in self._inputs:
            plan[fmu][0].append(_input_call(take, fmu.writer(buf), buf, src, quantizer))
        for fmu, buf, dst in self._outputs:
            read = fmu.reader(buf)
            plan[fmu][2].append(read if dst is None else _copying_call(read, buf.values, dst))
        return plan

    def _record(self, row: np.ndarray) -> None:
        """Copy the slots into ``row`` (column order; the time column is not written)."""
        self._slots.take(self._slot_of_column, None, row, "clip")

    def _check_finite(self, row: np.ndarray) -> None:
        bad = ~np.isfinite(row)
        if bad.any():
            names = [self.columns[i] for i in np.flatnonzero(bad)]
            role = names[0].partition(".")[0]
            raise CosimError(
                self.fmus[role].label,
                "fmi2GetReal",
                None,
                self.fmus[role].new_messages(),
                time=self.time,
                detail="non-finite output(s): " + ", ".join(n.partition(".")[2] for n in names[:6]),
            )

    def _order(self, order: Iterable[str] | None) -> list[Fmu]:
        roles = list(self.fmus) if order is None else list(order)
        if sorted(roles) != sorted(self.fmus):
            raise ConfigError(
                f"the Gauss-Seidel order {', '.join(roles)} must name each FMU once: {', '.join(self.fmus)}"
            )
        return [self.fmus[r] for r in roles]

    def run(
        self,
        stop_time: float,
        step: float | None = None,
        start_time: float = 0.0,
        progress: bool | None = None,
        scheme: str = "jacobi",
        order: Iterable[str] | None = None,
    ) -> CosimResult:
        """Initialise and run from ``start_time`` to ``stop_time`` (s) with the fixed
        communication step ``step`` (s; default :meth:`default_step`), coupled by ``scheme``
        (``"jacobi"`` or ``"gauss-seidel"`` in ``order``, a sequence of roles).

        ``progress``: ``True``/``False`` forces the tqdm bar on/off; ``None`` shows it only when
        stderr is a terminal, and then at once for runs of more than :data:`PROGRESS_MIN_STEPS`
        steps, else once the run has taken :data:`PROGRESS_DELAY_S` seconds of wall time.
        """
        h = self.default_step() if step is None else float(step)
        if not (math.isfinite(h) and h > 0):
            raise ConfigError(f"the communication step must be a positive number of seconds, got {step}")
        span = float(stop_time) - float(start_time)
        if not (math.isfinite(span) and span > 0):
            raise ConfigError(f"the stop time {stop_time} s must be after the start time {start_time} s")
        if scheme not in SCHEMES:
            raise ConfigError(f"unknown coupling scheme '{scheme}' (known: {', '.join(SCHEMES)})")
        sequence = self._order(order) if scheme == "gauss-seidel" else None
        n_steps = round(span / h)
        if n_steps < 1 or abs(n_steps * h - span) > 1e-9 * max(1.0, abs(span)):
            raise ConfigError(f"the simulated time {span:g} s is not a whole number of communication steps of {h:g} s")

        claim_logger()
        wall0 = _time.perf_counter()
        rows = np.empty((n_steps + 1, len(self.columns)), dtype=np.float64)
        self.initialize(start_time, float(stop_time))
        plan = self._prepare()
        sets = [call for fmu in self.fmus.values() for call in plan[fmu][0]]
        steps = [plan[fmu][1] for fmu in self.fmus.values()]
        gets = [call for fmu in self.fmus.values() for call in plan[fmu][2]]
        # Gauss-Seidel: per FMU in order, its inputs from the newest values, its step, its outputs
        chain = None if sequence is None else [plan[fmu] for fmu in sequence]

        for get in gets:
            get()
        self._record(rows[0])
        rows[0, 0] = self.time
        self._check_finite(rows[0])

        from tqdm import tqdm

        enabled = sys.stderr.isatty() if progress is None else bool(progress)
        delay = PROGRESS_DELAY_S if progress is None and n_steps <= PROGRESS_MIN_STEPS else 0.0
        bar = tqdm(
            total=n_steps,
            disable=not enabled,
            delay=delay,
            unit="step",
            desc="co-simulation",
            leave=False,
            file=sys.stderr,
        )
        # Per step only the prepared calls, one gather to record the row and one dot product to
        # test it (a non-finite value, or one over 1e154, makes it non-finite; _check_finite
        # then decides); the bar is updated once per PROGRESS_CHUNK steps and the time column
        # written after the loop.
        slots = self._slots
        dot = slots.dot
        record = slots.take
        slot_of_column = self._slot_of_column
        isfinite = math.isfinite
        k = 0
        t_next = start_time + 0 * h
        try:
            for first in range(0, n_steps, PROGRESS_CHUNK):
                last = min(first + PROGRESS_CHUNK, n_steps)
                for k in range(first, last):
                    t_now = t_next
                    t_next = start_time + (k + 1) * h
                    h_k = t_next - t_now
                    if chain is None:
                        for set_inputs in sets:
                            set_inputs()
                        for do_step in steps:
                            do_step(t_now, h_k)
                        for get in gets:
                            get()
                    else:
                        for fmu_sets, do_step, fmu_gets in chain:
                            for set_inputs in fmu_sets:
                                set_inputs()
                            do_step(t_now, h_k)
                            for get in fmu_gets:
                                get()
                    row = rows[k + 1]
                    record(slot_of_column, None, row, "clip")
                    if not isfinite(dot(slots)):
                        self.time = t_next
                        self._check_finite(row)
                bar.update(last - first)
        except CosimError as exc:
            _write_times(rows[: k + 1], start_time, h)
            exc.partial = self._structured(rows[: k + 1])
            raise
        finally:
            bar.close()
        self.time = t_next
        _write_times(rows, start_time, h)
        for fmu in self.fmus.values():
            fmu.terminate()
        return CosimResult(
            data=self._structured(rows),
            step=h,
            start_time=float(start_time),
            stop_time=float(stop_time),
            parameters=self.parameters,
            quantize={str(self.table.connections[k]): q for k, q in self.quantization.items()},
            wall_time=_time.perf_counter() - wall0,
            start_values=self.start_values(),
        )

    def _structured(self, rows: np.ndarray) -> np.ndarray:
        dtype = np.dtype([(name, np.float64) for name in self.columns])
        return np.ascontiguousarray(rows).view(dtype).reshape(rows.shape[0])

    # -- teardown --------------------------------------------------------------------------------

    def close(self) -> None:
        for fmu in self.fmus.values():
            fmu.close()

    def __enter__(self) -> Master:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _input_call(take, write, buf: ValueBuffer, src: np.ndarray, quantizer: Quantizer | None):
    """Gather ``buf``'s values from the master's slots (``take`` = the slots' ``take``),
    quantise them if asked, round them for an Integer/Boolean input, then ``write()``."""
    values = buf.values
    if buf.kind == "Real":
        if quantizer is None:

            def call() -> None:
                take(src, None, values, "clip")
                write()

        else:

            def call() -> None:
                take(src, None, values, "clip")
                quantizer(values)
                write()

        return call

    gathered = np.empty(buf.n)

    def call() -> None:
        take(src, None, gathered, "clip")
        if quantizer is not None:
            quantizer(gathered)
        np.rint(gathered, out=gathered)
        values[...] = gathered
        write()

    return call


def _copying_call(read, values: np.ndarray, dst: np.ndarray):
    """``read()``, then copy the (Integer/Boolean) ``values`` into the slots ``dst``."""

    def call() -> None:
        read()
        dst[...] = values

    return call


def _write_times(rows: np.ndarray, start_time: float, h: float) -> None:
    """The time column of rows 1.. : ``start_time + k h``, the communication points as the
    loop computes them (row 0 holds the start time already)."""
    if len(rows) > 1:
        rows[1:, 0] = start_time + np.arange(1, len(rows)) * h


def run_cosimulation(
    fmus: Mapping[str, str | Path | Fmu],
    stop_time: float,
    step: float | None = None,
    start_time: float = 0.0,
    parameters: Mapping[str, Any] | None = None,
    connections: _conn.ConnectionTable | str | Path | None = None,
    quantize: Mapping[str, Any] | None = None,
    progress: bool | None = None,
    output: str | Path | None = None,
    check=None,
    scheme: str = "jacobi",
    order: Iterable[str] | None = None,
) -> CosimResult:
    """Run one co-simulation and return its :class:`CosimResult`.

    Example::

        result = run_cosimulation(
            {"plant": "build/fmu/HexapodPlant.fmu", "controller": "build/fmu/HexapodController.fmu"},
            stop_time=40.0,
            parameters={"controller": {"control.mode": 1}, "plant.contact.friction": 0.35},
            quantize={"plant.body.pitch": 0.001},
            output="build/run.csv",
        )
        result["plant.body.y"]     # numpy array, m

    ``scheme``, ``order``: the coupling (see the module's documentation).
    ``output``: also write the result as CSV to this path.
    ``check``: called with the :class:`Master` once its FMUs are loaded and its parameters
    checked, before anything runs; it may raise :class:`ConfigError` (e.g.
    :func:`hexapod_cosim.scenario.check_bump_in_run`).
    Raises :class:`ConfigError` for bad input and :class:`CosimError` when an FMI call fails.
    """
    with Master(fmus, connections, parameters, quantize) as master:
        if check is not None:
            check(master)
        result = master.run(stop_time, step, start_time, progress, scheme, order)
    if output is not None:
        result.write_csv(output)
    return result
