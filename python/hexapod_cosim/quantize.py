"""Quantisation of exchanged values, as a fieldbus (CAN) transports them.

A CAN signal carries an integer ``raw``; the physical value is ``offset + resolution * raw``,
optionally limited to ``[min, max]``. To compare a run over the CAN bridge with a direct
co-simulation, the master can apply the same quantisation to the values it exchanges:

    q(x) = clip(offset + resolution * round((x - offset) / resolution), min, max)

``round`` is half away from zero (like Rust's ``f64::round``, what an encoder typically uses).

A quantisation specification maps a *selector* to a resolution or to a table::

    {"plant.body.pitch": 0.001,                        # source output, qualified by role
     "controller.leg[*].*.angle": 0.0005,              # destination input, '*' is a wildcard
     "body.height": {"resolution": 0.001, "min": 0.0, "max": 1.0},
     "leg[1].thigh.current": {"resolution": 0.01, "offset": -5.0}}

A selector matches a connection when it equals (or, with ``*``, matches) the source
``role.name``, the destination ``role.name`` or, unqualified, the source or destination variable
name. Brackets are literal characters (``leg[1]``). A selector that matches no connection, or a
connection matched by two selectors, is an error: a typo must not silently switch it off.
Only Real connections can be quantised.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .errors import ConfigError


@dataclass(frozen=True)
class Quantization:
    """``q(x) = clip(offset + resolution * round((x - offset) / resolution), min, max)``."""

    resolution: float
    offset: float = 0.0
    min: float | None = None
    max: float | None = None

    def __post_init__(self):
        if not (math.isfinite(self.resolution) and self.resolution > 0):
            raise ConfigError(f"quantisation resolution must be positive, got {self.resolution}")
        if self.min is not None and self.max is not None and self.min > self.max:
            raise ConfigError(f"quantisation range is empty: min {self.min} > max {self.max}")

    def apply(self, values):
        """Quantise a scalar or an array (returns the same kind)."""
        x = (np.asarray(values, dtype=np.float64) - self.offset) / self.resolution
        q = self.offset + self.resolution * (np.sign(x) * np.floor(np.abs(x) + 0.5))
        if self.min is not None or self.max is not None:
            q = np.clip(q, self.min, self.max)
        return float(q) if np.ndim(q) == 0 else q

    @classmethod
    def parse(cls, spec: Any, selector: str = "") -> Quantization:
        """A number (the resolution) or a mapping with resolution/offset/min/max."""
        where = f"quantisation of '{selector}'" if selector else "quantisation"
        if isinstance(spec, Quantization):
            return spec
        if isinstance(spec, str):
            try:
                spec = float(spec)
            except ValueError:
                raise ConfigError(f"{where}: '{spec}' is not a number") from None
        if isinstance(spec, (int, float)) and not isinstance(spec, bool):
            return cls(float(spec))
        if isinstance(spec, Mapping):
            unknown = set(spec) - {"resolution", "offset", "min", "max"}
            if unknown or "resolution" not in spec:
                raise ConfigError(
                    f"{where}: needs 'resolution' and may have 'offset', 'min', 'max'"
                    + (f" (unknown: {', '.join(sorted(unknown))})" if unknown else "")
                )
            try:
                return cls(
                    float(spec["resolution"]),
                    float(spec.get("offset", 0.0)),
                    None if spec.get("min") is None else float(spec["min"]),
                    None if spec.get("max") is None else float(spec["max"]),
                )
            except (TypeError, ValueError):
                raise ConfigError(f"{where}: values must be numbers") from None
        raise ConfigError(f"{where}: expected a number or a table, got {spec!r}")


class Quantizer:
    """Several :class:`Quantization` s applied to chosen elements of a value array, in place and
    vectorised, for the master's step loop.

    ``quantizer(values)`` replaces ``values[positions[j]]`` by
    ``quantizations[j].apply(values[positions[j]])`` for every ``j`` -- the same floating-point
    operations, element by element, hence bit for bit the same result -- without allocating:
    the scratch arrays are made once, here.
    """

    def __init__(self, positions: Sequence[int], quantizations: Sequence[Quantization], size: int):
        if len(positions) != len(quantizations):
            raise ValueError("one quantisation per position is needed")
        pos = np.asarray(positions, dtype=np.intp)
        if pos.size and (pos.min() < 0 or pos.max() >= size or len(set(pos.tolist())) != pos.size):
            raise ValueError(f"positions must be distinct and within [0, {size})")
        self.size = size
        # all elements in order: work on ``values`` itself, no gather/scatter
        self._pos = None if np.array_equal(pos, np.arange(size)) else pos
        self._offset = np.array([q.offset for q in quantizations], dtype=np.float64)
        self._resolution = np.array([q.resolution for q in quantizations], dtype=np.float64)
        self._x = np.empty(pos.size)
        self._a = np.empty(pos.size)
        # Quantization.apply clips through np.clip, which is np.minimum with only a max,
        # np.maximum with only a min and the clip ufunc with both (they differ in the sign of
        # a zero): the same function per element, grouped by which bounds it has.
        self._clips: list[tuple[Any, np.ndarray | None, tuple[np.ndarray, ...]]] = []
        groups = {
            (True, True): (np.clip, lambda q: (q.min, q.max)),
            (True, False): (np.maximum, lambda q: (q.min,)),
            (False, True): (np.minimum, lambda q: (q.max,)),
        }
        for has, (ufunc, bounds_of) in groups.items():
            members = [j for j, q in enumerate(quantizations) if (q.min is not None, q.max is not None) == has]
            if not members:
                continue
            index = None if len(members) == pos.size else np.array(members, dtype=np.intp)
            bounds = tuple(np.array(b, dtype=np.float64) for b in zip(*(bounds_of(quantizations[j]) for j in members)))
            self._clips.append((ufunc, index, bounds))

    def __call__(self, values: np.ndarray) -> None:
        """Quantise the chosen elements of ``values`` (a float64 array of :attr:`size`)."""
        x, a = self._x, self._a
        if self._pos is None:
            x[...] = values
        else:
            values.take(self._pos, None, x, "clip")
        # q = offset + resolution * (sign(x) * floor(|x| + 0.5)), x = (v - offset) / resolution
        np.subtract(x, self._offset, out=x)
        np.divide(x, self._resolution, out=x)
        np.absolute(x, out=a)
        np.add(a, 0.5, out=a)
        np.floor(a, out=a)
        np.sign(x, out=x)
        np.multiply(x, a, out=x)
        np.multiply(self._resolution, x, out=x)
        np.add(self._offset, x, out=x)
        for ufunc, index, bounds in self._clips:
            if index is None:
                ufunc(x, *bounds, out=x)
            else:
                x[index] = ufunc(x[index], *bounds)
        if self._pos is None:
            values[...] = x
        else:
            values.put(self._pos, x)


def _selector_regex(selector: str) -> re.Pattern:
    return re.compile("^" + ".*".join(re.escape(part) for part in selector.split("*")) + "$")


def resolve(spec: Mapping[str, Any] | None, connections: Sequence, types: Sequence[str] | None = None):
    """Map a quantisation specification onto connections.

    Args:
        spec: selector -> resolution or table (see the module doc); ``None`` or empty: nothing.
        connections: :class:`~hexapod_cosim.connections.Connection` objects.
        types: the FMI type of each connection (``"Real"`` ...), to reject non-Real ones.

    Returns:
        ``{connection index: Quantization}``.
    """
    result: dict[int, Quantization] = {}
    chosen_by: dict[int, str] = {}
    for selector, value in (spec or {}).items():
        q = Quantization.parse(value, selector)
        rx = _selector_regex(selector)
        hits = [
            k
            for k, c in enumerate(connections)
            if any(rx.match(s) for s in (c.source, c.destination, c.src_name, c.dst_name))
        ]
        if not hits:
            raise ConfigError(f"quantisation selector '{selector}' matches no exchanged variable")
        for k in hits:
            if k in result:
                raise ConfigError(f"{connections[k]} is quantised by both '{chosen_by[k]}' and '{selector}'")
            if types is not None and types[k] != "Real":
                raise ConfigError(f"quantisation selector '{selector}' matches {connections[k]}, a {types[k]} signal")
            result[k] = q
            chosen_by[k] = selector
    return result
