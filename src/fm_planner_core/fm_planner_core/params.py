"""Declarative parameter tables (pure Python; the ROS side is ``fm_planner_ros.params``).

Every node and every planner backend describes its parameters once, as a tuple of
:class:`ParamSpec`: name, default, description, range, choices, read-only. The node
adapters declare ROS parameters from these tables (with descriptors and ranges), read
them back and validate changes with :func:`validate`; the defaults live only here, in
the tables next to the code that uses them.

ROS parameters cannot be ``None``: use ``0`` / ``''`` where a backend means "not
set" and say so in the description.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Iterable, Mapping, Sequence


@dataclass(frozen=True)
class ParamSpec:
    """One parameter.

    Attributes:
        name: parameter name (a backend's is declared as ``<planner_id>.<name>``).
        default: default value; its type is the parameter's type (bool, int, float,
            str, or a list of one of them).
        description: what it does, with units ([m], [s], [Hz]).
        lo, hi: inclusive numeric range (both or neither).
        choices: allowed values of a string (or int) parameter.
        read_only: may not change after start-up.
        length: a list parameter's required length (0 = any).
    """

    name: str
    default: Any
    description: str
    lo: float | None = None
    hi: float | None = None
    choices: tuple = ()
    read_only: bool = False
    length: int = 0

    def check(self, value: Any) -> Any:
        """``value`` coerced to the parameter's type; ValueError with a readable reason."""
        d = self.default
        if isinstance(d, bool):
            if not isinstance(value, bool):
                raise ValueError(f'{self.name} must be true or false, got {value!r}')
            return value
        if isinstance(d, float):
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(f'{self.name} must be a number, got {value!r}')
            value = float(value)
            if not math.isfinite(value):
                raise ValueError(f'{self.name} must be finite, got {value}')
        elif isinstance(d, int):
            if isinstance(value, bool) or not isinstance(value, int):
                raise ValueError(f'{self.name} must be an integer, got {value!r}')
        elif isinstance(d, str):
            if not isinstance(value, str):
                raise ValueError(f'{self.name} must be a string, got {value!r}')
        elif isinstance(d, (list, tuple)):
            if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
                try:
                    value = list(value)
                except TypeError:
                    raise ValueError(f'{self.name} must be a list, got {value!r}') from None
            value = list(value)
            if d and isinstance(d[0], float):
                if not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                           for v in value):
                    raise ValueError(f'{self.name} must be a list of numbers, got {value!r}')
                value = [float(v) for v in value]
                if not all(math.isfinite(v) for v in value):
                    raise ValueError(f'{self.name} must be finite, got {value}')
            elif d and isinstance(d[0], str):
                value = [str(v) for v in value]
            if self.length and len(value) != self.length:
                raise ValueError(f'{self.name} must have {self.length} elements, got {value}')
        if self.lo is not None and self.hi is not None and isinstance(value, (int, float)):
            if not self.lo <= value <= self.hi:
                raise ValueError(f'{self.name} = {value} is outside [{self.lo}, {self.hi}]')
        if self.choices and value not in self.choices:
            raise ValueError(f'{self.name} must be one of {list(self.choices)}, got {value!r}')
        return value


def defaults(table: Iterable[ParamSpec]) -> dict[str, Any]:
    """name -> default of every entry."""
    return {p.name: (list(p.default) if isinstance(p.default, (list, tuple)) else p.default)
            for p in table}


def validate(table: Iterable[ParamSpec], values: Mapping[str, Any]) -> dict[str, Any]:
    """Checked, coerced copy of ``values`` (every entry of ``table`` must be present)."""
    out = {}
    for p in table:
        if p.name not in values:
            raise ValueError(f'parameter {p.name!r} is missing')
        out[p.name] = p.check(values[p.name])
    return out


def by_name(table: Iterable[ParamSpec]) -> dict[str, ParamSpec]:
    return {p.name: p for p in table}
