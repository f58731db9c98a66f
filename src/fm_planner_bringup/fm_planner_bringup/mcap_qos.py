"""Offered QoS profiles as rosbag2 stores them in MCAP channel metadata.

:class:`QosSpec`, :func:`dump_offered_qos`, :func:`parse_offered_qos`: the
``offered_qos_profiles`` YAML of rosbag2 Jazzy (metadata version 9: policy names as
lower-case strings; version 8 integers are accepted when reading). Written from
knowledge of rosbag2 Jazzy and of the ``rosbags`` library, not verified against
``ros2 bag`` (not installable on this machine). No rclpy.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import List

import yaml

from .mcap_schemas import McapIoError

# rmw's policy enums: the integer values (rosbag2 metadata <= 8) and their names (>= 9).
_HISTORY = ['system_default', 'keep_last', 'keep_all', 'unknown']
_RELIABILITY = ['system_default', 'reliable', 'best_effort', 'unknown', 'best_available']
_DURABILITY = ['system_default', 'transient_local', 'volatile', 'unknown', 'best_available']
_LIVELINESS = ['system_default', 'automatic', 'manual_by_node', 'manual_by_topic', 'unknown',
               'best_available']
#: RMW_DURATION_INFINITE in ns (what rclpy reports for "no deadline/lifespan/lease")
DURATION_INFINITE_NS = 9223372036854775807


class QosFormatError(McapIoError):
    """An ``offered_qos_profiles`` string that is not the rosbag2 YAML format."""


@dataclass(frozen=True)
class QosSpec:
    """One offered QoS profile as rosbag2 stores it (policy names as rmw's lower-case strings).

    Durations are in [ns]; ``DURATION_INFINITE_NS`` (or 0, "default") means no limit.
    """

    history: str = 'unknown'
    depth: int = 0
    reliability: str = 'reliable'
    durability: str = 'volatile'
    deadline_ns: int = DURATION_INFINITE_NS
    lifespan_ns: int = DURATION_INFINITE_NS
    liveliness: str = 'automatic'
    liveliness_lease_duration_ns: int = DURATION_INFINITE_NS
    avoid_ros_namespace_conventions: bool = False

    def __post_init__(self):
        for fname, names in (('history', _HISTORY), ('reliability', _RELIABILITY),
                             ('durability', _DURABILITY), ('liveliness', _LIVELINESS)):
            if getattr(self, fname) not in names:
                raise QosFormatError(f'{fname}={getattr(self, fname)!r} is not one of {names}')
        if self.depth < 0:
            raise QosFormatError(f'depth={self.depth} < 0')

    @property
    def latched(self) -> bool:
        """True for transient-local durability (a late subscriber gets the last messages)."""
        return self.durability == 'transient_local'


def _dur(ns: int) -> dict:
    return {'sec': int(ns) // 1_000_000_000, 'nsec': int(ns) % 1_000_000_000}


def qos_to_dict(q: QosSpec) -> dict:
    """The rosbag2 v9 mapping of one profile (key order as rosbag2 writes it)."""
    return {
        'history': q.history,
        'depth': int(q.depth),
        'reliability': q.reliability,
        'durability': q.durability,
        'deadline': _dur(q.deadline_ns),
        'lifespan': _dur(q.lifespan_ns),
        'liveliness': q.liveliness,
        'liveliness_lease_duration': _dur(q.liveliness_lease_duration_ns),
        'avoid_ros_namespace_conventions': bool(q.avoid_ros_namespace_conventions),
    }


def dump_offered_qos(profiles: List[QosSpec]) -> str:
    """``offered_qos_profiles`` channel-metadata string (YAML block list; '' for none)."""
    if not profiles:
        return ''
    return yaml.safe_dump([qos_to_dict(p) for p in profiles], sort_keys=False,
                          default_flow_style=False).strip()


def _policy(item: dict, key: str, names: List[str]) -> str:
    value = item.get(key, 'unknown')
    if isinstance(value, bool):
        raise QosFormatError(f'{key}: {value!r} is not a policy')
    if isinstance(value, int):
        if not 0 <= value < len(names):
            raise QosFormatError(f'{key}: integer {value} out of range')
        return names[value]
    value = str(value).lower()
    if value not in names:
        raise QosFormatError(f'{key}: {value!r} is not one of {names}')
    return value


def _parse_dur(item: dict, key: str) -> int:
    d = item.get(key)
    if d is None:
        return DURATION_INFINITE_NS
    try:
        return int(d['sec']) * 1_000_000_000 + int(d['nsec'])
    except (TypeError, KeyError, ValueError):
        raise QosFormatError(f'{key}: {d!r} is not {{sec, nsec}}') from None


def parse_offered_qos(text) -> List[QosSpec]:
    """Parse ``offered_qos_profiles`` (YAML string or already-loaded list; v8 ints or v9 names)."""
    if text is None or (isinstance(text, str) and not text.strip()):
        return []
    if isinstance(text, str):
        try:
            items = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            raise QosFormatError(f'offered_qos_profiles is not YAML: {exc}') from None
    else:
        items = text
    if items is None:
        return []
    if not isinstance(items, list) or not all(isinstance(i, dict) for i in items):
        raise QosFormatError(f'offered_qos_profiles must be a list of mappings, got {items!r}')
    out = []
    for item in items:
        try:
            depth = int(item.get('depth', 0))
        except (TypeError, ValueError):
            raise QosFormatError(f'depth: {item.get("depth")!r} is not an integer') from None
        out.append(QosSpec(
            history=_policy(item, 'history', _HISTORY),
            depth=depth,
            reliability=_policy(item, 'reliability', _RELIABILITY),
            durability=_policy(item, 'durability', _DURABILITY),
            deadline_ns=_parse_dur(item, 'deadline'),
            lifespan_ns=_parse_dur(item, 'lifespan'),
            liveliness=_policy(item, 'liveliness', _LIVELINESS),
            liveliness_lease_duration_ns=_parse_dur(item, 'liveliness_lease_duration'),
            avoid_ros_namespace_conventions=bool(item.get('avoid_ros_namespace_conventions',
                                                          False)),
        ))
    return out
