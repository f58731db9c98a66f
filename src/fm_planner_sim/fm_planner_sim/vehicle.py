"""The simulator process: PX4-like vehicle on a MAVLink UDP link, optional ROS ground truth.

Run ``vehicle --help`` for the flags; config/sim.yaml holds every default. The sim runs
on its own clock (sim time = ``speed_factor`` x wall time since start); physics, PX4
timers, telemetry rates and MAVLink ``time_boot_ms`` all use it, and ``--clock``
publishes it on ``/clock``. ``--no-ros`` makes a pure MAVLink process (rclpy is never
imported).

``--lockstep`` (as PX4 SITL's lockstep with its simulator): sim time advances only when
the nodes that must react have reacted, so a flight does not depend on machine load.
The executor (its ``lockstep`` parameter) ends every control tick with a SYSTEM_TIME
naming the sim time of its next tick; the simulator runs up to that time, sends it back
on the link (SYSTEM_TIME with ``time_unix_usec`` 0: the executor's clock, after that
time's telemetry), publishes it on ``/clock`` and waits for the next ack. While the
planner says it is busy (``planner/busy``, std_msgs/Bool), the clock stands still:
planning takes no sim time. With ``sim.lockstep_camera_rate_hz`` the camera is in
lockstep too: at each frame time the simulator publishes the pose on ``sim/camera_pose``
and holds the clock until the detector says it has handled the frame stamped with it
(``obstacles/frame_done``, std_msgs/Header) and, when the detector published obstacles
for it, until the planner and the executor have dealt with them
(``planner/obstacles_seen`` once the planner assessed them and replanned if it had to,
``executor/obstacles_seen``, ``mission/obstacles_seen`` from the runner). Hand-overs hold
it too (:meth:`RosBridge.handover_awaited`, ``fm_planner_ros.lockstep``): a goal the
runner said it sent, that goal's plan, and a path until the executor acks it on
``executor/path_seen``.
``--speed-factor`` then caps the speed (sim time / wall time) instead of setting it.
"""

from __future__ import annotations

import argparse
import copy
import dataclasses
import math
import os
import random
import select
import signal
import socket
import sys
import time
from pathlib import Path
from typing import Callable, Optional

import yaml

from fm_planner_core.frames import ned_to_enu, enu_to_ned, quat_ned_frd_to_enu_flu
from fm_planner_core.scenarios import load_scenario
# No rclpy in it (imported lazily by RosBridge): a --no-ros process stays without it.
from fm_planner_ros.lockstep import GOAL_MARK, PATH_SEEN_TOPIC, parse_path_mark, path_seen_qos

from .dynamics import ControlCommand, DynamicsParams, Quadrotor, VehicleState
from .ground_truth import GroundTruth, Report
from .mavlink_server import DEFAULT_RATES, MavlinkLink, MavlinkServer
from .px4_model import Px4Model, Px4Params

#: Built-in defaults; config/sim.yaml repeats them with comments.
DEFAULTS: dict = {
    'link': {'host': '127.0.0.1', 'send_port': 14540, 'listen_port': 14580,
             'bind_address': '0.0.0.0', 'sysid': 1, 'compid': 1,
             'statustext_to_gcs_only': True},
    'sim': {'scenario': 's1', 'start': None, 'start_yaw_deg': 0.0, 'speed_factor': 1.0,
            'physics_rate_hz': 250.0, 'estimator_bias_z': 0.0,
            'estimator_bias_z_range': None, 'position_noise_std': 0.0,
            'position_noise_tau': 2.0, 'seed': 0, 'max_lag_s': 0.1,
            'lockstep': False, 'lockstep_timeout_s': 10.0,
            'lockstep_planner_timeout_s': 120.0, 'lockstep_state_with_time': False,
            'lockstep_camera_rate_hz': 0.0, 'lockstep_camera_timeout_s': 5.0},
    'telemetry': {k.lower(): v for k, v in DEFAULT_RATES.items()},
    'px4': {f.name: f.default for f in dataclasses.fields(Px4Params)},
    'dynamics': {f.name: f.default for f in dataclasses.fields(DynamicsParams)},
    'ground_truth': {'vehicle_radius': 0.2, 'arrival_tolerance': 0.3, 'arrival_mode': 'xy',
                     'bounds_are_walls': True, 'bounds_tolerance': 0.1, 'timeout': 0.0},
    'ros': {'node_name': 'sim_vehicle', 'frame_id': 'map', 'pose_rate_hz': 50.0,
            'report_rate_hz': 2.0, 'clock_rate_hz': 250.0, 'clock': False,
            'coarse_clock_rate_hz': 0.0,
            'obstacles_rate_hz': 1.0},
}


class ConfigError(ValueError):
    """A config file or flag value the simulator cannot use."""


def default_config_path() -> Optional[Path]:
    """config/sim.yaml of the installed package (or of the source tree)."""
    try:
        from ament_index_python.packages import get_package_share_directory
        p = Path(get_package_share_directory('fm_planner_sim')) / 'config' / 'sim.yaml'
        if p.is_file():
            return p
    except Exception:  # not installed through ament: fall back to the source tree
        pass
    p = Path(__file__).resolve().parents[1] / 'config' / 'sim.yaml'
    return p if p.is_file() else None


def load_config(path: Optional[str | os.PathLike]) -> dict:
    """Defaults, overlaid with the YAML file at ``path`` (section by section)."""
    cfg = copy.deepcopy(DEFAULTS)
    if path is None:
        return cfg
    try:
        with open(path, encoding='utf-8') as f:
            data = yaml.safe_load(f) or {}
    except (OSError, yaml.YAMLError) as e:
        raise ConfigError(f'cannot read config {path}: {e}') from e
    if not isinstance(data, dict):
        raise ConfigError(f'config {path} must be a mapping of sections')
    for section, values in data.items():
        if section not in cfg:
            raise ConfigError(f'config {path}: unknown section {section!r} '
                              f'(known: {", ".join(cfg)})')
        if not isinstance(values, dict):
            raise ConfigError(f'config {path}: section {section!r} must be a mapping')
        unknown = set(values) - set(cfg[section])
        if unknown:
            raise ConfigError(f'config {path}: unknown keys in {section}: '
                              f'{", ".join(sorted(unknown))}')
        cfg[section].update(values)
    return cfg


class Simulator:
    """Everything but the sockets' pacing and ROS: model, physics, judge, MAVLink server.

    Args:
        cfg: a config as returned by :func:`load_config` (with flags applied).
        log: one-line logger.
        on_report: called with the new :class:`Report` whenever the result changes.
    """

    def __init__(self, cfg: dict, log: Callable[[str], None] = print,
                 on_report: Optional[Callable[[Report], None]] = None):
        self.cfg = cfg
        self.log = log
        self.on_report = on_report
        sim = cfg['sim']
        self.scenario = load_scenario(sim['scenario'])
        start = sim['start']
        if start is None:
            start = (self.scenario.start[0], self.scenario.start[1], 0.0)
        if len(start) != 3 or not all(math.isfinite(float(v)) for v in start):
            raise ConfigError(f'start must be three finite numbers, got {start!r}')
        self.start_enu = tuple(max(float(v), 0.0) if i == 2 else float(v)
                               for i, v in enumerate(start))
        self.rate = float(sim['physics_rate_hz'])
        if not (math.isfinite(self.rate) and self.rate >= 250.0):
            raise ConfigError(f'physics_rate_hz must be >= 250, got {self.rate}')
        self.dt = 1.0 / self.rate
        self.bias = (0.0, 0.0, float(sim['estimator_bias_z']))
        if not math.isfinite(self.bias[2]):
            raise ConfigError('estimator_bias_z must be finite')
        span = sim.get('estimator_bias_z_range')
        if span is not None:
            # PX4's ground z estimate differs per boot (SITL: -0.58..+0.71 m over 19
            # boots): a bias drawn per boot, from its own seeded stream (repeatable).
            try:
                lo, hi = (float(v) for v in span)
            except (TypeError, ValueError):
                raise ConfigError(f'estimator_bias_z_range must be [lo, hi], got {span!r}')
            if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
                raise ConfigError(f'estimator_bias_z_range must be finite lo <= hi, got {span!r}')
            draw = random.Random(f"bias-{int(sim['seed'])}").uniform(lo, hi)
            self.bias = (0.0, 0.0, self.bias[2] + draw)
        # Estimator error: a first-order Gauss-Markov drift (std sigma, time constant tau),
        # seeded, so runs are repeatable; sigma 0 = a perfect estimate.
        self.noise_std = float(sim['position_noise_std'])
        self.noise_tau = float(sim['position_noise_tau'])
        if not (math.isfinite(self.noise_std) and self.noise_std >= 0.0
                and math.isfinite(self.noise_tau) and self.noise_tau > 0.0):
            raise ConfigError('position_noise_std must be >= 0 and position_noise_tau > 0')
        cam_rate, cam_timeout = (float(sim['lockstep_camera_rate_hz']),
                                 float(sim['lockstep_camera_timeout_s']))
        if not (math.isfinite(cam_rate) and 0.0 <= cam_rate <= 1000.0
                and math.isfinite(cam_timeout) and cam_timeout > 0.0):
            raise ConfigError(f'lockstep_camera_rate_hz must be in [0, 1000] and '
                              f'lockstep_camera_timeout_s > 0, got {cam_rate}, {cam_timeout}')
        self.rng = random.Random(int(sim['seed']))
        self.noise = [0.0, 0.0, 0.0]
        self.model = Px4Model(Px4Params.from_dict(cfg['px4']))
        self.quad = Quadrotor(DynamicsParams.from_dict(cfg['dynamics']),
                              enu_to_ned(self.start_enu),
                              math.radians(float(sim['start_yaw_deg'])))
        self.truth = GroundTruth.from_config(cfg['ground_truth'], self.scenario)
        link = cfg['link']
        self.link = MavlinkLink(str(link['host']), int(link['send_port']),
                                int(link['listen_port']), str(link['bind_address']),
                                int(link['sysid']), int(link['compid']))
        self.server = MavlinkServer(self.link, self.model, cfg['telemetry'], log,
                                    bool(link['statustext_to_gcs_only']))
        self.server.state_with_time = bool(cfg['sim']['lockstep_state_with_time'])
        self.t = 0.0
        self.steps = 0
        #: The step [ns]: sim time on /clock is ``steps * dt_ns`` exactly (a float sum
        #: could land 1 ns before the tick a node waits for).
        self.dt_ns = int(round(self.dt * 1e9))
        self.cmd = ControlCommand(motors=False)
        self.est = self._estimate(self.quad.state)
        self.model.update(0.0, self.est)
        self._vision_logged = 0.0

    @property
    def t_ns(self) -> int:
        """Sim time [ns], exact."""
        return self.steps * self.dt_ns

    @property
    def offset(self) -> tuple[float, float, float]:
        """Estimate minus truth (NED) [m]: the constant bias plus the drift."""
        return (self.bias[0] + self.noise[0], self.bias[1] + self.noise[1],
                self.bias[2] + self.noise[2])

    def _estimate(self, s: VehicleState) -> VehicleState:
        """What PX4's estimator reports: the truth plus bias and drift (NED)."""
        if self.noise_std > 0.0:
            a = self.dt / self.noise_tau
            k = self.noise_std * math.sqrt(2.0 * a)
            self.noise = [n * (1.0 - a) + k * self.rng.gauss(0.0, 1.0) for n in self.noise]
        o = self.offset
        if o == (0.0, 0.0, 0.0):
            return s
        p = s.pos
        return dataclasses.replace(s, pos=(p[0] + o[0], p[1] + o[1], p[2] + o[2]))

    @property
    def pose_enu(self) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
        """True position (map, ENU) [m] and FLU attitude quaternion (w, x, y, z)."""
        s = self.quad.state
        return ned_to_enu(s.pos), quat_ned_frd_to_enu_flu(s.quaternion)

    def receive(self, wall_now: float) -> None:
        self.server.set_wall(wall_now)
        for msg, addr in self.link.receive(wall_now):
            self.server.handle(msg, addr, self.t)

    def step(self) -> None:
        """One physics step of ``dt`` [s]."""
        self.t += self.dt
        self.steps += 1
        m = self.model
        m.update(self.t, self.est)
        self.cmd = m.control()
        o = self.offset
        true_cmd = (self.cmd if o == (0.0, 0.0, 0.0)
                    else self.cmd.shifted((-o[0], -o[1], -o[2])))
        s = self.quad.step(self.dt, true_cmd)
        self.est = self._estimate(s)
        for e in m.pop_events():
            if not e.startswith(('INFO:', 'CRITICAL:', 'WARNING:')):
                self.log(e)  # statustexts are logged when sent
        self.server.flush_statustexts()
        self.server.tick(self.t, self.est, self.cmd)
        rep = self.truth.update(self.t, ned_to_enu(s.pos))
        if rep is not None:
            self.log(rep.log_line())
            if self.on_report is not None:
                self.on_report(rep)
        if m.vision_count and self.t - self._vision_logged >= 5.0:
            self._vision_logged = self.t
            self.log(f'VISION_POSITION_ESTIMATE: {m.vision_rate():.1f} Hz '
                     f'({m.vision_count} received)')

    def close(self) -> None:
        self.link.close()


def obstacle_array_msg(boxes, frame: str, stamp):
    """``sim/obstacles``: the scenario's true boxes as an ObstacleArray (imports ROS)."""
    from fm_planner_msgs.msg import Obstacle, ObstacleArray
    arr = ObstacleArray()
    arr.header.frame_id = frame
    arr.header.stamp = stamp
    for b in boxes:
        o = Obstacle(id=b.id, label=b.label, confidence=float(b.confidence))
        o.center.x, o.center.y, o.center.z = b.center
        o.size.x, o.size.y, o.size.z = b.size
        arr.obstacles.append(o)
    return arr


def report_msg(rep: Report, frame: str, stamp):
    """``sim/report``: a ground-truth :class:`Report` as a MissionReport (imports ROS)."""
    from fm_planner_msgs.msg import MissionReport
    msg = MissionReport()
    msg.header.stamp = stamp
    msg.header.frame_id = frame
    msg.result = int(rep.result)
    msg.detail = rep.detail
    msg.elapsed = float(rep.elapsed)
    msg.path_length = float(rep.path_length)
    msg.min_clearance = float(rep.min_clearance)
    msg.obstacle_id = rep.obstacle_id
    return msg


def pose_msg(position_enu, quat_enu, frame: str, stamp):
    """A PoseStamped of a map ENU position [m] and FLU attitude (w, x, y, z)."""
    from geometry_msgs.msg import PoseStamped
    msg = PoseStamped()
    msg.header.stamp = stamp
    msg.header.frame_id = frame
    p, q = msg.pose.position, msg.pose.orientation
    p.x, p.y, p.z = (float(v) for v in position_enu)
    q.w, q.x, q.y, q.z = (float(v) for v in quat_enu)
    return msg


#: Lockstep: the most wall time [s] the clock stands still for one hand-over (a goal on
#: its way to the simulator, to the planner's answer, a path to the executor's ack):
#: then it goes on without it (logged, counted as a wait given up).
HANDOVER_WALL_S = 5.0
#: Lockstep: the most wall time [s] the clock runs at real time for a goal's plan
#: (:meth:`RosBridge.plan_awaited`); then the speed cap again.
PLAN_AWAIT_WALL_S = 2.0


#: Lockstep camera: the nodes whose ``<name>/obstacles_seen`` acks the simulator waits for
#: after a frame whose obstacles the detector published (``mission``: the runner, which
#: sends the goal on the obstacle set of a frame).
OBSTACLE_CONSUMERS = ('planner', 'executor', 'mission')
#: Lockstep camera: a frame's pose goes again after this much wall time [s] without the
#: detector's ack (a frame takes tens of ms to render and handle, a few 100 ms loaded).
FRAME_RESEND_WALL_S = 1.0


class RosBridge:
    """Ground-truth topics (and /clock) for a :class:`Simulator`; imports rclpy lazily."""

    def __init__(self, sim: Simulator, ros_args: list[str], publish_clock: bool):
        import rclpy
        from fm_planner_ros.spinner import BackgroundSpinner
        from rclpy.qos import (DurabilityPolicy, QoSProfile, ReliabilityPolicy,
                               qos_profile_sensor_data)
        from rclpy.signals import SignalHandlerOptions
        from geometry_msgs.msg import PoseStamped
        from rosgraph_msgs.msg import Clock
        from fm_planner_msgs.msg import MissionReport, ObstacleArray
        # The message conversions only here: a --no-ros simulator loads no message modules.
        from fm_planner_ros.conversions import stamp_ns, time_from_ns

        self._rclpy = rclpy
        self._stamp_ns, self._time_from_ns = stamp_ns, time_from_ns
        self.sim = sim
        rc = sim.cfg['ros']
        rclpy.init(args=['vehicle', '--ros-args', *ros_args] if ros_args else None,
                   signal_handler_options=SignalHandlerOptions.NO)
        from fm_planner_ros.node import FmpNode
        self.node = FmpNode(str(rc['node_name']))
        self.frame = str(rc['frame_id'])
        self.use_sim_stamps = publish_clock
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.pose_pub = self.node.create_publisher(PoseStamped, 'sim/pose',
                                                   qos_profile_sensor_data)
        self.obst_pub = self.node.create_publisher(ObstacleArray, 'sim/obstacles', latched)
        self.report_pub = self.node.create_publisher(MissionReport, 'sim/report', latched)
        self.clock_pub = self.coarse_pub = None
        if publish_clock:
            clock_qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)
            self.clock_pub = self.node.create_publisher(Clock, '/clock', clock_qos)
            # /clock at most this often, for nodes that need no finer sim time than that
            # (remapped to it: the planner and the runner in lockstep). Each /clock
            # message wakes every node on sim time; in lockstep /clock goes at every
            # control tick (20-200 Hz of sim time).
            rate = float(rc['coarse_clock_rate_hz'])
            if rate > 0.0:
                from fm_planner_ros.runtime import COARSE_CLOCK_TOPIC
                self.coarse_pub = self.node.create_publisher(Clock, COARSE_CLOCK_TOPIC,
                                                             clock_qos)
                self._coarse_period_ns = int(round(1e9 / rate))
                self._coarse_next_ns = 0
        self._Clock = Clock
        #: Lockstep: whether the planner is planning (the clock stands still meanwhile).
        self.planner_busy = False
        self._clock_published = (-1, 0.0)   # (sim time [ns], wall time [s]) of the last /clock
        self._clock_readers_checked, self._clock_has_readers = -math.inf, False
        #: Lockstep hand-overs (:meth:`handover_awaited`): goals received (none yet: the
        #: sim runs at real time while the vehicle is ready and idle) and goals the
        #: runner said it sent (its GOAL_MARK acks); when [wall s, monotonic] the latest
        #: goal came and the latest planned path, empty ("no path") or not (None: none
        #: yet); the newest path stamp [ns] known (its own subscription or the planner's
        #: path mark) and the newest the executor acked (-1: none).
        self.goals, self.goals_announced = 0, 0
        self.goal_at: float | None = None
        self.answered_at: float | None = None
        self.path_ns, self.path_acked_ns = -1, -1
        self.lockstep = bool(sim.cfg['sim']['lockstep'])
        if self.lockstep:
            from std_msgs.msg import Bool, Header
            self.node.create_subscription(Bool, 'planner/busy', self._on_busy, latched)
            self.node.create_subscription(
                PoseStamped, 'goal_pose', self._on_goal,
                QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
            from nav_msgs.msg import Path
            self.node.create_subscription(Path, 'planned_path', self._on_path, latched)
            self.node.create_subscription(
                Header, PATH_SEEN_TOPIC, self._on_path_seen, path_seen_qos())
        #: Lockstep camera (``sim.lockstep_camera_rate_hz`` > 0): frame period [ns, sim],
        #: when the next frame is due [ns], the stamp of the frame out and not yet
        #: handled by the detector (None: none), the newest frame it handled [ns] and how
        #: many acks came. The acks wake :func:`run_lockstep` through ``wake_fd``.
        self.camera_period_ns = 0
        self.frame_pending_ns: int | None = None
        self.frame_done_ns = -1
        self.frame_acks = 0
        #: Newest frame [ns] whose obstacles the detector published, and the newest
        #: obstacles stamp [ns] each consumer has acked (absent: none yet; a consumer is
        #: waited for once it has acked once, as the detector).
        self.obstacles_out_ns = -1
        self.seen_ns: dict[str, int] = {}
        self._next_frame_ns = 0
        self._frame_published_wall = 0.0
        self.wake_fd = None
        rate = float(sim.cfg['sim']['lockstep_camera_rate_hz'])
        if self.lockstep and rate > 0.0:
            from std_msgs.msg import Header
            self.camera_period_ns = int(round(1e9 / rate))
            self.camera_pose_pub = self.node.create_publisher(
                PoseStamped, 'sim/camera_pose', QoSProfile(
                    depth=1, reliability=ReliabilityPolicy.RELIABLE))
            acks = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
            self.node.create_subscription(Header, 'obstacles/frame_done',
                                          self._on_frame_done, acks)
            for who in OBSTACLE_CONSUMERS:
                self.node.create_subscription(
                    Header, f'{who}/obstacles_seen',
                    lambda m, who=who: self._on_obstacles_seen(who, m), acks)
        if self.lockstep:
            # The acks (and goals, paths) wake run_lockstep's wait at once.
            self._wake_r, self._wake_w = socket.socketpair()
            self._wake_r.setblocking(False)
            self._wake_w.setblocking(False)
            self.wake_fd = self._wake_r.fileno()
        self.periods = {'pose': 1.0 / float(rc['pose_rate_hz']),
                        'report': 1.0 / float(rc['report_rate_hz']),
                        'clock': 1.0 / float(rc['clock_rate_hz']),
                        # Latched, and again at this rate: subscribers with volatile QoS
                        # (the planner and executor on `obstacles`, remapped to it for
                        # ground-truth missions) miss a message sent before they matched.
                        'obstacles': 1.0 / float(rc['obstacles_rate_hz'])}
        self.next = {k: 0.0 for k in self.periods}
        #: The earliest of ``next`` [s, sim] with and without /clock (``tick``'s
        #: argument): most physics steps publish nothing, and :meth:`tick` ends there.
        self._soonest = {True: -math.inf, False: -math.inf}
        self.publish_obstacles()
        # Only the node's own services (parameters) need spinning.
        self.spinner = BackgroundSpinner(self.node, period=0.1)

    def log(self, line: str) -> None:
        self.node.get_logger().info(line)

    def _on_busy(self, msg) -> None:
        self.planner_busy = bool(msg.data)

    def _on_goal(self, _msg) -> None:
        self.goal_at = time.monotonic()
        self.goals += 1
        self._wake()

    def _on_path(self, msg) -> None:
        self.path_ns = max(self.path_ns, self._stamp_ns(msg.header.stamp))
        self.answered_at = time.monotonic()
        self._wake()

    def _on_path_seen(self, msg) -> None:
        self.path_acked_ns = max(self.path_acked_ns, self._stamp_ns(msg.stamp))
        self._wake()

    def _on_frame_done(self, msg) -> None:
        ns = self._stamp_ns(msg.stamp)
        if msg.frame_id:
            self.obstacles_out_ns = max(self.obstacles_out_ns, ns)
        self.frame_done_ns = max(self.frame_done_ns, ns)
        self.frame_acks += 1
        self._wake()

    def _on_obstacles_seen(self, who: str, msg) -> None:
        # The marks first: the frame counts as dealt with only once what the ack says
        # is on its way (a goal, a path) is waited for.
        if msg.frame_id == GOAL_MARK:
            self.goals_announced += 1
        path = parse_path_mark(msg.frame_id)
        if path is not None:
            self.path_ns = max(self.path_ns, path)
        self.seen_ns[who] = max(self.seen_ns.get(who, -1), self._stamp_ns(msg.stamp))
        self._wake()

    def _wake(self) -> None:
        if self.wake_fd is None:
            return
        try:
            self._wake_w.send(b'.')
        except (BlockingIOError, OSError):
            pass    # the reader has a wake-up pending already

    def drain_wake(self) -> None:
        """Empty the wake-up socket (after a select on ``wake_fd``)."""
        try:
            while self._wake_r.recv(4096):
                pass
        except (BlockingIOError, OSError):
            pass

    def camera_frame_due(self) -> bool:
        """Lockstep camera: whether the sim time reached the next frame's time."""
        return self.camera_period_ns > 0 and self.sim.t_ns >= self._next_frame_ns

    def publish_camera_frame(self) -> None:
        """Lockstep camera: the pose of a frame on ``sim/camera_pose``, stamped with the
        current sim time; the next frame is due at the next multiple of the period."""
        t = self.sim.t_ns
        self._next_frame_ns = (t // self.camera_period_ns + 1) * self.camera_period_ns
        self.frame_pending_ns = t
        self._publish_camera_pose()

    def _publish_camera_pose(self) -> None:
        pos, quat = self.sim.pose_enu
        self.camera_pose_pub.publish(pose_msg(pos, quat, self.frame, self._stamp()))
        self._frame_published_wall = time.monotonic()

    def frame_awaited(self) -> int | None:
        """Lockstep camera: the stamp [ns] of the frame out and not yet handled by the
        detector, or whose obstacles a consumer (planner, executor) that acks obstacles
        has not seen yet (None: none)."""
        k = self.frame_pending_ns
        if k is not None and self.frame_done_ns >= k and (
                self.obstacles_out_ns < k
                or all(ns >= k for ns in self.seen_ns.values())):
            self.frame_pending_ns = None
        return self.frame_pending_ns

    def republish_frame_while_waiting(self, wall_now: float) -> None:
        """Lockstep camera: the awaited frame's pose again every
        :data:`FRAME_RESEND_WALL_S` of ``wall_now`` [s]: the camera reads it best effort,
        and a frame's images can be lost on their way to the detector; either must not
        cost a wait of ``lockstep_camera_timeout_s``. The clock stands still, so it is the
        same pose and stamp: the camera renders it again, and the detector acks it again but
        never handles a stamp twice."""
        if (self.frame_pending_ns is not None and self.sim.t_ns == self.frame_pending_ns
                and wall_now - self._frame_published_wall > FRAME_RESEND_WALL_S):
            self._publish_camera_pose()

    def handover_awaited(self):
        """Lockstep: what the clock stands still for until it is handed over (None:
        nothing), as a key that names it:

        * ``('goal', n)``: the runner said it sent its n-th goal (on a frame's obstacle
          set), and it has not reached this node yet;
        * ``('answer', t)``: the goal that came at ``t`` [wall s] has no planned path
          (empty or not) after it yet, before the vehicle takes setpoints, in a mission
          whose runner sends its goal on a frame (then the planner has long had the pose
          and the obstacles; otherwise it may still wait for them, and they come with
          sim time: :meth:`plan_awaited` runs the clock at real time instead);
        * ``('path', ns)``: a path stamped ``ns`` (this node's own copy, or the planner's
          mark on an ack) that the executor has not acked yet.

        So a goal, its plan and the take-over of the path cost the same sim time however
        long DDS takes to deliver them (before, the clock ran at real time meanwhile:
        0.1-0.8 s of sim time, more under load, by which the take-off and so a camera
        mission's ACT moved)."""
        if self.goals_announced > self.goals:
            return ('goal', self.goals_announced)
        if self.goals_announced and self._unanswered():
            return ('answer', self.goal_at)
        if self.path_ns > self.path_acked_ns:
            return ('path', self.path_ns)
        return None

    def _unanswered(self) -> bool:
        return (self.goal_at is not None and not self.sim.model.setpoints_accepted
                and (self.answered_at is None or self.answered_at < self.goal_at))

    def plan_awaited(self, wall_now: float) -> bool:
        """Lockstep, a goal the runner did not send on a frame: it has no answer (a path,
        or an empty one) yet, nor has the vehicle taken setpoints, for at most
        :data:`PLAN_AWAIT_WALL_S` [s] of wall time since the goal. The clock runs at real
        time meanwhile: the planner holds it only once it is busy, and before that it
        may still be waiting for the vehicle's pose or the obstacles (DDS discovery),
        which come with sim time."""
        return self._unanswered() and wall_now - self.goal_at < PLAN_AWAIT_WALL_S

    def _stamp(self):
        return self._time_from_ns(self.sim.t_ns if self.use_sim_stamps else time.time_ns())

    def publish_clock(self) -> None:
        """/clock at the sim's current time (in lockstep also on the MAVLink link, where
        the executor takes it from)."""
        if self.lockstep:
            self.sim.server.send_sim_time(self.sim.t_ns)
        if self.clock_pub is not None:
            wall = time.monotonic()
            self._clock_published = (self.sim.t_ns, wall)
            readers = self._clock_readers(wall)
            coarse = self.coarse_pub is not None and self.sim.t_ns >= self._coarse_next_ns
            if not (readers or coarse):
                return
            c = self._Clock()
            c.clock = self._stamp()
            if readers:
                self.clock_pub.publish(c)
            if coarse:
                self._coarse_next_ns = (self.sim.t_ns // self._coarse_period_ns + 1) * \
                    self._coarse_period_ns
                self.coarse_pub.publish(c)

    def _clock_readers(self, wall: float) -> bool:
        """Whether /clock has a subscriber, asked again every 0.25 s of ``wall`` [s]. In a
        lockstep mission with ground truth nobody reads /clock (the executor's time comes
        over MAVLink, the planner's and the runner's from /clock_coarse), and publishing
        it at every tick was a tenth of the simulator's CPU."""
        if wall >= self._clock_readers_checked + 0.25:
            self._clock_readers_checked = wall
            self._clock_has_readers = self.clock_pub.get_subscription_count() > 0
        return self._clock_has_readers

    def publish_clock_while_waiting(self, wall_now: float) -> None:
        """Lockstep: the time the simulator waits at, once, and again every 0.2 s of
        ``wall_now`` [s] (/clock is best effort for its subscribers: one lost message
        must not stall the simulation)."""
        ns, wall = self._clock_published
        if ns != self.sim.t_ns or wall_now - wall > 0.2:
            self.publish_clock()

    def publish_obstacles(self) -> None:
        """``sim/obstacles``: the scenario's true boxes."""
        self.obst_pub.publish(obstacle_array_msg(self.sim.scenario.obstacles, self.frame,
                                                 self._stamp()))

    def publish_report(self, rep: Report) -> None:
        self.report_pub.publish(report_msg(rep, self.frame, self._stamp()))

    def _due(self, key: str) -> bool:
        """Whether ``key`` is due now; keeps the phase so rates don't drift down."""
        t, nxt, period = self.sim.t, self.next[key], self.periods[key]
        if t + 0.5 * self.sim.dt < nxt:
            return False
        self.next[key] = nxt + period if t - nxt < period else t + period
        return True

    def tick(self, clock: bool = True) -> None:
        """Publish whatever is due at the sim's current time (``clock=False``: not
        /clock, which lockstep publishes where it waits)."""
        if self.sim.t + 0.5 * self.sim.dt < self._soonest[clock]:
            return
        if clock and self.clock_pub is not None and self._due('clock'):
            self.publish_clock()
        if self._due('pose'):
            pos, quat = self.sim.pose_enu
            self.pose_pub.publish(pose_msg(pos, quat, self.frame, self._stamp()))
        if self._due('report'):
            self.publish_report(self.sim.truth.report)
        if self._due('obstacles'):
            self.publish_obstacles()
        with_clock = clock and self.clock_pub is not None
        self._soonest[clock] = min(v for k, v in self.next.items()
                                   if with_clock or k != 'clock')

    def close(self) -> None:
        try:
            self.spinner.stop()
        except Exception:  # noqa: BLE001 - already shut down
            pass
        self.node.destroy_node()
        self._rclpy.try_shutdown()
        if self.wake_fd is not None:
            self._wake_r.close()
            self._wake_w.close()


def split_ros_args(argv: list[str]) -> tuple[list[str], list[str]]:
    """Split ``argv`` into our flags and the ``--ros-args ... [--]`` part."""
    ours, ros = [], []
    i = 0
    while i < len(argv):
        if argv[i] == '--ros-args':
            i += 1
            while i < len(argv) and argv[i] != '--':
                ros.append(argv[i])
                i += 1
        else:
            ours.append(argv[i])
        i += 1
    return ours, ros


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog='vehicle', description='Embedded PX4-compatible vehicle simulator '
        '(MAVLink 2 over UDP like PX4 SITL; ground truth on ROS topics).')
    ap.add_argument('--scenario', help='scenario name (s1, s2, obs4, ...) or YAML path')
    ap.add_argument('--host', help='address telemetry is sent to (default 127.0.0.1)')
    ap.add_argument('--send-port', type=int, help='port telemetry is sent to (14540)')
    ap.add_argument('--listen-port', type=int, help='local port to listen on (14580)')
    ap.add_argument('--speed-factor', type=float, help='sim time / wall time (1.0)')
    ap.add_argument('--no-ros', action='store_true', help='pure MAVLink process, no rclpy')
    ap.add_argument('--clock', action='store_true', help='publish sim time on /clock')
    ap.add_argument('--lockstep', action='store_true',
                    help='advance sim time only when the executor (and the planner) have '
                    'reacted; implies --clock; --speed-factor becomes a cap')
    ap.add_argument('--config', help='YAML config (default: the package config/sim.yaml)')
    ap.add_argument('--start', type=float, nargs=3, metavar=('X', 'Y', 'Z'),
                    help='start position, map ENU [m] (default: below the scenario start)')
    ap.add_argument('--failsafe', choices=('land', 'rtl', 'hold'),
                    help='offboard-loss action (land)')
    ap.add_argument('--arrival-tolerance', type=float, help='arrival distance [m] (0.3)')
    ap.add_argument('--estimator-bias-z', type=float,
                    help='constant offset added to the reported NED z [m] (0.0)')
    ap.add_argument('--seed', type=int,
                    help='seed of the estimator drift (sim.position_noise_std > 0) (0)')
    ap.add_argument('--trajectory', metavar='FILE',
                    help='write the true trajectory here at shutdown (JSON: t [s], xyz '
                    '[m, map ENU], every 0.05 s of sim time)')
    return ap


def write_trajectory(path: str, trace, lockstep: Optional[dict] = None) -> None:
    """The ground-truth trace as JSON ``{"t": [...], "xyz": [[x, y, z], ...]}``, with
    the lockstep's bookkeeping (``lockstep``: see :func:`run_lockstep`) when there is one."""
    import json
    tmp = f'{path}.tmp'
    doc = {'frame': 'map', 't': [round(s[0], 4) for s in trace],
           'xyz': [[round(v, 4) for v in s[1:]] for s in trace]}
    if lockstep is not None:
        doc['lockstep'] = lockstep
    with open(tmp, 'w', encoding='utf-8') as f:
        json.dump(doc, f)
    os.replace(tmp, path)     # a reader never sees half a file


#: command-line flag -> (config section, key) it overrides when given.
_FLAG_KEYS = {
    'scenario': ('sim', 'scenario'), 'host': ('link', 'host'),
    'send_port': ('link', 'send_port'), 'listen_port': ('link', 'listen_port'),
    'speed_factor': ('sim', 'speed_factor'), 'start': ('sim', 'start'),
    'failsafe': ('px4', 'failsafe_action'),
    'arrival_tolerance': ('ground_truth', 'arrival_tolerance'), 'seed': ('sim', 'seed'),
    'estimator_bias_z': ('sim', 'estimator_bias_z'),
}


def apply_flags(cfg: dict, a: argparse.Namespace) -> dict:
    """Overlay command-line flags on a config."""
    for flag, (section, key) in _FLAG_KEYS.items():
        value = getattr(a, flag)
        if value is not None:
            cfg[section][key] = list(value) if isinstance(value, (list, tuple)) else value
    if a.clock:
        cfg['ros']['clock'] = True
    if getattr(a, 'lockstep', False):
        cfg['sim']['lockstep'] = True
    if cfg['sim']['lockstep']:
        cfg['ros']['clock'] = True
    k = float(cfg['sim']['speed_factor'])
    if not (math.isfinite(k) and 0.01 <= k <= 100.0):
        raise ConfigError(f'speed factor must be within 0.01..100, got {k}')
    return cfg


def _pace(sim: Simulator, wall_now: float, wall0: float, k: float,
          max_lag: float) -> tuple[float, float, float]:
    """Sim time the wall clock allows at ``wall_now`` at ``k`` x wall time since
    ``wall0`` [s]: ``(wall0, target sim time, slip)``. When the sim fell more than
    ``max_lag`` [s] behind (CPU contention, or a lockstep wait), ``wall0`` moves on by
    the slip: sim time slows down rather than bursting to catch up."""
    target = (wall_now - wall0) * k
    slip = max(target - sim.t - max_lag, 0.0)
    if slip > 0.0:
        wall0 += slip / k
        target = sim.t + max_lag
    return wall0, target, slip


def run(sim: Simulator, speed_factor: float, stop: Callable[[], bool],
        ros: Optional[RosBridge] = None) -> None:
    """Pace the simulator against the wall clock until ``stop()`` is true."""
    k = speed_factor
    dt = sim.dt
    max_lag = float(sim.cfg['sim']['max_lag_s'])
    wall0 = time.monotonic() - sim.t / k
    slipped = 0.0
    fd = sim.link.fileno()
    while not stop():
        now = time.monotonic()
        sim.receive(now)
        wall0, target, slip = _pace(sim, now, wall0, k, max_lag)
        slipped += slip
        while sim.t + dt <= target + 1e-12:
            sim.step()
            if ros is not None:
                ros.tick()
        next_wall = wall0 + (sim.t + dt) / k
        timeout = max(next_wall - time.monotonic(), 0.0)
        # Wake at least every 2 ms only when stepping faster than that; packets wake us.
        if timeout < 0.002 and k > 1.0:
            timeout = 0.002
        try:
            select.select([fd], [], [], timeout)
        except InterruptedError:
            pass
    if slipped > 0.0:
        sim.log(f'sim time lagged the wall clock by {slipped:.3f} s in total (CPU load)')


class Lockstep:
    """When the simulator may take its next step (see the module docstring).

    Pure bookkeeping, no sockets: ``sim.server.lockstep_due_ms`` (the executor's acks),
    ``planner_busy()``, ``frame_awaited()`` (the stamp of a camera frame the detector
    has not handled yet, or None) and ``handover_awaited()`` (a goal or path on its way,
    or None: :meth:`RosBridge.handover_awaited`) say what the nodes need; :meth:`wait_reason` says
    whether the next step must wait, and for whom. A node silent for longer than its
    timeout [s, wall] is logged and not waited for until it acks again: a dead process
    must not freeze the simulation (the mission notices the dead process itself). The
    camera is waited for only once the detector has handled a frame (``frame_acks()``,
    the count of its acks, above zero): a camera and detector still starting must not
    hold the clock, and one given up is not waited for until its next ack.
    """

    def __init__(self, sim: 'Simulator', planner_busy: Callable[[], bool],
                 executor_timeout: float, planner_timeout: float,
                 log: Callable[[str], None],
                 frame_awaited: Callable[[], Optional[int]] = lambda: None,
                 frame_acks: Callable[[], int] = lambda: 0, camera_timeout: float = 5.0,
                 handover_awaited: Callable[[], Optional[tuple]] = lambda: None,
                 handover_timeout: float = HANDOVER_WALL_S):
        self.sim = sim
        self.planner_busy = planner_busy
        self.frame_awaited = frame_awaited
        self.frame_acks = frame_acks
        self.handover_awaited = handover_awaited
        self.timeout = {'executor': float(executor_timeout),
                        'planner': float(planner_timeout), 'camera': float(camera_timeout),
                        'handover': float(handover_timeout)}
        self.log = log
        # wall time spent waiting [s]
        self.waits = {'executor': 0.0, 'planner': 0.0, 'camera': 0.0, 'handover': 0.0}
        self.released = 0                                 # waits given up
        self._camera_released_at: Optional[int] = None    # frame_acks() when given up
        # who -> (what it is waited for: the busy episode or the due tick, since [wall s])
        self._waiting: dict[str, tuple] = {}
        self._given_up: dict[str, object] = {}

    def _wait(self, who: str, key, wall_now: float) -> bool:
        if self._given_up.get(who) == key:
            return False
        was = self._waiting.get(who)
        if was is None or was[0] != key:
            self._waiting[who] = was = (key, wall_now)
        if wall_now - was[1] > self.timeout[who]:
            self.log(f'lockstep: no reaction from the {who} for {self.timeout[who]:.0f} s '
                     f'(wall); sim time goes on without it until it reacts again')
            self._given_up[who] = key
            self.released += 1
            return False
        return True

    def wait_reason(self, wall_now: float) -> str:
        """'' when the next step may run, else who it waits for."""
        if self.planner_busy():
            if self._wait('planner', 'busy', wall_now):
                return 'planner'
        else:
            self._waiting.pop('planner', None)
            self._given_up.pop('planner', None)
        handover = self.handover_awaited()
        if handover is not None and self._wait('handover', handover, wall_now):
            return 'handover'
        due = self.sim.server.lockstep_due_ms
        if due is not None and self.sim.t_ns >= due * 1_000_000:
            if self._wait('executor', due, wall_now):
                return 'executor'
        frame = self.frame_awaited()
        if frame is not None:
            acks = self.frame_acks()
            if acks > 0 and (self._camera_released_at is None
                             or acks > self._camera_released_at):
                self._camera_released_at = None
                if self._wait('camera', frame, wall_now):
                    return 'camera'
                self._camera_released_at = acks
        return ''


def run_lockstep(sim: Simulator, speed_cap: float, stop: Callable[[], bool],
                 ros: Optional[RosBridge] = None) -> dict:
    """Step the simulator in lockstep with the executor, the planner and (with
    ``sim.lockstep_camera_rate_hz``) the camera, at most ``speed_cap`` x wall time, until
    ``stop()`` is true. Returns what it waited for: ``waits_s`` (wall time per node
    [s]), ``released`` (waits given up after a node's timeout: where that happened the
    flight may depend on load) and ``camera_frames`` (frames the detector handled)."""
    cfg = sim.cfg['sim']
    camera = ros is not None and ros.camera_period_ns > 0
    ls = Lockstep(sim, (lambda: ros.planner_busy) if ros is not None else (lambda: False),
                  cfg['lockstep_timeout_s'], cfg['lockstep_planner_timeout_s'], sim.log,
                  ros.frame_awaited if camera else (lambda: None),
                  (lambda: ros.frame_acks) if camera else (lambda: 0),
                  cfg['lockstep_camera_timeout_s'],
                  ros.handover_awaited if ros is not None else (lambda: None))
    dt, max_lag = sim.dt, float(cfg['max_lag_s'])
    fd = sim.link.fileno()
    # Real time until the executor's first ack (nodes still starting must not see
    # minutes of sim time go by) and, with ROS, while the vehicle is ready and idle: its
    # estimator is up but no goal is out yet (nor a path planned through the service
    # flown: setpoints stream). A mission runner still discovering the nodes, ticked
    # through at the speed cap, cost every process CPU (34 to 92 s of sim time, 2x the
    # ticks, in the same S1 mission, depending on how long the runner took to send its
    # goal); the estimator's start-up, at real time, cost 3 s of wall time a mission.
    k = 1.0
    wall0 = time.monotonic() - sim.t / k
    while not stop():
        now = time.monotonic()
        sim.receive(now)
        who = ls.wait_reason(now)
        if who:
            # The time the executor waits for; not while a hand-over is due: the
            # executor must take the path before its next tick, not in whichever tick
            # DDS delivers it.
            if ros is not None and who not in ('camera', 'handover'):
                ros.publish_clock_while_waiting(now)
            t0 = time.monotonic()
            try:
                # The executor's ack arrives on the link (select wakes for it at once),
                # the detector's, goals and paths through the wake-up socket; the
                # planner's busy flag comes from a ROS thread: poll for that one.
                if who in ('camera', 'handover'):
                    if who == 'camera':
                        ros.republish_frame_while_waiting(now)
                    if select.select([fd, ros.wake_fd], [], [], 0.05)[0]:
                        ros.drain_wake()
                else:
                    select.select([fd], [], [], 0.05 if who == 'executor' else 0.01)
            except InterruptedError:
                pass
            ls.waits[who] += time.monotonic() - t0
            continue
        # From a goal on, the speed cap (but for a goal's plan, see plan_awaited): the
        # hand-overs (goal, plan, path: see RosBridge.handover_awaited) hold the clock
        # instead. At real time (as until 2026-12-25) a path took 0.1-0.6 s of wall time
        # to reach a just-started executor, and that much sim time went by before the
        # take-off: more under load, and a camera mission's ACT moved with it.
        fast = sim.server.lockstep_due_ms is not None and (
            ros is None or sim.model.setpoints_accepted or not sim.model.position_valid
            or ((ros.goals or ros.goals_announced) and not ros.plan_awaited(now)))
        want = speed_cap if fast else 1.0
        if want != k:
            k, wall0 = want, now - sim.t / want
        wall0, target, _ = _pace(sim, now, wall0, k, max_lag)   # no burst after a wait
        if sim.t + dt > target + 1e-12:     # the speed cap
            try:
                select.select([fd], [], [], max(wall0 + (sim.t + dt) / k - now, 0.0))
            except InterruptedError:
                pass
            continue
        # Step on to the executor's next tick (or the speed cap, or the planner turning
        # busy) before reading the socket again: between two ticks the executor sends
        # nothing the physics uses (its setpoints and commands come with its ack, which
        # it sends only once it has seen the tick's time; its heartbeats, on the wall
        # clock, wait a few milliseconds more). Reading the socket, asking the lockstep
        # and pacing at every 4 ms step was a quarter of the simulator's CPU.
        due = sim.server.lockstep_due_ms
        due_ns = -1 if due is None else due * 1_000_000
        while True:
            sim.step()
            if ros is not None:
                # Before the executor's first ack the clock runs at the usual rate.
                ros.tick(clock=due is None)
                if camera and ros.camera_frame_due():
                    ros.publish_camera_frame()
                    break
            if (sim.t_ns >= due_ns or sim.t + dt > target + 1e-12
                    or (ros is not None and (ros.planner_busy
                                             or ros.handover_awaited() is not None))
                    or stop()):
                break
    cam = (f', {ls.waits["camera"]:.1f} s for the camera ({ros.frame_acks} frames '
           f'handled)' if camera else '')
    sim.log(f'lockstep: waited {ls.waits["executor"]:.1f} s for the executor, '
            f'{ls.waits["planner"]:.1f} s for the planner{cam} and '
            f'{ls.waits["handover"]:.1f} s for goals and paths on their way (wall); '
            f'{ls.released} wait(s) given up')
    return {'waits_s': {k: round(v, 3) for k, v in ls.waits.items()},
            'released': ls.released, 'camera_frames': ros.frame_acks if camera else 0}


def main(argv: Optional[list[str]] = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    ours, ros_args = split_ros_args(argv)
    a = build_parser().parse_args(ours)
    try:
        cfg = apply_flags(load_config(a.config if a.config else default_config_path()), a)
    except ConfigError as e:
        print(f'vehicle: {e}', file=sys.stderr)
        return 2
    stopping = {'flag': False}

    def on_signal(signum, frame):
        stopping['flag'] = True

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    ros: Optional[RosBridge] = None
    logger: list[Callable[[str], None]] = [lambda s: print(f'[vehicle] {s}', flush=True)]

    def log(line: str) -> None:
        logger[0](line)

    def on_report(rep: Report) -> None:
        if ros is not None:
            ros.publish_report(rep)

    try:
        sim = Simulator(cfg, log=log, on_report=on_report)
    except (ConfigError, ValueError, FileNotFoundError, OSError) as e:
        print(f'vehicle: {e}', file=sys.stderr)
        return 2
    try:
        if not a.no_ros:
            ros = RosBridge(sim, ros_args, bool(cfg['ros']['clock']))
            logger[0] = ros.log
        lk = cfg['link']
        log(f'scenario {sim.scenario.name}: start {sim.start_enu} goal {sim.scenario.goal}, '
            f'{len(sim.scenario.obstacles)} obstacles; MAVLink sends to '
            f'{lk["host"]}:{lk["send_port"]}, listens on {lk["bind_address"]}:'
            f'{lk["listen_port"]}; speed factor {cfg["sim"]["speed_factor"]}; '
            f'ROS {"off" if ros is None else "on"}'
            f'{", /clock" if ros is not None and cfg["ros"]["clock"] else ""}'
            f'{", lockstep" if cfg["sim"]["lockstep"] else ""}')
        runner = run_lockstep if cfg['sim']['lockstep'] else run
        stats = runner(sim, float(cfg['sim']['speed_factor']), lambda: stopping['flag'], ros)
        if a.trajectory:
            write_trajectory(a.trajectory, sim.truth.trace, stats)
        log(f'shutting down at sim t={sim.t:.2f} s; rx {sim.link.rx_packets} packets '
            f'({sim.link.rx_bad} bad), setpoints accepted {sim.model.setpoints_accepted} '
            f'ignored {sim.model.setpoints_ignored}; {sim.truth.report.log_line()}')
    finally:
        if ros is not None:
            ros.close()
        sim.close()
    return 0


if __name__ == '__main__':
    sys.exit(main())
