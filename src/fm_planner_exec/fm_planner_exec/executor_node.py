"""Executor node: flies ``planned_path`` on PX4 (SITL, QAV250 or the embedded simulator).

Thin adapter around the pure modules: :class:`~fm_planner_exec.mavlink_link.MavlinkLink`
(the MAVLink side), :class:`~fm_planner_exec.offboard.OffboardController` (decisions) and
:class:`~fm_planner_exec.local_frame.LocalFrame` (map ENU <-> PX4 local NED).

Topics (relative names):
    sub ``planned_path`` (nav_msgs/Path, transient-local reliable): a new path replaces
        the current one; a path with NaN, out-of-geofence points or a wrong frame is
        rejected and the vehicle holds; an empty path is the planner's "no safe path"
        and also makes it hold.
    sub ``mocap/pose`` (geometry_msgs/PoseStamped, map ENU): forwarded to PX4 as
        VISION_POSITION_ESTIMATE at ``mocap_forward_rate_hz``.
    pub ``vehicle/pose`` (PoseStamped, map ENU, sensor QoS), ``executor/state``
        (fm_planner_msgs/ExecutorState, reliable; 10 Hz and on every change).
Services: ``executor/start``, ``executor/land`` (std_srvs/Trigger).

The setpoint stream runs on its own timer in its own callback group under a
MultiThreadedExecutor; path handling, state publishing and mocap forwarding run in
other groups, and MAVLink I/O in the link's threads, so nothing can stall the stream.
"""

from __future__ import annotations

import math
import statistics
import threading
import time
from collections import deque

import rclpy
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from rclpy.node import Node
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy,
                       qos_profile_sensor_data)
from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                SetParametersResult)

from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from std_srvs.srv import Trigger
from fm_planner_msgs.msg import ExecutorState

from . import px4
from .follower import FollowerConfig
from .local_frame import LocalFrame
from .mavlink_link import LinkError, MavlinkLink
from .mocap import BadPose, Downsampler, pose_to_vision
from .offboard import OffboardConfig, OffboardController, State
from .safety import Geofence, PathRejected

#: name -> (default, description, range or None, read_only). Ranges: (lo, hi) floats or ints.
PARAMS = {
    'connection': ('udpin:0.0.0.0:14540', 'pymavlink connection string (udpin:HOST:PORT '
                   'for SITL, /dev/ttyTHS0 for the QAV250 TELEM2)', None, True),
    'baud': (921600, 'serial baud rate (ignored for UDP)', (9600, 3000000), True),
    'target_system': (1, 'vehicle MAVLink system id', (1, 255), True),
    'target_component': (1, 'vehicle MAVLink component id', (0, 255), True),
    'source_system': (1, 'our MAVLink system id', (1, 255), True),
    'source_component': (191, 'our MAVLink component id (191 = onboard computer)', (1, 255),
                         True),
    'frame_id': ('map', 'frame of accepted paths and of published poses', None, True),
    'setpoint_rate_hz': (20.0, 'setpoint stream rate [Hz]', (2.0, 250.0), True),
    'takeoff_altitude': (0.0, 'takeoff altitude in the map [m]; 0 = the path\'s first z '
                         '(0.5 m without a path)', (0.0, 10.0), True),
    'cruise_speed': (1.0, 'speed along the path [m/s]', (0.05, 5.0), False),
    'lookahead': (1.0, 'most the setpoint leads the vehicle along the path [m]', (0.1, 5.0),
                  False),
    'max_accel': (0.7, 'path follower acceleration / braking [m/s^2]', (0.1, 5.0), False),
    'goal_tolerance': (0.3, 'goal reached within this distance [m]', (0.05, 2.0), False),
    'velocity_feedforward': (True, 'send the path velocity as feed-forward with positions',
                             None, False),
    'yaw_mode': ('path', "'path' (face along the path) or 'fixed' (keep takeoff heading)",
                 None, False),
    'land_at_goal': (True, 'NAV_LAND at the goal (false: hold there)', None, False),
    'auto_start': (True, 'arm and take off as soon as a valid path arrives', None, False),
    'link_timeout': (2.5, 'vehicle heartbeat timeout before LINK_LOST [s] (PX4 beats at '
                     '1 Hz: 2.5 s survives one lost heartbeat)', (0.5, 10.0), True),
    'pre_stream_time': (1.0, 'hold setpoints streamed before OFFBOARD is requested [s]',
                        (1.0, 10.0), True),
    'geofence.x': ([-3.5, 3.5], 'geofence x range, map ENU [m]', None, True),
    'geofence.y': ([-8.5, 8.5], 'geofence y range, map ENU [m]', None, True),
    'geofence.z': ([0.0, 3.0], 'geofence z range, map ENU [m]', None, True),
    'max_speed': (2.0, 'hard cap on commanded speed [m/s]', (0.1, 10.0), True),
    'local_origin_enu': ([0.0, 0.0, 0.0], "map position of PX4's local NED origin [m]",
                         None, True),
    'mocap_forward_rate_hz': (30.0, 'VISION_POSITION_ESTIMATE rate from mocap/pose [Hz]',
                              (30.0, 50.0), True),
    'state_rate_hz': (10.0, 'executor/state publication rate [Hz]', (1.0, 50.0), True),
}


def _descriptor(name, default, description, rng, read_only) -> ParameterDescriptor:
    d = ParameterDescriptor(name=name, description=description, read_only=read_only)
    if isinstance(default, float):
        # `-p setpoint_rate_hz:=20` arrives as an integer; accept it and coerce.
        d.dynamic_typing = True
    if rng is not None:
        if isinstance(default, float):
            d.floating_point_range = [FloatingPointRange(from_value=float(rng[0]),
                                                         to_value=float(rng[1]))]
        elif isinstance(default, int) and not isinstance(default, bool):
            d.integer_range = [IntegerRange(from_value=int(rng[0]), to_value=int(rng[1]), step=1)]
    return d


class ExecutorNode(Node):
    def __init__(self, **kwargs):
        super().__init__('executor', **kwargs)
        for name, (default, desc, rng, ro) in PARAMS.items():
            self.declare_parameter(name, default, _descriptor(name, default, desc, rng, ro))
        p = self._coerce({name: self.get_parameter(name).value for name in PARAMS})
        problem = self._validate(p)
        if problem:
            raise ValueError(problem)
        self._p = p
        self.frame = LocalFrame(p['local_origin_enu'])
        self.controller = OffboardController(self._make_config(p))
        self._lock = threading.Lock()
        self.add_on_set_parameters_callback(self._on_set_parameters)

        self.link = MavlinkLink(p['connection'], p['baud'], p['target_system'],
                                p['target_component'], p['source_system'],
                                p['source_component'], clock=self._now, log=self._link_log)
        self.link.open()

        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL,
                             history=HistoryPolicy.KEEP_LAST)
        state_qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                               durability=DurabilityPolicy.VOLATILE)
        self.pose_pub = self.create_publisher(PoseStamped, 'vehicle/pose',
                                              qos_profile_sensor_data)
        self.state_pub = self.create_publisher(ExecutorState, 'executor/state', state_qos)

        self._sp_group = MutuallyExclusiveCallbackGroup()
        self._io_group = MutuallyExclusiveCallbackGroup()
        self._mocap_group = MutuallyExclusiveCallbackGroup()
        self.create_subscription(Path, 'planned_path', self._on_path, latched,
                                 callback_group=self._io_group)
        self._mocap = Downsampler(p['mocap_forward_rate_hz'])
        self.mocap_forwarded = 0
        self.create_subscription(PoseStamped, 'mocap/pose', self._on_mocap,
                                 qos_profile_sensor_data, callback_group=self._mocap_group)
        self.create_service(Trigger, 'executor/start', self._on_start,
                            callback_group=self._io_group)
        self.create_service(Trigger, 'executor/land', self._on_land,
                            callback_group=self._io_group)

        self._period = 1.0 / p['setpoint_rate_hz']
        self._last_out = None
        self._state_dirty = True
        self._last_pose_time = None
        self._sent_times: deque = deque(maxlen=200_000)
        self._stats_logged = 0.0
        self.create_timer(self._period, self._on_setpoint_timer, callback_group=self._sp_group)
        self.create_timer(1.0 / p['state_rate_hz'], self._on_state_timer,
                          callback_group=self._io_group)
        self.create_timer(1.0 / 50.0, self._on_pose_timer, callback_group=self._io_group)
        self.get_logger().info(
            f"executor up: {p['connection']} at {p['setpoint_rate_hz']:.0f} Hz, cruise "
            f"{p['cruise_speed']} m/s, lookahead {p['lookahead']} m, "
            f"{'land' if p['land_at_goal'] else 'hold'} at goal, geofence x{p['geofence.x']} "
            f"y{p['geofence.y']} z{p['geofence.z']}")

    # -- parameters -----------------------------------------------------------------------

    @staticmethod
    def _coerce(p: dict) -> dict:
        out = dict(p)
        for name, (default, _, _, _) in PARAMS.items():
            v = out[name]
            if isinstance(default, float) and isinstance(v, (int, float)) \
                    and not isinstance(v, bool):
                out[name] = float(v)
            elif isinstance(default, list) and v is not None:
                out[name] = [float(x) for x in v]
        return out

    @staticmethod
    def _validate(p: dict) -> str:
        for name, (default, _, rng, _) in PARAMS.items():
            v = p[name]
            if type(v) is not type(default) and not (isinstance(default, float)
                                                     and isinstance(v, float)):
                return f'{name} must be a {type(default).__name__}, got {v!r}'
            if rng is not None and not (rng[0] <= v <= rng[1]):
                return f'{name} = {v} is outside [{rng[0]}, {rng[1]}]'
            if isinstance(v, float) and not math.isfinite(v):
                return f'{name} must be finite'
        try:
            for axis in 'xyz':
                r = list(p[f'geofence.{axis}'])
                if len(r) != 2:
                    return f'geofence.{axis} must be [lo, hi]'
            Geofence(tuple(p['geofence.x']), tuple(p['geofence.y']), tuple(p['geofence.z']))
            LocalFrame(p['local_origin_enu'])
            FollowerConfig(cruise_speed=p['cruise_speed'], lookahead=p['lookahead'],
                           goal_tolerance=p['goal_tolerance'], max_accel=p['max_accel'],
                           max_speed=p['max_speed'], yaw_mode=p['yaw_mode'],
                           min_corner_speed=min(0.2, p['cruise_speed']))
        except (ValueError, TypeError) as e:
            return str(e)
        if not p['connection']:
            return 'connection must not be empty'
        return ''

    def _make_config(self, p: dict) -> OffboardConfig:
        fol = FollowerConfig(cruise_speed=p['cruise_speed'], lookahead=p['lookahead'],
                             goal_tolerance=p['goal_tolerance'], max_accel=p['max_accel'],
                             max_speed=p['max_speed'],
                             velocity_feedforward=p['velocity_feedforward'],
                             yaw_mode=p['yaw_mode'],
                             min_corner_speed=min(0.2, p['cruise_speed']))
        fence = Geofence(tuple(p['geofence.x']), tuple(p['geofence.y']), tuple(p['geofence.z']))
        return OffboardConfig(follower=fol, geofence=fence, frame_id=p['frame_id'],
                              takeoff_altitude=p['takeoff_altitude'],
                              land_at_goal=p['land_at_goal'], auto_start=p['auto_start'],
                              link_timeout=p['link_timeout'],
                              pre_stream_time=p['pre_stream_time'],
                              setpoint_period=1.0 / p['setpoint_rate_hz'],
                              ground_z=p['local_origin_enu'][2])

    def _on_set_parameters(self, params) -> SetParametersResult:
        new = dict(self._p)
        for prm in params:
            if prm.name in PARAMS:
                new[prm.name] = prm.value
        try:
            new = self._coerce(new)
        except (TypeError, ValueError) as e:
            return SetParametersResult(successful=False, reason=str(e))
        problem = self._validate(new)
        if problem:
            return SetParametersResult(successful=False, reason=problem)
        with self._lock:
            self._p = new
            cfg = self._make_config(new)
            self.controller.config = cfg
            if self.controller.follower is not None:
                self.controller.follower.set_config(cfg.follower)
        return SetParametersResult(successful=True)

    # -- helpers --------------------------------------------------------------------------

    def _now(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _link_log(self, level: str, text: str) -> None:
        # One call site per severity: rclpy refuses to change a call site's severity.
        log = self.get_logger()
        if level == 'error':
            log.error(text)
        elif level == 'warn':
            log.warning(text)
        else:
            log.info(text)

    # -- callbacks ------------------------------------------------------------------------

    def _on_setpoint_timer(self) -> None:
        now = self._now()
        vehicle = self.frame.vehicle(self.link.snapshot())
        with self._lock:
            out = self.controller.step(now, vehicle)
            # The ground measured at arming: every z from here on is relative to it.
            self.frame.ground_offset = self.controller.ground_offset
        # Commands before the setpoint: a refusal must not hinge on packet order.
        for cmd in out.commands:
            self.link.send_command(cmd.command, cmd.params)
        if out.setpoint is not None:
            pos, yaw, vel = self.frame.setpoint_to_local(out.setpoint)
            if self.link.send_setpoint(pos, yaw, vel):
                self._sent_times.append(now)
        for level, text in out.logs:
            self._link_log(level, text)
        if out.changed:
            self._state_dirty = True
        self._last_out = out
        if out.changed and out.state in (State.LANDED, State.ABORTED, State.ERROR,
                                         State.LINK_LOST):
            self.log_setpoint_stats()
        if self._state_dirty:
            self._publish_state()

    def _on_state_timer(self) -> None:
        self._publish_state()
        now = time.monotonic()
        if now - self._stats_logged >= 10.0 and len(self._sent_times) > 10:
            self._stats_logged = now
            self.log_setpoint_stats(level='debug')

    def _publish_state(self) -> None:
        out = self._last_out
        if out is None:
            return
        self._state_dirty = False
        snap = self.link.snapshot()
        msg = ExecutorState()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.header.frame_id = self._p['frame_id']
        msg.state = int(out.state)
        msg.state_name = out.state.name
        msg.detail = out.detail
        msg.armed = snap.armed
        msg.flight_mode = px4.mode_name(snap.custom_mode)
        msg.waypoint_index = int(out.waypoint_index)
        msg.distance_to_goal = float(out.distance_to_goal)
        msg.link_ok = snap.link_ok(self._now(), self._p['link_timeout'])
        self.state_pub.publish(msg)

    def _on_pose_timer(self) -> None:
        snap = self.link.snapshot()
        if snap.position_time is None or snap.position_time == self._last_pose_time:
            return
        self._last_pose_time = snap.position_time
        x, y, z = self.frame.to_map(snap.position_ned)
        qw, qx, qy, qz = self.frame.attitude_enu(snap.attitude)
        msg = PoseStamped()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.header.frame_id = self._p['frame_id']
        msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = x, y, z
        o = msg.pose.orientation
        o.w, o.x, o.y, o.z = qw, qx, qy, qz
        self.pose_pub.publish(msg)

    def _on_path(self, msg: Path) -> None:
        pts = [(p.pose.position.x, p.pose.position.y, p.pose.position.z) for p in msg.poses]
        frame = msg.header.frame_id or (msg.poses[0].header.frame_id if msg.poses else '')
        # Per-pose frames must agree with the path's.
        for i, ps in enumerate(msg.poses):
            if ps.header.frame_id and ps.header.frame_id != frame:
                frame = f'{frame} (pose {i}: {ps.header.frame_id})'
                break
        # When the planner published it: a latched path older than this executor is not
        # an order to fly by itself (a restart must not relaunch an old mission).
        stamp = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        with self._lock:
            try:
                self.controller.set_path(pts, frame, stamp=stamp)
                self.get_logger().info(f'path accepted: {len(pts)} poses in {frame!r}')
            except PathRejected as e:
                if not pts:  # the planner's way of saying "no safe path: stop"
                    self.get_logger().warning('empty path received (the planner has no '
                                              'safe path): holding')
                else:
                    self.get_logger().error(f'path REJECTED ({len(pts)} poses): {e}; holding')
            self._state_dirty = True

    def _on_mocap(self, msg: PoseStamped) -> None:
        if msg.header.frame_id and msg.header.frame_id != self._p['frame_id']:
            return
        t = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        if t <= 0.0:
            t = self._now()
        if not self._mocap.accept(t):
            return
        p, o = msg.pose.position, msg.pose.orientation
        try:
            v = pose_to_vision((p.x, p.y, p.z), (o.w, o.x, o.y, o.z), self.frame.origin)
        except BadPose as e:
            self.get_logger().warning(f'mocap pose dropped: {e}', throttle_duration_sec=2.0)
            return
        usec = int(self._now() * 1e6)
        if self.link.send_vision(usec, v.position_ned, v.rpy_ned):
            self.mocap_forwarded += 1

    def _on_start(self, request, response):
        with self._lock:
            if self.controller.path is None:
                response.success, response.message = False, 'no valid path to fly'
            else:
                self.controller.request_start()
                response.success, response.message = True, 'start requested'
        return response

    def _on_land(self, request, response):
        with self._lock:
            st = self.controller.state
            if st in (State.TAKEOFF, State.FOLLOWING, State.HOLDING, State.ERROR) \
                    and self.controller.in_control:
                self.controller.request_land()
                response.success, response.message = True, 'land requested'
            else:
                response.success, response.message = False, f'not flying ({st.name})'
        return response

    # -- stats ----------------------------------------------------------------------------

    def setpoint_stats(self) -> dict:
        t = list(self._sent_times)
        if len(t) < 3:
            return {'n': len(t)}
        d = sorted(b - a for a, b in zip(t, t[1:]))

        def q(f):
            return d[min(len(d) - 1, int(round(f * (len(d) - 1))))]
        return {'n': len(t), 'rate': (len(t) - 1) / (t[-1] - t[0]) if t[-1] > t[0] else math.nan,
                'mean': statistics.fmean(d), 'p50': q(0.5), 'p99': q(0.99), 'max': d[-1]}

    def log_setpoint_stats(self, level: str = 'info') -> None:
        s = self.setpoint_stats()
        if s.get('n', 0) < 3:
            return
        line = (f"SETPOINT STATS: n={s['n']} rate={s['rate']:.2f} Hz "
                f"p50={s['p50'] * 1e3:.2f} ms p99={s['p99'] * 1e3:.2f} ms "
                f"max={s['max'] * 1e3:.2f} ms")
        if level == 'debug':
            self.get_logger().debug(line)
        else:
            self.get_logger().info(line)

    def destroy_node(self):
        s = self.setpoint_stats()
        if s.get('n', 0) >= 3:
            # After a SIGINT the context is gone and /rosout with it: print instead.
            print(f"[executor] SETPOINT STATS (final): n={s['n']} rate={s['rate']:.2f} Hz "
                  f"p50={s['p50'] * 1e3:.2f} ms p99={s['p99'] * 1e3:.2f} ms "
                  f"max={s['max'] * 1e3:.2f} ms", flush=True)
        self.link.close()
        return super().destroy_node()


def main(args=None):
    rclpy.init(args=args)
    try:
        node = ExecutorNode()
    except (ValueError, LinkError) as e:
        rclpy.logging.get_logger('executor').fatal(f'cannot start: {e}')
        rclpy.try_shutdown()
        return 2
    executor = MultiThreadedExecutor(num_threads=4)
    executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    import sys
    sys.exit(main())
