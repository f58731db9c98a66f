"""The lockstep handshake between the embedded simulator and the nodes (rclpy imported lazily).

In a lockstep mission (``vehicle --lockstep``) the simulator's clock stands still until
the nodes that must react to something have reacted, so that what they do, and when in
sim time, does not depend on how fast the machine is. Every such ack is a
``std_msgs/Header`` on ``<node>/obstacles_seen`` or :data:`PATH_SEEN_TOPIC`, stamped
with what it acknowledges; its ``frame_id`` may carry a mark:

* the mission runner's ack of an obstacle set it sent the goal on: :data:`GOAL_MARK`
  (the simulator then holds its clock until that goal has reached it);
* the planner's acks: :func:`path_mark` of the newest path it has published (the
  simulator then holds its clock until the executor has acked that path, even when the
  path itself has not reached the simulator yet).
"""

from __future__ import annotations

#: The executor acks every ``planned_path`` message it has handled (taken, refused or
#: ignored) here, stamped with the path's own stamp.
PATH_SEEN_TOPIC = 'executor/path_seen'


def path_seen_qos():
    """QoS of :data:`PATH_SEEN_TOPIC`, for its publisher and its subscriber: reliable and
    latched (depth 1; the acks' stamps only grow). An executor may take the first path
    before the simulator's subscription has matched its publisher; volatile, that ack
    was lost and the simulator gave the hand-over up after 5 s (3 of 1,210 ground-truth
    missions, 2026-12-25)."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    return QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


#: The obstacle-set acks' ``frame_id`` from the runner when it sent the goal on that set.
GOAL_MARK = 'goal'
_PATH_PREFIX = 'path '


def path_mark(stamp_ns: int | None) -> str:
    """The ``frame_id`` of a planner ack: the stamp [ns] of its newest path ('' none)."""
    return '' if stamp_ns is None else f'{_PATH_PREFIX}{int(stamp_ns)}'


def parse_path_mark(frame_id: str) -> int | None:
    """The path stamp [ns] in a planner ack's ``frame_id`` (None: none, or not a mark)."""
    if not frame_id.startswith(_PATH_PREFIX):
        return None
    try:
        return int(frame_id[len(_PATH_PREFIX):])
    except ValueError:
        return None
