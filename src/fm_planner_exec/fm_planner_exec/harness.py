"""Flight harness: simulator + executor processes and a ROS observer (tests, benchmark).

Not used by the executor itself. :class:`Observer` is a small rclpy node that publishes a
latched ``planned_path`` and records ``executor/state``, ``sim/report``, ``sim/pose`` and
``vehicle/pose``; :func:`sim_command` / :func:`executor_command` build the two process
command lines with matching UDP ports.
"""

from __future__ import annotations

import threading
import time
from typing import Iterable, Optional, Sequence

from fm_planner_ros.testing import executable


def sim_command(send_port: int, listen_port: int, scenario: str = 's1',
                speed_factor: float = 1.0, extra: Sequence[str] = ()) -> list[str]:
    return [str(executable('fm_planner_sim', 'vehicle')), '--scenario', scenario,
            '--send-port', str(send_port), '--listen-port', str(listen_port),
            '--speed-factor', str(speed_factor), *extra]


def executor_command(send_port: int, rate_hz: float = 20.0, params: dict | None = None,
                     params_file: str | None = None) -> list[str]:
    """The executor's command line; ``params`` override ``params_file`` (a config YAML).

    These flights have no camera: ``perception`` is ``known_map`` (obstacles, if any,
    come from :meth:`Observer.publish_obstacles`) unless ``params`` say otherwise.
    """
    args = [str(executable('fm_planner_exec', 'executor')), '--ros-args']
    if params_file is not None:
        args += ['--params-file', str(params_file)]
    args += ['-p', f'connection:=udpin:127.0.0.1:{send_port}',
             '-p', f'setpoint_rate_hz:={float(rate_hz)}']
    params = {'perception': 'known_map', **(params or {})}
    for k, v in params.items():
        if isinstance(v, bool):
            v = 'true' if v else 'false'
        args += ['-p', f'{k}:={v}']
    return args


class Observer:
    """Test-side node: publishes paths, records what the executor and simulator say."""

    def __init__(self, context=None, name: str = 'flight_observer'):
        import rclpy
        from fm_planner_ros.spinner import BackgroundSpinner
        from rclpy.qos import (DurabilityPolicy, QoSProfile, ReliabilityPolicy,
                               qos_profile_sensor_data)
        from geometry_msgs.msg import PoseStamped
        from nav_msgs.msg import Path
        from fm_planner_msgs.msg import ExecutorState, MissionReport, Obstacle, ObstacleArray

        self._Path, self._PoseStamped = Path, PoseStamped
        self._Obstacle, self._ObstacleArray = Obstacle, ObstacleArray
        self.node = rclpy.create_node(name, context=context)
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        reliable = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE,
                              durability=DurabilityPolicy.VOLATILE)
        self.path_pub = self.node.create_publisher(Path, 'planned_path', latched)
        self.obstacle_pub = self.node.create_publisher(ObstacleArray, 'obstacles', reliable)
        self.goal_pub = self.node.create_publisher(PoseStamped, 'goal_pose', reliable)
        self.lock = threading.Lock()
        self.states: list[tuple[float, object]] = []
        self.reports: list[object] = []
        self.sim_poses: list[tuple[float, tuple]] = []
        self.vehicle_poses: list[tuple[float, tuple]] = []
        self.node.create_subscription(ExecutorState, 'executor/state', self._on_state, 50)
        self.node.create_subscription(MissionReport, 'sim/report', self._on_report, latched)
        self.node.create_subscription(PoseStamped, 'sim/pose', self._on_sim_pose,
                                      qos_profile_sensor_data)
        self.node.create_subscription(PoseStamped, 'vehicle/pose', self._on_vehicle_pose,
                                      qos_profile_sensor_data)
        self.spinner = BackgroundSpinner(self.node, context=context)

    def _on_state(self, m):
        with self.lock:
            self.states.append((time.monotonic(), m))

    def _on_report(self, m):
        with self.lock:
            self.reports.append(m)

    @staticmethod
    def _xyz(m):
        p = m.pose.position
        return (p.x, p.y, p.z)

    def _on_sim_pose(self, m):
        with self.lock:
            self.sim_poses.append((time.monotonic(), self._xyz(m)))

    def _on_vehicle_pose(self, m):
        with self.lock:
            self.vehicle_poses.append((time.monotonic(), self._xyz(m), m.header.frame_id))

    def publish_obstacles(self, boxes, frame_id: str = 'map') -> None:
        """Publish ``obstacles`` (fm_planner_core Boxes), stamped now."""
        msg = self._ObstacleArray()
        msg.header.frame_id = frame_id
        msg.header.stamp = self.node.get_clock().now().to_msg()
        for b in boxes:
            o = self._Obstacle()
            o.id, o.label, o.confidence = str(b.id), str(b.label), float(b.confidence)
            o.center.x, o.center.y, o.center.z = (float(v) for v in b.center)
            o.size.x, o.size.y, o.size.z = (float(v) for v in b.size)
            msg.obstacles.append(o)
        self.obstacle_pub.publish(msg)

    def publish_goal(self, xyz: Sequence[float], frame_id: str = 'map') -> None:
        msg = self._PoseStamped()
        msg.header.frame_id = frame_id
        msg.header.stamp = self.node.get_clock().now().to_msg()
        msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = (float(v) for v in xyz)
        msg.pose.orientation.w = 1.0
        self.goal_pub.publish(msg)

    def publish_path(self, points: Iterable[Sequence[float]], frame_id: str = 'map',
                     stamp=None) -> None:
        """Publish a latched ``planned_path``, stamped now (or ``stamp``, a
        builtin_interfaces/Time)."""
        msg = self._Path()
        msg.header.frame_id = frame_id
        msg.header.stamp = stamp if stamp is not None else self.node.get_clock().now().to_msg()
        for x, y, z in points:
            ps = self._PoseStamped()
            ps.header = msg.header
            ps.pose.position.x, ps.pose.position.y, ps.pose.position.z = (
                float(x), float(y), float(z))
            ps.pose.orientation.w = 1.0
            msg.poses.append(ps)
        self.path_pub.publish(msg)

    # -- queries ----------------------------------------------------------------------

    @property
    def state(self) -> Optional[str]:
        with self.lock:
            return self.states[-1][1].state_name if self.states else None

    @property
    def last_state(self):
        with self.lock:
            return self.states[-1][1] if self.states else None

    def state_names(self) -> list[str]:
        seq: list[str] = []
        with self.lock:
            for _, m in self.states:
                if not seq or seq[-1] != m.state_name:
                    seq.append(m.state_name)
        return seq

    def wait_state(self, names, timeout: float) -> bool:
        names = {names} if isinstance(names, str) else set(names)
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if self.state in names:
                return True
            time.sleep(0.05)
        return self.state in names

    def wait_for_subscriber(self, timeout: float = 10.0) -> bool:
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if self.path_pub.get_subscription_count() > 0:
                return True
            time.sleep(0.05)
        return False

    def report(self):
        with self.lock:
            return self.reports[-1] if self.reports else None

    def collided(self) -> bool:
        with self.lock:
            return any(r.result == 2 for r in self.reports)

    def arrived(self) -> bool:
        with self.lock:
            return any(r.result == 1 for r in self.reports)

    def sim_track(self) -> list[tuple]:
        with self.lock:
            return [p for _, p in self.sim_poses]

    def sim_pose(self) -> Optional[tuple]:
        with self.lock:
            return self.sim_poses[-1][1] if self.sim_poses else None

    def close(self) -> None:
        try:
            self.spinner.stop()
        except Exception:  # noqa: BLE001 - context already shut down
            pass
        self.node.destroy_node()
