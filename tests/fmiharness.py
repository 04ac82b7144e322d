"""An fmpy FMU2Slave with a recording logger: the low-level harness of the FMI tests
(tests/test_fmi_misuse.py, tests/test_fmi_interop.py)."""

from __future__ import annotations

import itertools
import shutil
from ctypes import byref

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    defaultCallbacks,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2Error,
)
from fmpy.logging import addLoggerProxy

# fmpy's native proxy (needed to format the variadic message) forwards to ONE process-wide
# Python function, so all instances share this logger, which files messages by instance name.
_RECORDS: dict[str, list] = {}
_COUNT = itertools.count()


def _record(env, instance, status, category, message):
    sink = _RECORDS.setdefault(instance.decode(errors="replace"), [])
    sink.append((status, category.decode(errors="replace"), message.decode(errors="replace")))


_LOGGER = fmi2CallbackLoggerTYPE(_record)


class LoggedSlave:
    """An FMU2Slave whose logger records (status, category, message) tuples."""

    def __init__(self, path, guid=None, instance="misuse"):
        instance = f"{instance}{next(_COUNT)}"
        self.path = path
        self.md = read_model_description(str(path))
        self.unzipdir = extract(str(path))
        self.slave = FMU2Slave(
            guid=self.md.guid if guid is None else guid,
            unzipDirectory=self.unzipdir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance,
        )
        self.messages: list[tuple[int, str, str]] = _RECORDS.setdefault(instance, [])
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = _LOGGER
        self.callbacks.allocateMemory = defaultCallbacks.allocateMemory
        self.callbacks.freeMemory = defaultCallbacks.freeMemory
        self.instantiated = False

    def instantiate(self):
        addLoggerProxy(byref(self.callbacks))  # (re)claims the proxy, see above
        self.slave.instantiate(callbacks=self.callbacks)
        self.instantiated = True

    def initialize(self, stop=None, parameters=None):
        self.slave.setupExperiment(startTime=0.0, stopTime=stop)
        for name, value in (parameters or {}).items():
            self.slave.setReal([self.vr(name)], [value])
        self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()

    def var(self, name):
        return next(v for v in self.md.modelVariables if v.name == name)

    def vr(self, name):
        return self.var(name).valueReference

    def first(self, causality, kind="Real"):
        return next(v for v in self.md.modelVariables if v.causality == causality and v.type == kind)

    def expect_error(self, call, *args):
        """Run ``call(*args)``; assert it failed with fmi2Error and logged an error message."""
        before = len(self.messages)
        with pytest.raises(FMICallException) as info:
            call(*args)
        assert info.value.status == fmi2Error, f"status {info.value.status}, expected fmi2Error (3)"
        new = self.messages[before:]
        assert new, f"{info.value.function} returned an error but logged no message"
        assert any(status >= fmi2Error for status, _, _ in new), new
        return new

    def close(self):
        if self.instantiated:
            self.slave.freeInstance()
        else:
            self.slave.freeLibrary()
        shutil.rmtree(self.unzipdir, ignore_errors=True)
