"""Declare, read and validate a node's parameters from :class:`~fm_planner_core.params.ParamSpec` tables.

The one parameter-table helper of every node: tables are pure data (defaults live
next to the code that uses them); this module turns them into ROS parameters with
descriptors and ranges, reads them back validated, and rejects bad changes at run
time with a readable reason.

    params = NodeParameters(node, TABLE, validator=Config.from_values,
                            on_change=self._on_config)
    config = params.config          # whatever the validator built
"""

from __future__ import annotations

import threading
from typing import Any, Callable, Iterable, Mapping

from fm_planner_core.params import ParamSpec
from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                SetParametersResult)
from rclpy.parameter import Parameter


def descriptor(spec: ParamSpec, name: str | None = None) -> ParameterDescriptor:
    """A ParameterDescriptor with the spec's description, range and read-only flag."""
    text = spec.description
    if spec.choices:
        text += f' (one of {list(spec.choices)})'
    d = ParameterDescriptor(name=name or spec.name, description=text,
                            read_only=spec.read_only)
    default = spec.default
    if isinstance(default, float) or (isinstance(default, (list, tuple)) and default
                                      and isinstance(default[0], float)):
        # `-p rate:=20` arrives as an integer: accept it, ParamSpec.check coerces.
        d.dynamic_typing = True
    if spec.lo is not None and spec.hi is not None and not isinstance(default, bool):
        if isinstance(default, int):
            d.integer_range = [IntegerRange(from_value=int(spec.lo), to_value=int(spec.hi),
                                            step=0)]
        elif isinstance(default, float):
            d.floating_point_range = [FloatingPointRange(
                from_value=float(spec.lo), to_value=float(spec.hi), step=0.0)]
    return d


def declare_table(node, table: Iterable[ParamSpec], prefix: str = '') -> None:
    """Declare every entry as ``<prefix>.<name>`` (or ``<name>`` without a prefix)."""
    for spec in table:
        name = f'{prefix}.{spec.name}' if prefix else spec.name
        default = spec.default
        if isinstance(default, tuple):
            default = list(default)
        if isinstance(default, list) and not default:
            # An empty list has no type of its own: string arrays are the only kind.
            node.declare_parameter(name, Parameter.Type.STRING_ARRAY, descriptor(spec, name))
        else:
            node.declare_parameter(name, default, descriptor(spec, name))


def read_table(node, table: Iterable[ParamSpec], prefix: str = '') -> dict[str, Any]:
    """Current values, checked and coerced, keyed by the entries' (unprefixed) names."""
    out = {}
    for spec in table:
        name = f'{prefix}.{spec.name}' if prefix else spec.name
        out[spec.name] = spec.check(_value(node, name, spec))
    return out


def _value(node, name: str, spec: ParamSpec):
    """The parameter's value; the default for a typed parameter declared without one."""
    from rclpy.exceptions import ParameterUninitializedException
    try:
        value = node.get_parameter(name).value
    except ParameterUninitializedException:
        return spec.default
    return spec.default if value is None else value


class NodeParameters:
    """A node's parameter tables, declared at once, with a validated snapshot.

    Args:
        node: the rclpy node.
        table: the node's own entries (unprefixed).
        prefixed: ``prefix -> table`` (e.g. each planner backend's schema).
        validator: builds the node's configuration from ``values`` (a flat dict
            ``name`` / ``prefix.name`` -> value); raises ValueError to reject.
        on_change: called with the new configuration and the changed names after a
            successful run-time change.
    """

    def __init__(self, node, table: Iterable[ParamSpec],
                 prefixed: Mapping[str, Iterable[ParamSpec]] | None = None,
                 validator: Callable[[dict[str, Any]], Any] | None = None,
                 on_change: Callable[[Any, set[str]], None] | None = None):
        self._node = node
        self._specs: dict[str, ParamSpec] = {}
        for spec in table:
            self._specs[spec.name] = spec
        for prefix, tab in (prefixed or {}).items():
            for spec in tab:
                self._specs[f'{prefix}.{spec.name}'] = spec
        for name, spec in self._specs.items():
            declare_table(node, [spec_named(spec, name)])
        self._validator = validator or (lambda v: v)
        self._on_change = on_change
        self._lock = threading.Lock()
        self.values = self._checked({n: _value(node, n, s) for n, s in self._specs.items()})
        self.config = self._validator(dict(self.values))   # invalid start-up values: fatal
        node.add_on_set_parameters_callback(self._on_set)

    def _checked(self, raw: Mapping[str, Any]) -> dict[str, Any]:
        return {n: self._specs[n].check([] if v is None else v) for n, v in raw.items()}

    def prefixed(self, prefix: str) -> dict[str, Any]:
        """The values under ``prefix.`` keyed by their short names (backend kwargs)."""
        with self._lock:
            return {n.split('.', 1)[1]: v for n, v in self.values.items()
                    if n.startswith(prefix + '.')}

    def _on_set(self, params) -> SetParametersResult:
        changes = {p.name: p.value for p in params if p.name in self._specs}
        if not changes:
            return SetParametersResult(successful=True)
        with self._lock:
            try:
                new = dict(self.values)
                new.update(self._checked(changes))
                config = self._validator(dict(new))
            except (ValueError, TypeError, KeyError) as exc:
                return SetParametersResult(successful=False, reason=str(exc))
            self.values, self.config = new, config
        if self._on_change is not None:
            self._on_change(config, set(changes))
        return SetParametersResult(successful=True)


def spec_named(spec: ParamSpec, name: str) -> ParamSpec:
    """``spec`` under another (e.g. prefixed) name."""
    from dataclasses import replace
    return spec if spec.name == name else replace(spec, name=name)
