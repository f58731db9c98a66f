"""Executor node: flies ``planned_path`` on PX4 (SITL, QAV250 or the embedded simulator).

Thin adapter around the pure modules: :class:`~fm_planner_exec.mavlink_link.MavlinkLink`
(the MAVLink side), :class:`~fm_planner_exec.offboard.OffboardController` (decisions) and
:class:`~fm_planner_exec.local_frame.LocalFrame` (map ENU <-> PX4 local NED).

Topics (relative names):
    sub ``planned_path`` (nav_msgs/Path, transient-local reliable): a new path replaces
        the current one; a path with NaN, out-of-geofence points or a wrong frame is
        rejected and the vehicle holds; an empty path is the planner's "no safe path"
        and also makes it hold.
        Paths stamped before the executor started, older than ``max_path_age`` at
        receipt, or (once a goal was seen) ending elsewhere than the latest
        ``goal_pose`` are ignored: the topic is latched and a restarted executor must
        not fly a leftover. A path that fails the safety monitor's check against the
        latest obstacles is rejected.
    sub ``obstacles`` (fm_planner_msgs/ObstacleArray, map, reliable): the latest
        obstacles; every message runs the safety monitor at once (see
        :mod:`fm_planner_exec.safety_monitor`), and so does every control period.
        Each message handled is acked on ``executor/obstacles_seen`` (std_msgs/Header,
        the message's stamp, reliable): a lockstep simulator with the camera holds its
        clock until the executor has seen a frame's obstacles.
    pub ``executor/path_seen`` (std_msgs/Header, reliable, latched): the stamp of every
        ``planned_path`` message handled (taken, refused or ignored): a lockstep
        simulator holds its clock until the executor has the planner's newest path.
    sub ``goal_pose`` (PoseStamped, map, reliable): the goal paths must end at.
    sub ``mocap/pose`` (geometry_msgs/PoseStamped, map ENU): forwarded to PX4 as
        VISION_POSITION_ESTIMATE at ``mocap_forward_rate_hz``.
    pub ``vehicle/pose`` (PoseStamped, map ENU, sensor QoS), ``executor/state``
        (fm_planner_msgs/ExecutorState, reliable, transient local (depth 10); 10 Hz and
        on every change).
Services: ``executor/start``, ``executor/land`` (std_srvs/Trigger).

The setpoint stream runs on its own timer in its own callback group; path handling,
state publishing and mocap forwarding run in other groups, and MAVLink I/O in the link's
threads. In lockstep the node takes its sim time from the simulator over the MAVLink
link (not ``/clock``), and the setpoint tick and the state and pose publications run on
the link's receive thread where that time arrives (one wake per tick), beside the
callbacks (one lock for both). The node spins on one thread by
default (``spin_threads``): every callback is short, and rclpy's multi-threaded executor
cost more than it gave (on PX4 SITL at 200 Hz: 67.5 Hz sent with 4 threads, 199.9 Hz with
one).
"""

from __future__ import annotations

import math
import statistics
import threading
import collections
import time
from collections import deque

from fm_planner_core.params import ParamSpec
from fm_planner_ros.conversions import stamp_s
from fm_planner_ros.node import FmpNode, run_node
from fm_planner_ros.lockstep import PATH_SEEN_TOPIC, path_seen_qos
from fm_planner_ros.params import NodeParameters
from fm_planner_ros.runtime import scheduling
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.clock import ClockType, JumpThreshold
from rclpy.duration import Duration
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy,
                       qos_profile_sensor_data)
from rclpy.time import Time

from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from std_msgs.msg import Header
from std_srvs.srv import Trigger
from fm_planner_core.frames import quat_from_yaw
from fm_planner_core.geometry import Box
from fm_planner_msgs.msg import ExecutorState, ObstacleArray

from . import px4
from .follower import FollowerConfig
from .local_frame import LocalFrame
from .mavlink_link import LinkError, MavlinkLink
from .mocap import BadPose, Downsampler, pose_to_vision
from .offboard import OffboardConfig, OffboardController, State
from .safety import Geofence, PathRejected, check_path_fresh
from .safety_monitor import PERCEPTION_MODES, CameraFrustum, MonitorConfig, SafetyMonitor

#: Lockstep: states in which the vehicle is on the ground and the executor only waits
#: (``lockstep_idle_period``).
_GROUND_STATES = (State.CONNECTING, State.IDLE, State.LANDED)


def lockstep_idle(state: State, in_control: bool, sends: bool,
                  goal_out: bool = False) -> bool:
    """Lockstep: whether a tick that sent nothing (``sends`` False) may be followed by
    the next one ``lockstep_idle_period`` later: on the ground, or landing in AUTO.LAND
    (PX4 lands by itself and no stream is ours: touchdown, its land detector and the
    disarm took 3.5-4 s of sim time a mission at every setpoint period, a sixth of a
    visibility mission's ticks). Not while IDLE with a goal out (``goal_out``): its
    path is coming, and the simulator waits at real time for this node to take it."""
    if sends or (state == State.IDLE and goal_out):
        return False
    return state in _GROUND_STATES or (state == State.LANDING and not in_control)


#: A link timeout at or below PX4's heartbeat period reports LINK_LOST whenever one beat
#: is late [s].
HEARTBEAT_PERIOD = px4.HEARTBEAT_PERIOD

#: The executor's parameters (ranges, choices and lengths are checked on start and change).
_OC, _FC = OffboardConfig(), FollowerConfig()     # defaults live in the dataclasses

PARAMS = (
    ParamSpec('connection', 'udpin:0.0.0.0:14540', 'pymavlink connection string (udpin:HOST:PORT '
              'for SITL, /dev/ttyTHS0 for the QAV250 TELEM2)', read_only=True),
    ParamSpec('baud', 921600, 'serial baud rate (ignored for UDP)', 9600, 3000000, read_only=True),
    ParamSpec('target_system', 1, 'vehicle MAVLink system id', 1, 255, read_only=True),
    ParamSpec('target_component', 1, 'vehicle MAVLink component id', 0, 255, read_only=True),
    ParamSpec('source_system', 1, 'our MAVLink system id', 1, 255, read_only=True),
    ParamSpec('source_component', 191, 'our MAVLink component id (191 = onboard computer)',
              1, 255, read_only=True),
    ParamSpec('frame_id', 'map', 'frame of accepted paths and of published poses', read_only=True),
    ParamSpec('setpoint_rate_hz', 20.0, 'setpoint stream rate [Hz]', 2.0, 250.0, read_only=True),
    ParamSpec('lockstep', False, 'with use_sim_time and the embedded simulator in lockstep: '
              'after every control tick tell the simulator (MAVLink SYSTEM_TIME) the sim time '
              'of the next one, so sim time never runs past a tick this node has not made',
              read_only=True),
    ParamSpec('lockstep_idle_period', 0.5, 'lockstep: on the ground with nothing to stream '
              '(waiting for the link or a path, landed, or landing in AUTO.LAND; not IDLE '
              'with a goal out) the next tick comes this much sim time later [s] instead '
              'of one setpoint period (0: every period). Sim time '
              'does not wait for ticks that decide nothing; take-off is at most this late '
              '(ACT counts from take-off)', 0.0, 5.0, read_only=True),
    ParamSpec('spin_threads', 1, 'threads spinning the node (lockstep: always 1, callbacks in '
              'arrival order, deterministic). 1 by default: on PX4 SITL at 200 Hz one thread '
              'sent 199.9 Hz (p99 interval 6.8 ms), four 67.5 Hz (rclpy\'s multi-threaded '
              'executor spends the GIL on its own bookkeeping)', 1, 16, read_only=True),
    ParamSpec('takeoff_altitude', 0.0, 'takeoff altitude in the map [m]; 0 = the path\'s first z '
              '(0.5 m without a path)', 0.0, 10.0, read_only=True),
    ParamSpec('cruise_speed', 1.0, 'speed along the path [m/s]', 0.05, 5.0),
    ParamSpec('lookahead', 1.0, 'most the setpoint leads the vehicle along the path [m]',
              0.1, 5.0),
    ParamSpec('max_accel', 0.7, 'path follower acceleration / braking [m/s^2]', 0.1, 5.0),
    ParamSpec('goal_tolerance', 0.3, 'goal reached within this distance [m]', 0.05, 2.0),
    ParamSpec('velocity_feedforward',
              True, 'send the path velocity as feed-forward with positions'),
    ParamSpec('yaw_mode', 'path', "'path' (face along the path) or 'fixed' (keep takeoff "
              "heading)", choices=('path', 'fixed')),
    ParamSpec('land_at_goal', True, 'NAV_LAND at the goal (false: hold there)'),
    ParamSpec('climb_speed', _OC.climb_speed, 'takeoff height setpoint rise rate [m/s]',
              0.05, 3.0, read_only=True),
    ParamSpec('takeoff_xy_tolerance', _OC.takeoff_xy_tolerance, 'takeoff completes only '
              'this close to the lift-off point horizontally [m]', 0.05, 2.0, read_only=True),
    ParamSpec('land_descent_speed', _OC.land_descent_speed, 'offboard descent rate over the '
              'landing point before NAV_LAND [m/s]', 0.05, 3.0, read_only=True),
    ParamSpec('land_handover_height', _OC.land_handover_height, 'height above the ground '
              'where the offboard descent hands over to NAV_LAND [m] (0: NAV_LAND at once)',
              0.0, 5.0, read_only=True),
    ParamSpec('land_mode', _OC.land_mode, "'handover': offboard descent to "
              "land_handover_height, then NAV_LAND; 'touchdown': offboard descent to the "
              "ground, NAV_LAND once PX4 detects it", choices=('handover', 'touchdown'),
              read_only=True),
    ParamSpec('land_xy_tolerance', _OC.land_xy_tolerance, 'NAV_LAND is sent once this close '
              'to the landing point horizontally [m] ...', 0.02, 2.0, read_only=True),
    ParamSpec('land_settle_timeout', _OC.land_settle_timeout, '... or after this long at the '
              'handover height anyway [s]', 0.5, 120.0, read_only=True),
    ParamSpec('new_goal_distance', _OC.new_goal_distance, 'a path whose goal is within this '
              'of the goal of a flight that ended is a replan for it and never starts a '
              'flight by itself [m]', 0.05, 10.0, read_only=True),
    ParamSpec('ready_timeout', _OC.ready_timeout, 'a command PX4 answers TEMPORARILY_REJECTED '
              '(not ready yet) is asked again for this long [s]', 1.0, 600.0, read_only=True),
    ParamSpec('fence_breach_margin', _OC.fence_breach_margin, 'outside the body-shrunk '
              'geofence by more than this the vehicle stops and holds inside [m]', 0.0, 5.0,
              read_only=True),
    ParamSpec('response_time', _FC.response_time, "the vehicle's velocity response time [s] "
              '(sets the corner speed)', 0.05, 5.0, read_only=True),
    ParamSpec('corner_tolerance', _FC.corner_tolerance, 'how far the vehicle may leave the '
              'path at a corner [m]; with response_time it sets the corner speed', 0.01, 2.0,
              read_only=True),
    ParamSpec('min_corner_speed', _FC.min_corner_speed, 'lowest speed through a sharp corner '
              '[m/s] (capped by cruise_speed)', 0.02, 5.0, read_only=True),
    ParamSpec('announce_gcs', True, 'also send a GCS heartbeat (PX4 sends STATUSTEXT, e.g. '
              'why it refused to arm, only on links where it heard a GCS)', read_only=True),
    ParamSpec('timesync', False, "answer the vehicle's TIMESYNC requests, so PX4 fuses "
              'forwarded mocap poses at their capture time (off: PX4 stamps them on arrival; '
              'its effect on PX4 SITL is not measured yet)', read_only=True),
    ParamSpec('timesync_rate_hz', 0.0, "rate [Hz] the vehicle is asked to send TIMESYNC "
              'requests at (with timesync on; 0: do not ask, PX4 keeps its own rate)',
              0.0, 200.0, read_only=True),
    ParamSpec('auto_start', True, 'arm and take off as soon as a valid path arrives'),
    ParamSpec('link_timeout', 2.5, 'vehicle heartbeat timeout before LINK_LOST [s] (PX4 beats at '
              '1 Hz: 2.5 s survives one lost heartbeat)', 0.5, 10.0, read_only=True),
    ParamSpec('pre_stream_time', 1.0, 'hold setpoints streamed before OFFBOARD is requested [s]',
              1.0, 10.0, read_only=True),
    ParamSpec('geofence.x', [-3.5, 3.5], 'geofence x range, map ENU [m]',
              length=2, read_only=True),
    ParamSpec('geofence.y', [-8.5, 8.5], 'geofence y range, map ENU [m]',
              length=2, read_only=True),
    ParamSpec('geofence.z', [0.0, 3.0], 'geofence z range, map ENU [m]', length=2, read_only=True),
    ParamSpec('max_speed', 2.0, 'hard cap on commanded speed [m/s]', 0.1, 10.0, read_only=True),
    ParamSpec('local_origin_enu', [0.0, 0.0, 0.0], "map position of PX4's local NED origin [m]",
              length=3, read_only=True),
    ParamSpec('mocap_forward_rate_hz', 30.0, 'VISION_POSITION_ESTIMATE rate from mocap/pose [Hz]',
              30.0, 50.0, read_only=True),
    ParamSpec('state_rate_hz', 10.0, 'executor/state publication rate [Hz]',
              1.0, 50.0, read_only=True),
    ParamSpec('pose_rate_hz', 50.0, 'vehicle/pose and executor/setpoint publication rate '
              '[Hz] (at most one per new position estimate)', 1.0, 200.0, read_only=True),
    # -- safety (fm_planner_exec/safety_monitor.py, README "Safety") --------------------
    ParamSpec('perception', 'camera',
              "where obstacles come from: 'camera' (the detector: the speed "
              "is bounded by what the camera has seen, stale perception stops the "
              "vehicle) or 'known_map' (obstacles given, e.g. ground truth)",
              choices=PERCEPTION_MODES, read_only=True),
    ParamSpec('clearance',
              0.7, 'obstacle surface to vehicle centre incl. the body radius [m] (the '
              "planner's clearance)", 0.0, 5.0),
    ParamSpec('clearance_mode', 'surface', "'surface' or 'center' (the planner's "
              "clearance_mode)", choices=('surface', 'center')),
    ParamSpec('replan_tolerance', 0.1, 'a path is invalidated only below clearance - this [m] '
              "(detection jitter must not brake; the planner's replan_tolerance)", 0.0, 2.0),
    ParamSpec('body_radius',
              0.2, 'vehicle radius [m]: the geofence is shrunk by it, and no path may '
              'come closer to an obstacle', 0.0, 1.0),
    ParamSpec('stop_margin', 0.15, 'a safety stop holds this far before the first violating path '
              'point [m]', 0.0, 2.0),
    ParamSpec('known_free_horizon',
              5.0, 'camera views older than this no longer count as known free '
              'space [s]', 0.1, 60.0),
    ParamSpec('known_margin', 0.3, 'the vehicle can always stop this far before unseen space [m]',
              0.0, 5.0),
    ParamSpec('perception_timeout', 2.0, 'camera perception: no obstacles message for this long = '
              'stale, the vehicle slows to a stop [s]', 0.1, 30.0),
    ParamSpec('max_hold_time',
              60.0, 'a hold without a safe path longer than this ends the mission: '
              'land [s]', 1.0, 3600.0),
    ParamSpec('look_yaw_rate', 0.3, 'yaw rate of the look-around sweep while holding [rad/s]',
              0.05, 2.0),
    ParamSpec('look_yaw_range', 1.57, 'the sweep turns this far either side [rad]', 0.1, 3.14),
    ParamSpec('max_path_age', 5.0, 'paths older than this at receipt are ignored [s]', 0.1, 600.0),
    ParamSpec('camera.hfov_deg', 55.0, 'camera horizontal field of view [deg] (the sim camera: '
              '640 px, fx 615)', 10.0, 170.0, read_only=True),
    ParamSpec('camera.vfov_deg', 42.6, 'camera vertical field of view [deg]',
              10.0, 170.0, read_only=True),
    ParamSpec('camera.min_range', 0.3, "depth camera's shortest range [m] (detector min_range)",
              0.0, 5.0, read_only=True),
    ParamSpec('camera.max_range', 8.0, "depth used for obstacles up to [m] (detector max_range)",
              0.5, 50.0, read_only=True),
    ParamSpec('camera.mount_xyz', [0.1, 0.0, 0.0], 'camera optical centre in base_link (FLU) [m]',
              length=3, read_only=True),
    ParamSpec('camera.mount_pitch', 0.0, 'camera pitch, > 0 looks down [rad]',
              -1.6, 1.6, read_only=True),
)


class ExecutorNode(FmpNode):
    def __init__(self, **kwargs):
        super().__init__('executor', **kwargs)
        self.params = NodeParameters(self, PARAMS, validator=self._validated,
                                     on_change=self._on_params)
        p = self._p = dict(self.params.values)
        self.frame = LocalFrame(p['local_origin_enu'])
        self.monitor = SafetyMonitor(self._monitor_config(p))
        self.controller = OffboardController(self._make_config(p), self.monitor)
        # One lock for the controller, the monitor and the state publication: callbacks
        # run in several groups of a MultiThreadedExecutor.
        self._lock = threading.Lock()
        #: Lockstep: held by the link's receive thread while it runs a tick; closing
        #: stops it for good (see _on_link_sim_time).
        self._tick_lock = threading.Lock()
        self._closing = False
        self.context.on_shutdown(self._on_context_shutdown)
        self._started_at = self._now()
        self._goal: tuple | None = None
        self._warn_link_timeout(p['link_timeout'])
        self._sim_time = bool(self.get_parameter('use_sim_time').value)

        self.link = MavlinkLink(p['connection'], p['baud'], p['target_system'],
                                p['target_component'], p['source_system'],
                                p['source_component'], clock=self._link_now,
                                log=self._link_log,
                                announce_gcs=p['announce_gcs'],
                                timesync_rate_hz=p['timesync_rate_hz'],
                                answer_timesync=p['timesync'],
                                on_sim_time=self._on_link_sim_time if p['lockstep'] else None)
        self.link.open()

        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL,
                             history=HistoryPolicy.KEEP_LAST)
        # Transient local: a reader that asks for it (a mission runner started with this
        # node) gets the last states sent before it matched, instead of waiting for the
        # next periodic one (2 Hz in a lockstep mission, sim time running at real time
        # until the goal: 0.5 s of every mission's wall time). Volatile readers match too.
        state_qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                               durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.pose_pub = self.create_publisher(PoseStamped, 'vehicle/pose',
                                              qos_profile_sensor_data)
        self.state_pub = self.create_publisher(ExecutorState, 'executor/state', state_qos)
        # What the vehicle is told (map ENU), at the pose rate: for plots and diagnosis.
        self.setpoint_pub = self.create_publisher(PoseStamped, 'executor/setpoint',
                                                  qos_profile_sensor_data)

        self._sp_group = MutuallyExclusiveCallbackGroup()
        self._io_group = MutuallyExclusiveCallbackGroup()
        self._mocap_group = MutuallyExclusiveCallbackGroup()
        self._obstacle_group = MutuallyExclusiveCallbackGroup()
        self.create_subscription(Path, 'planned_path', self._on_path, latched,
                                 callback_group=self._io_group)
        # Same QoS as the planner's subscriptions (reliable, volatile, depth 5).
        reliable = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE,
                              durability=DurabilityPolicy.VOLATILE,
                              history=HistoryPolicy.KEEP_LAST)
        self.create_subscription(ObstacleArray, 'obstacles', self._on_obstacles, reliable,
                                 callback_group=self._obstacle_group)
        self._seen_pub = self.create_publisher(Header, 'executor/obstacles_seen', reliable)
        self._path_seen_pub = self.create_publisher(Header, PATH_SEEN_TOPIC, path_seen_qos())
        self.create_subscription(PoseStamped, 'goal_pose', self._on_goal, reliable,
                                 callback_group=self._io_group)
        self._mocap = Downsampler(p['mocap_forward_rate_hz'])
        self.mocap_forwarded = 0
        #: (age at forwarding [s], wall gap since the previous forward [s]) per mocap pose:
        #: the position source PX4 fuses, so its latency and stalls are logged at exit.
        self._mocap_timing: collections.deque = collections.deque(maxlen=20000)
        self._mocap_last_wall: float | None = None
        self.create_subscription(PoseStamped, 'mocap/pose', self._on_mocap,
                                 qos_profile_sensor_data, callback_group=self._mocap_group)
        self.create_service(Trigger, 'executor/start', self._on_start,
                            callback_group=self._io_group)
        self.create_service(Trigger, 'executor/land', self._on_land,
                            callback_group=self._io_group)

        self._period = 1.0 / p['setpoint_rate_hz']
        self.lockstep = bool(p['lockstep'])
        #: Threads :func:`main` spins this node with.
        self.spin_threads = 1 if self.lockstep else int(p['spin_threads'])
        if self.lockstep and not self.get_parameter('use_sim_time').value:
            self.get_logger().warning('lockstep is on but use_sim_time is off: acks carry '
                                      'wall-clock times the simulator cannot use')
        self._last_out = None
        self._state_dirty = True
        self._last_pose_time = None
        self._sent_times: deque = deque(maxlen=200_000)
        self._stats_logged = 0.0
        self._sp_timer = None
        if self.lockstep:
            # One wake per control tick: the tick, and the state and pose publications
            # due with it, run where /clock sets the sim time (a clock jump callback)
            # instead of on three sim-time timers, each its own wake of the executor
            # after the /clock message's (2.9 waits per tick -> 1; the wait set is most
            # of this node's CPU in a lockstep flight). Due times as rclpy's timers
            # keep them: multiples of the period [ns] from sim time 0.
            self._ticks = [[int(period * 1e9), 0, fn] for period, fn in (
                (self._period, self._on_setpoint_timer),
                (1.0 / p['state_rate_hz'], self._on_state_timer),
                (1.0 / p['pose_rate_hz'], self._on_pose_timer))]
            for t in self._ticks:
                t[1] = t[0]
            #: Setpoint periods per tick while idle on the ground (lockstep_idle_period).
            self._idle_ticks = max(1, math.ceil(p['lockstep_idle_period'] / self._period
                                                - 1e-9))
            self._tick_jump = self.get_clock().create_jump_callback(
                JumpThreshold(min_forward=Duration(nanoseconds=1), min_backward=None,
                              on_clock_change=False),
                post_callback=self._on_sim_time)
            # Sim time comes over the MAVLink link, not /clock: the simulator sends it
            # where it waits for this node's tick, after that time's telemetry, and the
            # receive thread runs the tick (_on_link_sim_time). A /clock message cost
            # about 0.6 ms of CPU between the two processes (publish, and the executor's
            # wait-set rebuild to receive it), once per tick.
            self._time_source.detach_node()
        else:
            self._sp_timer = self.create_timer(self._period, self._on_setpoint_timer,
                                               callback_group=self._sp_group)
            self.create_timer(1.0 / p['state_rate_hz'], self._on_state_timer,
                              callback_group=self._io_group)
            self.create_timer(1.0 / p['pose_rate_hz'], self._on_pose_timer,
                              callback_group=self._io_group)
        self.get_logger().info(
            f"executor up: {p['connection']} at {p['setpoint_rate_hz']:.0f} Hz, cruise "
            f"{p['cruise_speed']} m/s, lookahead {p['lookahead']} m, "
            f"{'land' if p['land_at_goal'] else 'hold'} at goal, geofence x{p['geofence.x']} "
            f"y{p['geofence.y']} z{p['geofence.z']} (shrunk by body_radius "
            f"{p['body_radius']} m), perception {p['perception']}, scheduling "
            f"{scheduling()}")

    # -- parameters -----------------------------------------------------------------------

    @staticmethod
    def _validated(p: dict) -> dict:
        """``p`` (types and ranges already checked) when its values fit together."""
        problem = ExecutorNode._validate(p)
        if problem:
            raise ValueError(problem)
        return p

    @staticmethod
    def _validate(p: dict) -> str:
        try:
            for axis in 'xyz':
                r = list(p[f'geofence.{axis}'])
                if len(r) != 2:
                    return f'geofence.{axis} must be [lo, hi]'
            Geofence(tuple(p['geofence.x']), tuple(p['geofence.y']), tuple(p['geofence.z']))
            LocalFrame(p['local_origin_enu'])
            ExecutorNode._follower_config(p)
            ExecutorNode._monitor_config(p)
            Geofence(tuple(p['geofence.x']), tuple(p['geofence.y']),
                     tuple(p['geofence.z'])).shrunk(p['body_radius'])
        except (ValueError, TypeError) as e:
            return str(e)
        if not p['connection']:
            return 'connection must not be empty'
        return ''

    @staticmethod
    def _follower_config(p: dict) -> FollowerConfig:
        return FollowerConfig(cruise_speed=p['cruise_speed'], lookahead=p['lookahead'],
                              goal_tolerance=p['goal_tolerance'], max_accel=p['max_accel'],
                              max_speed=p['max_speed'],
                              velocity_feedforward=p['velocity_feedforward'],
                              yaw_mode=p['yaw_mode'], response_time=p['response_time'],
                              corner_tolerance=p['corner_tolerance'],
                              min_corner_speed=min(p['min_corner_speed'], p['cruise_speed']))

    def _make_config(self, p: dict) -> OffboardConfig:
        fol = self._follower_config(p)
        # The whole body stays inside: paths and setpoints are held to the shrunk fence.
        fence = Geofence(tuple(p['geofence.x']), tuple(p['geofence.y']),
                         tuple(p['geofence.z'])).shrunk(p['body_radius'])
        return OffboardConfig(follower=fol, geofence=fence, frame_id=p['frame_id'],
                              takeoff_altitude=p['takeoff_altitude'],
                              land_at_goal=p['land_at_goal'], auto_start=p['auto_start'],
                              link_timeout=p['link_timeout'],
                              pre_stream_time=p['pre_stream_time'],
                              setpoint_period=1.0 / p['setpoint_rate_hz'],
                              max_hold_time=p['max_hold_time'],
                              look_yaw_rate=p['look_yaw_rate'],
                              look_yaw_range=p['look_yaw_range'],
                              ground_z=p['local_origin_enu'][2],
                              climb_speed=p['climb_speed'],
                              takeoff_xy_tolerance=p['takeoff_xy_tolerance'],
                              land_descent_speed=p['land_descent_speed'],
                              land_handover_height=p['land_handover_height'],
                              land_xy_tolerance=p['land_xy_tolerance'],
                              land_mode=p['land_mode'],
                              land_settle_timeout=p['land_settle_timeout'],
                              new_goal_distance=p['new_goal_distance'],
                              ready_timeout=p['ready_timeout'],
                              fence_breach_margin=p['fence_breach_margin'])

    @staticmethod
    def _monitor_config(p: dict) -> MonitorConfig:
        cam = CameraFrustum(hfov=math.radians(p['camera.hfov_deg']),
                            vfov=math.radians(p['camera.vfov_deg']),
                            min_range=p['camera.min_range'], max_range=p['camera.max_range'],
                            mount_xyz=tuple(p['camera.mount_xyz']),
                            mount_pitch=p['camera.mount_pitch'])
        fol = FollowerConfig()
        return MonitorConfig(
            clearance=p['clearance'], clearance_mode=p['clearance_mode'],
            tolerance=min(p['replan_tolerance'], p['clearance']),
            body_radius=p['body_radius'], max_accel=p['max_accel'],
            response_time=fol.response_time, stop_margin=p['stop_margin'],
            perception=p['perception'], known_free_horizon=p['known_free_horizon'],
            known_margin=p['known_margin'], perception_timeout=p['perception_timeout'],
            # What the camera cannot see from the body: mount + min range + body.
            blind_radius=(abs(cam.mount_xyz[0]) + cam.min_range + p['body_radius']),
            max_speed=p['max_speed'], camera=cam)

    def _on_params(self, new: dict, changed: set) -> None:
        if 'link_timeout' in changed:
            self._warn_link_timeout(new['link_timeout'])
        with self._lock:
            self._p = dict(new)
            cfg = self._make_config(new)
            self.controller.config = cfg
            self.monitor.set_config(self._monitor_config(new))
            if self.controller.follower is not None:
                self.controller.follower.set_config(cfg.follower)

    # -- helpers --------------------------------------------------------------------------

    def _now(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _link_now(self) -> float | None:
        """The link's receive stamps [s]: None in sim time before the first /clock
        (ROS time 0), so nothing received then is taken for seconds old."""
        ns = self.get_clock().now().nanoseconds
        return None if ns == 0 and self._sim_time else ns * 1e-9

    def _warn_link_timeout(self, link_timeout: float) -> None:
        if link_timeout <= HEARTBEAT_PERIOD:
            self.get_logger().warning(
                f'link_timeout {link_timeout:.2f} s <= the heartbeat period '
                f'{HEARTBEAT_PERIOD:.1f} s: one late heartbeat reports LINK_LOST (use at '
                f'least {2.5 * HEARTBEAT_PERIOD:.1f} s)')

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

    def _on_link_sim_time(self, ns: int) -> None:
        """Lockstep: the simulator's clock [ns] from the link's receive thread; moves this
        node's ROS time there, which runs the jump callback (_on_sim_time) here.

        Never once the node is closing or its context is shut down (a SIGINT shuts it
        down from rclpy's signal handler): a tick on this thread then crashed the
        process in C (SIGSEGV at the end of 18 of 1,240 missions), so destroy_node waits
        for a tick in progress before anything is torn down."""
        with self._tick_lock:
            if (self._closing or getattr(self, '_tick_jump', None) is None
                    or not self.context.ok()):
                return
            if ns > self.get_clock().now().nanoseconds:
                self.get_clock().set_ros_time_override(Time(nanoseconds=ns,
                                                            clock_type=ClockType.ROS_TIME))

    def _on_context_shutdown(self) -> None:
        self._closing = True    # no lock: a tick in progress may be what waits for us

    def _on_sim_time(self, _jump) -> None:
        """Lockstep: sim time moved forward (the simulator's, from the link); run what is
        due (setpoint tick first)."""
        now = self.get_clock().now().nanoseconds
        for t in self._ticks:
            if now >= t[1]:
                # The next due time before the callback, as rcl does for a timer: the
                # setpoint tick's ack tells the simulator this one.
                t[1] = (now // t[0] + 1) * t[0]
                t[2]()

    def _on_setpoint_timer(self) -> None:
        if self.lockstep:
            self.link.drain()   # everything the simulator sent up to this tick's time
        now = self._now()
        vehicle = self.frame.vehicle(self.link.snapshot())
        with self._lock:
            out = self.controller.step(now, vehicle)
            # The ground measured at arming: every z from here on is relative to it.
            self.frame.ground_offset = self.controller.ground_offset
        with self.link.batch():     # the tick's messages in one datagram, in this order
            # Commands before the setpoint: a refusal must not hinge on packet order.
            for cmd in out.commands:
                self.link.send_command(cmd.command, cmd.params)
            if out.setpoint is not None:
                pos, yaw, vel = self.frame.setpoint_to_local(out.setpoint)
                if self.link.send_setpoint(pos, yaw, vel):
                    self._sent_times.append(now)
            if self.lockstep:
                # After the tick's commands and setpoint: let sim time run up to the
                # next tick (rcl already scheduled it when this callback began).
                tick = self._ticks[0]
                if self._idle_ticks > 1 and lockstep_idle(
                        out.state, self.controller.in_control,
                        out.setpoint is not None or bool(out.commands),
                        self._goal is not None):
                    # On the grid of idle periods (sim time 0, 0.5 s, ...), not a
                    # period after whenever this node happened to start: the ticks,
                    # and so the poses it publishes, fall at the same sim times
                    # however late it started.
                    idle = self._idle_ticks * tick[0]
                    tick[1] = -(-tick[1] // idle) * idle
                self.link.send_lockstep_ack(tick[1] * 1e-9)
        for level, text in out.logs:
            self._link_log(level, text)
        with self._lock:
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
        # Called from the setpoint group and the io group: the lock keeps the dirty flag,
        # the output and the message one consistent snapshot, and the messages in order.
        with self._lock:
            out = self._last_out
            if out is None:
                return
            self._state_dirty = False
            self.state_pub.publish(self._state_msg(out))

    def _state_msg(self, out) -> ExecutorState:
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
        msg.speed_bound = float(out.speed_bound)
        msg.hold_reason = out.hold_reason
        msg.gave_up = bool(out.gave_up)
        return msg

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
        with self._lock:
            sp = self._last_out.setpoint if self._last_out is not None else None
        if sp is not None:
            m = PoseStamped()
            m.header = msg.header
            m.pose.position.x, m.pose.position.y, m.pose.position.z = sp.position
            o = m.pose.orientation
            o.w, o.x, o.y, o.z = quat_from_yaw(sp.yaw)
            self.setpoint_pub.publish(m)

    def _on_path(self, msg: Path) -> None:
        try:
            self._take_path(msg)
        finally:
            self._path_seen_pub.publish(Header(stamp=msg.header.stamp))

    def _take_path(self, msg: Path) -> None:
        pts = [(p.pose.position.x, p.pose.position.y, p.pose.position.z) for p in msg.poses]
        frame = msg.header.frame_id or (msg.poses[0].header.frame_id if msg.poses else '')
        # Per-pose frames must agree with the path's.
        for i, ps in enumerate(msg.poses):
            if ps.header.frame_id and ps.header.frame_id != frame:
                frame = f'{frame} (pose {i}: {ps.header.frame_id})'
                break
        # When the planner published it: a latched path older than this executor is not
        # an order to fly by itself (a restart must not relaunch an old mission).
        stamp = stamp_s(msg.header.stamp)
        with self._lock:
            try:
                check_path_fresh(stamp, self._now(), self._started_at, self._p['max_path_age'],
                                 pts[-1] if pts else None, self._goal if pts else None,
                                 max(self._p['goal_tolerance'], 0.05))
            except PathRejected as e:
                # Not for us (now): ignored, the flight goes on as it was.
                self.get_logger().warning(f'path ignored ({len(pts)} poses): {e}')
                return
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

    def _on_obstacles(self, msg: ObstacleArray) -> None:
        try:
            self._take_obstacles(msg)
        finally:
            self._seen_pub.publish(Header(stamp=msg.header.stamp))

    def _take_obstacles(self, msg: ObstacleArray) -> None:
        if msg.header.frame_id and msg.header.frame_id != self._p['frame_id']:
            self.get_logger().warning(f'obstacles in frame {msg.header.frame_id!r} ignored '
                                      f"(expected {self._p['frame_id']!r})",
                                      throttle_duration_sec=5.0)
            return
        boxes = []
        for i, o in enumerate(msg.obstacles):
            try:
                boxes.append(Box((o.center.x, o.center.y, o.center.z),
                                 (o.size.x, o.size.y, o.size.z), id=o.id or str(i),
                                 label=o.label or 'unknown', confidence=float(o.confidence)))
            except ValueError as e:
                self.get_logger().warning(f'obstacle dropped: {e}', throttle_duration_sec=5.0)
        stamp = stamp_s(msg.header.stamp)
        now = self._now()
        with self._lock:
            viewed = self.monitor.set_obstacles(now, boxes, stamp if stamp > 0.0 else None)
            # Stop first, then think: a violation starts braking on the next setpoint.
            self.controller.safety_check(now)
        if not viewed and self._p['perception'] == 'camera' and self.monitor.messages > 1:
            self.get_logger().warning(
                'obstacles stamped where no vehicle pose is known: the camera view cannot be '
                'placed, its space does not count as seen (clocks differ?)',
                throttle_duration_sec=5.0)

    def _on_goal(self, msg: PoseStamped) -> None:
        if msg.header.frame_id and msg.header.frame_id != self._p['frame_id']:
            return
        p = msg.pose.position
        with self._lock:
            self._goal = (p.x, p.y, p.z)

    def _on_mocap(self, msg: PoseStamped) -> None:
        if msg.header.frame_id and msg.header.frame_id != self._p['frame_id']:
            return
        t = stamp_s(msg.header.stamp)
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
        now = self._now()
        # The capture time, not the send time: with time sync PX4 fuses the pose at the
        # moment it was measured, however long it took through DDS and this process.
        usec = self.link.stamp_usec(age=now - t)
        if self.link.send_vision(usec, v.position_ned, v.rpy_ned):
            self.mocap_forwarded += 1
            wall = time.monotonic()
            gap = 0.0 if self._mocap_last_wall is None else wall - self._mocap_last_wall
            self._mocap_last_wall = wall
            self._mocap_timing.append((now - t, gap))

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
        return {'n': len(t), 'rate': (len(t) - 1) / (t[-1] - t[0]) if t[-1] > t[0] else math.nan,
                'mean': statistics.fmean(d), 'p50': _quantile(d, 0.5),
                'p99': _quantile(d, 0.99), 'max': d[-1]}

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
        with self._tick_lock:       # no tick of the link's thread from here on
            self._closing = True
        s = self.setpoint_stats()
        if s.get('n', 0) >= 3:
            # After a SIGINT the context is gone and /rosout with it: print instead.
            print(f"[executor] SETPOINT STATS (final): n={s['n']} rate={s['rate']:.2f} Hz "
                  f"p50={s['p50'] * 1e3:.2f} ms p99={s['p99'] * 1e3:.2f} ms "
                  f"max={s['max'] * 1e3:.2f} ms", flush=True)
        m = mocap_stats(self._mocap_timing)
        if m:
            print(f"[executor] MOCAP STATS (final): {m}; TIMESYNC answered "
                  f"{self.link.timesync_replies}", flush=True)
        self.link.close()
        return super().destroy_node()


def _quantile(d, f: float):
    """The ``f`` quantile of the sorted, non-empty ``d`` (nearest rank)."""
    return d[min(len(d) - 1, int(round(f * (len(d) - 1))))]


def mocap_stats(timing) -> str:
    """'n=.. age p50/p99/max .. ms, gap p99/max .. ms' of (age, gap) pairs [s] ('' if
    fewer than 3)."""
    if len(timing) < 3:
        return ''
    ages = sorted(a * 1e3 for a, _ in timing)
    gaps = sorted(g * 1e3 for _, g in timing)
    return (f'n={len(ages)} age p50={_quantile(ages, 0.5):.1f} '
            f'p99={_quantile(ages, 0.99):.1f} max={ages[-1]:.1f} ms, '
            f'gap p99={_quantile(gaps, 0.99):.1f} max={gaps[-1]:.1f} ms')


def main(args=None):
    # In lockstep every callback runs on one thread, in arrival order: deterministic,
    # and a sim-time tick is not woken late by the multi-threaded executor.
    return run_node(ExecutorNode, 'executor', args=args,
                    threads=lambda node: node.spin_threads,
                    fatal=(ValueError, LinkError))


if __name__ == '__main__':
    import sys
    sys.exit(main())
