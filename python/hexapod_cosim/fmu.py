"""One FMI 2.0 Co-Simulation FMU, as the master uses it.

:class:`Fmu` wraps :class:`fmpy.fmi2.FMU2Slave`:

* it checks the file, reads ``modelDescription.xml`` (:func:`fmpy.read_model_description`) and
  extracts the archive (:func:`fmpy.extract`) into a temporary folder that :meth:`Fmu.close`
  removes again;
* it instantiates the slave with its *own* callback structure whose logger stores every message
  the FMU logs (:attr:`Fmu.log`), so that a failing call can be reported with the FMU's reason;
* every FMI call checks the returned ``fmi2Status``: anything but ``fmi2OK`` raises a
  :class:`~hexapod_cosim.errors.CosimError` naming the FMU, the call and the messages logged during
  the call;
* values are set and read by name, typed by the model description (Real/Integer/Boolean), and
  through pre-allocated :class:`ValueBuffer` objects for the per-step exchange;
* for the master's step loop, :meth:`Fmu.reader`, :meth:`Fmu.writer` and :meth:`Fmu.stepper`
  return *prepared calls*: the FMI function of the FMU's shared library, bound once with its
  FMI 2.0 signature (``argtypes``/``restype``, :meth:`Fmu.c_function`), called with arguments
  fixed in advance -- no name lookup, string formatting or fmpy wrapper per call. Their error
  report is the same :class:`~hexapod_cosim.errors.CosimError` as that of the other calls; the
  messages are read only when a call does not return ``fmi2OK``.

About the logger: an FMI 2.0 logger is a C variadic function (``message`` is a printf format).
ctypes cannot receive variadic arguments, so fmpy ships a small native proxy
(``fmpy.logging.addLoggerProxy``) that formats the message and forwards it to *one* process-wide
Python function. This module therefore registers a single dispatcher (:func:`_dispatch_log`) and
tells the FMUs apart by the ``componentEnvironment`` pointer each instance receives (a small
integer key), falling back to the instance name. Messages of FMUs that are not managed here (e.g.
those run by :func:`fmpy.simulate_fmu` without a logger) are printed like fmpy's default logger.
Because the proxy target is global, fmpy code that installs its own logger redirects it;
:func:`claim_logger` (called on every :meth:`Fmu.instantiate`) takes it back.
"""

from __future__ import annotations

import ctypes
import itertools
import math
import re
import shutil
import sys
import tempfile
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    defaultCallbacks,
    fmi2Boolean,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2Component,
    fmi2CoSimulation,
    fmi2False,
    fmi2Integer,
    fmi2Real,
    fmi2Status,
    fmi2String,
    fmi2True,
    fmi2ValueReference,
)

from .errors import ConfigError, CosimError, LogMessage, status_name

try:  # the native proxy that formats the variadic message (see the module docstring)
    from fmpy.logging import addLoggerProxy as _add_logger_proxy
except Exception:  # pragma: no cover - only on platforms fmpy ships no proxy for
    _add_logger_proxy = None

# --------------------------------------------------------------------------------------------
# Logger dispatch
# --------------------------------------------------------------------------------------------

_SINKS_BY_ENV: dict[int, list[LogMessage]] = {}
_SINKS_BY_NAME: dict[str, list[LogMessage]] = {}
_ENV_KEYS = itertools.count(1)


def _decode(raw: bytes | None) -> str:
    return "" if raw is None else raw.decode("utf-8", errors="replace")


def _dispatch_log(env, instance, status, category, message) -> None:
    """The one Python logger behind fmpy's native proxy; must never raise."""
    try:
        msg = LogMessage(_decode(instance), int(status), _decode(category), _decode(message))
        sink = _SINKS_BY_ENV.get(int(env or 0))
        if sink is None:
            sink = _SINKS_BY_NAME.get(msg.instance)
        if sink is None:
            print(f"[{status_name(msg.status).upper()}] {msg.message}", file=sys.stderr)
        else:
            sink.append(msg)
    except Exception:  # pragma: no cover - a callback must not propagate exceptions into C
        pass


_DISPATCH = fmi2CallbackLoggerTYPE(_dispatch_log)


def _make_callbacks(env_key: int) -> fmi2CallbackFunctions:
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = _DISPATCH
    callbacks.allocateMemory = defaultCallbacks.allocateMemory
    callbacks.freeMemory = defaultCallbacks.freeMemory
    callbacks.componentEnvironment = env_key
    if _add_logger_proxy is not None:
        _add_logger_proxy(ctypes.byref(callbacks))
    return callbacks


def claim_logger() -> None:
    """Point fmpy's process-wide native logger proxy at this module's dispatcher again."""
    _make_callbacks(0)


_ESCAPE = re.compile(r"##|#([ribs])(\d+)#")
_ESCAPE_TYPES = {"r": "Real", "i": "Integer", "b": "Boolean", "s": "String"}


class _LogSink(list):
    """The message list of one FMU; resolves value-reference escapes as messages arrive."""

    def __init__(self, resolve):
        super().__init__()
        self._resolve = resolve

    def append(self, msg: LogMessage) -> None:
        try:
            msg = LogMessage(msg.instance, msg.status, msg.category, self._resolve(msg.message))
        except Exception:  # pragma: no cover - keep the raw message
            pass
        super().append(msg)


# --------------------------------------------------------------------------------------------
# Values
# --------------------------------------------------------------------------------------------

_CTYPES = {"Real": fmi2Real, "Integer": fmi2Integer, "Boolean": fmi2Boolean}
_NUMPY = {"Real": np.float64, "Integer": np.int32, "Boolean": np.int32}
_TRUE = {"1", "true", "yes", "on"}
_FALSE = {"0", "false", "no", "off"}


def coerce_value(var, value: Any, fmu_label: str = "") -> Any:
    """Convert ``value`` (a Python value or a string from the command line) to the FMI type of
    the scalar variable ``var`` (an fmpy ``ScalarVariable``). Raises :class:`ConfigError`."""
    where = f"{fmu_label} variable '{var.name}'" if fmu_label else f"variable '{var.name}'"
    kind = var.type
    try:
        if kind == "Real":
            if isinstance(value, bool):
                raise ValueError
            result = float(value)
            if math.isnan(result):
                raise ValueError
            return result
        if kind == "Integer":
            if isinstance(value, bool):
                raise ValueError
            if isinstance(value, str):
                return int(value.strip(), 10)
            if isinstance(value, float) and not value.is_integer():
                raise ValueError
            return int(value)
        if kind == "Boolean":
            if isinstance(value, bool):
                return value
            if isinstance(value, int) and value in (0, 1):
                return bool(value)
            if isinstance(value, str):
                text = value.strip().lower()
                if text in _TRUE:
                    return True
                if text in _FALSE:
                    return False
            raise ValueError
        if kind == "String":
            return str(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{where} is {kind}; cannot use the value {value!r}") from None
    raise ConfigError(f"{where} has the unsupported type {kind}")


class ValueBuffer:
    """Pre-allocated value references and values of one type, for fast repeated get/set.

    ``values`` is a numpy view on the ctypes array handed to the FMU. ``storage``, if given, is
    that ctypes array (of the type's C type and of length ``len(vrs)``), e.g. a slice of a larger
    array that the FMU then fills in place; by default the buffer allocates its own.
    """

    def __init__(self, kind: str, vrs: Iterable[int], storage: ctypes.Array | None = None):
        vrs = list(vrs)
        self.kind = kind
        self.n = len(vrs)
        self.vr = (fmi2ValueReference * self.n)(*vrs)
        if storage is None:
            storage = (_CTYPES[kind] * self.n)()
        elif not (isinstance(storage, ctypes.Array) and storage._type_ is _CTYPES[kind] and len(storage) == self.n):
            raise TypeError(
                f"storage of a {kind} buffer of {self.n} values must be a ctypes array of "
                f"{self.n} {_CTYPES[kind].__name__}, got {storage!r}"
            )
        self._c_values = storage
        self.values = np.ctypeslib.as_array(self._c_values) if self.n else np.zeros(0, _NUMPY[kind])


#: FMI 2.0 signatures (fmi2FunctionTypes.h) of the functions :meth:`Fmu.c_function` binds.
_VALUE_ARGS = {
    kind: (fmi2Component, ctypes.POINTER(fmi2ValueReference), ctypes.c_size_t, ctypes.POINTER(ctype))
    for kind, ctype in _CTYPES.items()
}
_SIGNATURES = {
    **{f"fmi2Get{kind}": args for kind, args in _VALUE_ARGS.items()},
    **{f"fmi2Set{kind}": args for kind, args in _VALUE_ARGS.items()},
    "fmi2DoStep": (fmi2Component, fmi2Real, fmi2Real, fmi2Boolean),
}


def _no_call() -> None:
    """The prepared call of an empty buffer: FMI needs no call for no values."""


# --------------------------------------------------------------------------------------------
# The FMU
# --------------------------------------------------------------------------------------------


class Fmu:
    """An FMI 2.0 Co-Simulation FMU under the master's control.

    Args:
        path: the ``.fmu`` file.
        role: its role in the co-simulation (``"plant"``, ``"controller"``); also the default
            instance name.
        instance_name: ``instanceName`` passed to ``fmi2Instantiate`` (default: ``role``).
        guid: the GUID passed to ``fmi2Instantiate``; default: the one of the model description
            (tests pass a wrong one on purpose).

    The instance is not created until :meth:`instantiate`. Use as a context manager or call
    :meth:`close` to free the instance and remove the extracted files.
    """

    def __init__(
        self,
        path: str | Path,
        role: str,
        instance_name: str | None = None,
        guid: str | None = None,
    ):
        self.path = Path(path)
        self.role = role
        if not self.path.is_file():
            raise ConfigError(f"{role} FMU not found: {self.path}")
        try:
            self.model_description = read_model_description(str(self.path), validate=False)
        except Exception as exc:
            raise ConfigError(f"{role} FMU {self.path} is not a readable FMU: {exc}") from None
        md = self.model_description
        if md.fmiVersion != "2.0":
            raise ConfigError(f"{role} FMU {self.path} is FMI {md.fmiVersion}, not FMI 2.0")
        if md.coSimulation is None:
            raise ConfigError(f"{role} FMU {self.path} has no Co-Simulation interface")
        self.label = f"{role} ({md.modelName})"
        self.variables = {v.name: v for v in md.modelVariables}
        self.log: list[LogMessage] = _LogSink(self._resolve_escapes)
        self._log_mark = 0
        self._env_key = next(_ENV_KEYS)
        self._c_functions: dict[str, Any] = {}
        self._callbacks = None
        self._instantiated = False
        self.time: float | None = None  # last communication point reached (s)
        self._unzipdir = tempfile.mkdtemp(prefix=f"hexapod-{role}-")
        try:
            extract(str(self.path), self._unzipdir)
            self.slave = FMU2Slave(
                guid=md.guid if guid is None else guid,
                unzipDirectory=self._unzipdir,
                modelIdentifier=md.coSimulation.modelIdentifier,
                instanceName=instance_name or role,
            )
        except Exception as exc:
            shutil.rmtree(self._unzipdir, ignore_errors=True)
            raise ConfigError(f"{role} FMU {self.path} cannot be loaded: {exc}") from None
        _SINKS_BY_ENV[self._env_key] = self.log
        _SINKS_BY_NAME[self.slave.instanceName] = self.log

    # -- context manager -----------------------------------------------------------------------

    def __enter__(self) -> Fmu:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"Fmu({self.label}, {self.path})"

    # -- variables -------------------------------------------------------------------------------

    def variable(self, name: str, context: str = ""):
        """The fmpy ``ScalarVariable`` called ``name``; :class:`ConfigError` if there is none."""
        try:
            return self.variables[name]
        except KeyError:
            hint = _close_names(name, self.variables)
            where = f" ({context})" if context else ""
            raise ConfigError(f"unknown variable '{name}' in the {self.label} FMU{where}" + hint) from None

    def names(self, causality: str) -> list[str]:
        """Names of the variables of one causality (``"output"``, ``"input"``, ``"parameter"``)
        in value-reference order of the model description."""
        return [v.name for v in self.model_description.modelVariables if v.causality == causality]

    def start_value(self, name: str) -> Any:
        """The start value of ``name`` in the model description, typed; ``None`` if it has none."""
        var = self.variable(name)
        if var.start is None:
            return None
        return coerce_value(var, var.start, self.label)

    # -- messages --------------------------------------------------------------------------------

    def new_messages(self) -> list[LogMessage]:
        """The messages logged since the previous call of this method (or of any checked FMI
        call, which consumes them for its error report)."""
        new = self.log[self._log_mark :]
        self._log_mark = len(self.log)
        return new

    def _resolve_escapes(self, text: str) -> str:
        """Replace the FMI 2.0 value-reference escapes ``#r12#`` (type r/i/b/s, value
        reference) by the variable's name and ``##`` by ``#``."""
        if "#" not in text:
            return text

        def name_of(match: re.Match) -> str:
            if match.group(0) == "##":
                return "#"
            kind = _ESCAPE_TYPES[match.group(1)]
            vr = int(match.group(2))
            for var in self.model_description.modelVariables:
                if var.type == kind and var.valueReference == vr:
                    return var.name
            return match.group(0)

        return _ESCAPE.sub(name_of, text)

    # -- checked FMI calls -----------------------------------------------------------------------

    def _call(self, name: str, *args, detail: str | None = None, time: float | None = None) -> None:
        self.new_messages()
        try:
            status = getattr(self.slave, name)(self.slave.component, *args)
        except FMICallException as exc:
            status = exc.status
        if status != 0:
            raise self._error(name, status, detail=detail, time=time)

    def _error(self, name: str, status: int, detail: str | None = None, time: float | None = None) -> CosimError:
        """The report of the call ``name`` that returned ``status``, with the messages the FMU
        logged during it and the time (default: :attr:`time`)."""
        return CosimError(
            self.label,
            name,
            status,
            self.new_messages(),
            time=self.time if time is None else time,
            detail=detail,
        )

    # -- prepared calls (the master's step loop) -----------------------------------------------

    def c_function(self, name: str):
        """The FMI function ``name`` of this FMU's shared library as a ctypes function with its
        FMI 2.0 ``argtypes`` and ``restype`` (``fmi2Status``), bound once per FMU.

        Only the functions of the step loop are known: ``fmi2Get<Type>``/``fmi2Set<Type>`` of
        Real, Integer and Boolean, and ``fmi2DoStep``.
        """
        fn = self._c_functions.get(name)
        if fn is None:
            if name not in _SIGNATURES:
                raise ValueError(f"no prepared call for {name}; known: {', '.join(_SIGNATURES)}")
            if self.slave is None:
                raise ConfigError(f"the {self.label} FMU is closed")
            prototype = ctypes.CFUNCTYPE(fmi2Status, *_SIGNATURES[name])
            try:
                fn = prototype((name, self.slave.dll))
            except AttributeError:
                raise ConfigError(f"the {self.label} FMU's library does not export {name}") from None
            self._c_functions[name] = fn
        return fn

    def _component(self):
        if not self._instantiated:
            raise ConfigError(f"the {self.label} FMU is not instantiated: no call can be prepared")
        return self.slave.component

    def _prepared(self, name: str, buf: ValueBuffer) -> Callable[[], None]:
        if not buf.n:
            return _no_call
        fn = self.c_function(name)
        component = self._component()
        vr, n, values = buf.vr, buf.n, buf._c_values
        log = self.log

        def call() -> None:
            self._log_mark = len(log)  # the report names only the messages of this call
            status = fn(component, vr, n, values)
            if status:
                raise self._error(name, status)

        return call

    def reader(self, buf: ValueBuffer) -> Callable[[], None]:
        """A prepared ``fmi2Get<Type>`` that fills ``buf.values`` from the FMU (as :meth:`read`,
        without returning them). The FMU must be instantiated."""
        return self._prepared(f"fmi2Get{buf.kind}", buf)

    def writer(self, buf: ValueBuffer) -> Callable[[], None]:
        """A prepared ``fmi2Set<Type>`` that sends ``buf.values`` to the FMU (as :meth:`write`)."""
        return self._prepared(f"fmi2Set{buf.kind}", buf)

    def stepper(self) -> Callable[[float, float], None]:
        """A prepared :meth:`do_step`: ``step(time, h)`` calls ``fmi2DoStep(time, h)`` and
        sets :attr:`time` to ``time + h``; the same report as :meth:`do_step` on failure."""
        fn = self.c_function("fmi2DoStep")
        component = self._component()
        log = self.log

        def step(time: float, h: float) -> None:
            self._log_mark = len(log)
            status = fn(component, time, h, fmi2True)
            if status:
                raise self._error("fmi2DoStep", status, detail=f"step {h:.6g} s", time=time)
            self.time = time + h

        return step

    def instantiate(self, logging_on: bool = False, visible: bool = False) -> None:
        """``fmi2Instantiate`` with this FMU's logger; :class:`CosimError` if it returns NULL."""
        self._callbacks = _make_callbacks(self._env_key)  # also re-claims the global proxy
        resource_uri = (Path(self._unzipdir) / "resources").as_uri()
        self.new_messages()
        component = self.slave.fmi2Instantiate(
            self.slave.instanceName.encode("utf-8"),
            fmi2CoSimulation,
            self.slave.guid.encode("utf-8"),
            resource_uri.encode("utf-8"),
            ctypes.byref(self._callbacks),
            fmi2True if visible else fmi2False,
            fmi2True if logging_on else fmi2False,
        )
        self.slave.callbacks = self._callbacks
        if not component:
            raise CosimError(self.label, "fmi2Instantiate", None, self.new_messages())
        self.slave.component = component
        self._instantiated = True

    def set_debug_logging(self, logging_on: bool, categories: Iterable[str] = ()) -> None:
        categories = list(categories)
        array = (fmi2String * len(categories))(*[c.encode("utf-8") for c in categories])
        self._call("fmi2SetDebugLogging", fmi2True if logging_on else fmi2False, len(categories), array)

    def setup_experiment(
        self, start_time: float = 0.0, stop_time: float | None = None, tolerance: float | None = None
    ) -> None:
        self._call(
            "fmi2SetupExperiment",
            fmi2False if tolerance is None else fmi2True,
            0.0 if tolerance is None else float(tolerance),
            float(start_time),
            fmi2False if stop_time is None else fmi2True,
            0.0 if stop_time is None else float(stop_time),
        )
        self.time = float(start_time)

    def enter_initialization_mode(self) -> None:
        self._call("fmi2EnterInitializationMode")

    def exit_initialization_mode(self) -> None:
        self._call("fmi2ExitInitializationMode")

    def do_step(self, time: float, step: float) -> None:
        """``fmi2DoStep(time, step)``; afterwards :attr:`time` is ``time + step``."""
        self._call("fmi2DoStep", float(time), float(step), fmi2True, detail=f"step {step:.6g} s", time=time)
        self.time = time + step

    def terminate(self) -> None:
        self._call("fmi2Terminate")

    def reset(self) -> None:
        self._call("fmi2Reset")

    # -- values ----------------------------------------------------------------------------------

    def buffer(self, names: Iterable[str], kind: str | None = None, storage: ctypes.Array | None = None) -> ValueBuffer:
        """A :class:`ValueBuffer` for ``names`` (all of one type, ``kind`` if given; values in
        ``storage`` if given, see :class:`ValueBuffer`)."""
        variables = [self.variable(n) for n in names]
        kinds = {v.type for v in variables} | ({kind} if kind else set())
        if len(kinds) > 1:
            raise ConfigError(f"{self.label}: a buffer needs variables of one type, got {kinds}")
        kind = kinds.pop() if kinds else (kind or "Real")
        return ValueBuffer(kind, [v.valueReference for v in variables], storage)

    def read(self, buf: ValueBuffer) -> np.ndarray:
        """Fill ``buf.values`` from the FMU (``fmi2Get<Type>``) and return it."""
        if buf.n:
            self._call(f"fmi2Get{buf.kind}", buf.vr, buf.n, buf._c_values)
        return buf.values

    def write(self, buf: ValueBuffer) -> None:
        """Send ``buf.values`` to the FMU (``fmi2Set<Type>``)."""
        if buf.n:
            self._call(f"fmi2Set{buf.kind}", buf.vr, buf.n, buf._c_values)

    def get(self, names: Iterable[str]) -> dict[str, Any]:
        """Current values of ``names`` (any types), as Python floats/ints/bools."""
        result = {}
        for name in names:
            var = self.variable(name)
            if var.type not in _CTYPES:
                raise ConfigError(f"{self.label}: variable '{name}' has unsupported type {var.type}")
            buf = ValueBuffer(var.type, [var.valueReference])
            value = self.read(buf)[0]
            result[name] = float(value) if var.type == "Real" else bool(value) if var.type == "Boolean" else int(value)
        return result

    def set(self, values: Mapping[str, Any], allow_inputs: bool = True) -> None:
        """Set variables by name, each typed by the model description.

        Only parameters (and, with ``allow_inputs``, inputs) may be set; a value is converted to
        the variable's type (strings as given on a command line are accepted).
        """
        for name, value in values.items():
            var = self.variable(name)
            allowed = ("parameter", "input") if allow_inputs else ("parameter",)
            if var.causality not in allowed or var.variability == "constant":
                raise ConfigError(
                    f"variable '{name}' of the {self.label} FMU is a {var.variability} "
                    f"{var.causality} and cannot be set"
                )
            typed = coerce_value(var, value, self.label)
            if var.type == "String":
                array = (fmi2String * 1)(typed.encode("utf-8"))
                self._call("fmi2SetString", (fmi2ValueReference * 1)(var.valueReference), 1, array)
                continue
            buf = ValueBuffer(var.type, [var.valueReference])
            buf.values[0] = typed
            self.write(buf)

    # -- teardown --------------------------------------------------------------------------------

    def close(self) -> None:
        """Free the instance (without status checks) and remove the extracted files. Prepared
        calls must not be used afterwards (the library is unloaded)."""
        slave = getattr(self, "slave", None)
        if slave is not None:
            try:
                if self._instantiated:
                    slave.fmi2FreeInstance(slave.component)
                    self._instantiated = False
                slave.freeLibrary()
            except Exception:
                pass
            self.slave = None
        self._c_functions.clear()  # they point into the unloaded library
        _SINKS_BY_ENV.pop(self._env_key, None)
        if _SINKS_BY_NAME.get(getattr(slave, "instanceName", None)) is self.log:
            del _SINKS_BY_NAME[slave.instanceName]
        shutil.rmtree(self._unzipdir, ignore_errors=True)


def _close_names(name: str, known: Iterable[str]) -> str:
    import difflib

    matches = difflib.get_close_matches(name, list(known), n=3, cutoff=0.6)
    return f"; did you mean {', '.join(repr(m) for m in matches)}?" if matches else ""
