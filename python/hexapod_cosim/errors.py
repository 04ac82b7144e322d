"""Exceptions of the co-simulation master.

Two kinds of failure are told apart:

* :class:`ConfigError` -- the user's input is wrong (a missing FMU file, an unknown variable in
  the connection table or in a parameter assignment, a bad scenario file, ...). Nothing has been
  simulated, or the run could not even start.
* :class:`CosimError` -- an FMI call returned a status other than ``fmi2OK``. It names the FMU
  (its role in the co-simulation and its model name), the FMI function and the status, and carries
  the messages the FMU logged through the logger callback (the last ones are usually the reason).

Both derive from :class:`HexapodCosimError`, which the command line catches to print a single line.
"""

from __future__ import annotations

from dataclasses import dataclass

#: Names of the FMI 2.0 status codes, indexed by the code.
STATUS_NAMES = ("OK", "Warning", "Discard", "Error", "Fatal", "Pending")


def status_name(status: int) -> str:
    """``fmi2Status`` code -> its name (``3`` -> ``"Error"``)."""
    if 0 <= status < len(STATUS_NAMES):
        return STATUS_NAMES[status]
    return f"illegal status {status}"


@dataclass(frozen=True)
class LogMessage:
    """One message an FMU sent through its ``fmi2CallbackLogger``."""

    instance: str
    status: int
    category: str
    message: str

    def __str__(self) -> str:
        return f"[{status_name(self.status)}] {self.category}: {self.message}"


class HexapodCosimError(Exception):
    """Base class of every error the package raises on purpose."""


class ConfigError(HexapodCosimError):
    """Bad input from the user: files, names, values, scenario or connection tables."""


class CosimError(HexapodCosimError):
    """An FMI call returned a status other than OK (or the FMU could not be instantiated).

    Attributes:
        fmu: role and model name, e.g. ``"plant (HexapodPlant)"``.
        call: the FMI function, e.g. ``"fmi2DoStep"``.
        status: the ``fmi2Status`` code returned (``None`` when the call returned a null instance).
        messages: the FMU's log messages collected since the previous FMI call of the master.
        time: the communication point at which the call was made (s), when known.
    """

    def __init__(
        self,
        fmu: str,
        call: str,
        status: int | None,
        messages: list[LogMessage] | None = None,
        time: float | None = None,
        detail: str | None = None,
    ):
        self.fmu = fmu
        self.call = call
        self.status = status
        self.messages = list(messages or [])
        self.time = time
        self.detail = detail
        super().__init__(self._format())

    def _format(self) -> str:
        what = "failed" if self.status is None else f"returned {status_name(self.status)}"
        text = f"{self.fmu}: {self.call} {what}"
        if self.time is not None:
            text += f" at t = {self.time:.6g} s"
        if self.detail:
            text += f" ({self.detail})"
        if self.messages:
            text += "; FMU log: " + " | ".join(m.message for m in self.messages[-5:])
        else:
            text += "; the FMU logged no message"
        return text
