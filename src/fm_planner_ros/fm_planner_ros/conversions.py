"""ROS message <-> core conversions (PoseStamped, Path, ObstacleArray <-> tuples, Box).

No planning logic lives here; the node only calls these and
:func:`fm_planner_core.planning.run_planner`. Malformed messages raise
:class:`ConversionError` (a ``ValueError``) with a message that names the field.
"""

from __future__ import annotations

import math
from typing import Iterable, Sequence

from builtin_interfaces.msg import Time
from fm_planner_core.frames import quat_from_yaw
from fm_planner_core.geometry import Box
from fm_planner_msgs.msg import Obstacle, ObstacleArray, PlanReport
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path

Point3 = tuple[float, float, float]


class ConversionError(ValueError):
    """A message that cannot be turned into core types (NaN, bad size, wrong frame)."""


def stamp_ns(stamp) -> int:
    """A ``builtin_interfaces/Time`` as an integer [ns] (exact: the lockstep hand-overs
    compare stamps for equality)."""
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def stamp_s(stamp) -> float:
    """A ``builtin_interfaces/Time`` in [s] (float; for arithmetic, not for equality)."""
    return stamp_ns(stamp) * 1e-9


def time_from_ns(ns: int) -> Time:
    """The ``builtin_interfaces/Time`` of ``ns`` [ns] >= 0 (exact inverse of
    :func:`stamp_ns`)."""
    sec, nanosec = divmod(int(ns), 1_000_000_000)
    return Time(sec=sec, nanosec=nanosec)


def pose_to_point(msg: PoseStamped) -> Point3:
    """Position of a PoseStamped [m] (orientation is ignored; NaN passes through)."""
    p = msg.pose.position
    return (float(p.x), float(p.y), float(p.z))


def point_to_pose(p: Sequence[float], frame_id: str, stamp: Time | None = None,
                  yaw: float = 0.0) -> PoseStamped:
    """PoseStamped at ``p`` [m] with heading ``yaw`` [rad] about z (ENU)."""
    msg = PoseStamped()
    msg.header.frame_id = frame_id
    if stamp is not None:
        msg.header.stamp = stamp
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = (float(v) for v in p[:3])
    w, x, y, z = quat_from_yaw(yaw)
    o = msg.pose.orientation
    o.w, o.x, o.y, o.z = w, x, y, z
    return msg


def path_to_msg(points: Sequence[Sequence[float]], frame_id: str,
                stamp: Time | None = None) -> Path:
    """nav_msgs/Path through ``points``; each pose faces the next point (the last keeps
    the previous heading), so RViz shows the direction of travel."""
    msg = Path()
    msg.header.frame_id = frame_id
    if stamp is not None:
        msg.header.stamp = stamp
    yaw = 0.0
    for i, p in enumerate(points):
        if i + 1 < len(points):
            dx, dy = points[i + 1][0] - p[0], points[i + 1][1] - p[1]
            if math.hypot(dx, dy) > 1e-9:
                yaw = math.atan2(dy, dx)
        msg.poses.append(point_to_pose(p, frame_id, stamp, yaw))
    return msg


def path_from_msg(msg: Path) -> list[Point3]:
    """Positions of a nav_msgs/Path [m]."""
    return [pose_to_point(ps) for ps in msg.poses]


def obstacle_from_msg(o: Obstacle, index: int = 0) -> Box:
    """Box from an Obstacle message; ConversionError for non-finite or non-positive sizes."""
    c = (o.center.x, o.center.y, o.center.z)
    s = (o.size.x, o.size.y, o.size.z)
    if not all(math.isfinite(v) for v in c + s):
        raise ConversionError(f'obstacle {index} ({o.id!r}) has a non-finite centre or size')
    if not all(v > 0.0 for v in s):
        raise ConversionError(f'obstacle {index} ({o.id!r}) needs a positive size, got {s}')
    conf = float(o.confidence) if math.isfinite(o.confidence) else 0.0
    return Box(center=c, size=s, id=o.id or f'obstacle_{index}', label=o.label or 'box',
               confidence=conf)


def obstacles_from_msg(msg: ObstacleArray, frame_id: str | None = None) -> list[Box]:
    """Boxes of an ObstacleArray; checks the frame when ``frame_id`` is given (empty = ok)."""
    if frame_id is not None and msg.header.frame_id not in ('', frame_id):
        raise ConversionError(f'obstacles are in frame {msg.header.frame_id!r}, '
                              f'expected {frame_id!r}')
    return [obstacle_from_msg(o, i) for i, o in enumerate(msg.obstacles)]


def obstacle_to_msg(box: Box) -> Obstacle:
    o = Obstacle()
    o.id, o.label, o.confidence = str(box.id), str(box.label), float(box.confidence)
    o.center.x, o.center.y, o.center.z = box.center
    o.size.x, o.size.y, o.size.z = box.size
    return o


def obstacles_to_msg(boxes: Iterable[Box], frame_id: str = 'map',
                     stamp: Time | None = None) -> ObstacleArray:
    msg = ObstacleArray()
    msg.header.frame_id = frame_id
    if stamp is not None:
        msg.header.stamp = stamp
    msg.obstacles = [obstacle_to_msg(b) for b in boxes]
    return msg


def check_frame(msg_frame: str, expected: str, what: str) -> None:
    """ConversionError unless ``msg_frame`` is ``expected`` or empty (= expected)."""
    if msg_frame not in ('', expected):
        raise ConversionError(f'{what} is in frame {msg_frame!r}, expected {expected!r}')


def report_to_msg(report, trigger: str, frame_id: str, stamp: Time | None = None) -> PlanReport:
    """A :class:`fm_planner_core.planning.PlanReport` as ``fm_planner_msgs/PlanReport``."""
    msg = PlanReport()
    msg.header.frame_id = frame_id
    if stamp is not None:
        msg.header.stamp = stamp
    msg.trigger = trigger
    for name in ('planner_requested', 'planner_used', 'decoding', 'model_id', 'model_sha256'):
        setattr(msg, name, str(getattr(report, name)))
    for name in ('fallback_used', 'raw_valid', 'repaired', 'shortcut_applied'):
        setattr(msg, name, bool(getattr(report, name)))
    msg.candidates = max(0, int(report.candidates))
    msg.chosen = int(report.chosen)
    msg.planning_time = float(report.planning_time)
    msg.error_code = int(report.error)
    msg.error_msg = str(report.message)
    msg.raw_length = float(report.raw_length)
    msg.path_length = float(report.path_length)
    return msg


def report_msg_to_dict(msg: PlanReport) -> dict:
    """An ``fm_planner_msgs/PlanReport`` as a JSON-ready dict: every field by its name
    (``error_code`` an int), the header as ``stamp`` [s] and ``frame_id``."""
    out = {'stamp': stamp_s(msg.header.stamp),
           'frame_id': msg.header.frame_id}
    for name in msg.get_fields_and_field_types():
        if name != 'header':
            out[name] = getattr(msg, name)
    return out
