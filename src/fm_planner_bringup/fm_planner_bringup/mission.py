"""The whole mission in the embedded simulator, one command (`make demo`).

Starts, each as its own process (what ``sim_mission.launch.py`` declares):
the vehicle simulator, the synthetic RGB-D camera, the obstacle detector, the planner
(default backend: the shipped small LM with A* as fallback), the executor and the
recorder. Then it sends the scenario's goal on ``goal_pose``, prints a live status line,
and at the end reports SR, ACT, PL, ESS and the reasoning time, and writes the MCAP, a
trajectory plot and ``result.json``. Obstacles reach the planner only through the
camera and the detector, never from ground truth.

Ctrl-C, or any process exiting, stops everything (no orphans: see ``launcher``).
"""

from __future__ import annotations

import argparse
import bisect
import json
import math
import os
import signal
import sys
import threading
import time
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path

import yaml

from fm_planner_core.frames import yaw_enu_to_ned
from fm_planner_core.geometry import Box, DEFAULT_CLEARANCE, path_length
from fm_planner_core.metrics import Trial, summarize
from fm_planner_ros.conversions import report_msg_to_dict, stamp_s
from fm_planner_ros.lockstep import GOAL_MARK
from fm_planner_ros.node import EXECUTOR_ENV, QOS_EVENTS_ENV
from fm_planner_ros.runtime import COARSE_CLOCK_TOPIC, executable, free_udp_port
from fm_planner_ros.spinner import BackgroundSpinner
from fm_planner_core.scenarios import load_scenario

from fm_planner_ros.runtime import HARDWARE_NICE, HARDWARE_RT, RELAY_NICE, RELAY_RT

from .kept_planner import KeptPlannerError
from .launcher import ProcessFailure, ProcessSpec, Supervisor

#: Executable of each node: (package, executable), as `ros2 run` names them.
NODES = {
    'vehicle': ('fm_planner_sim', 'vehicle'),
    'camera': ('fm_planner_sim', 'camera'),
    'obstacle_detector': ('fm_planner_vision', 'obstacle_detector'),
    'planner': ('fm_planner_server', 'planner'),
    'executor': ('fm_planner_exec', 'executor'),
    'recorder': ('fm_planner_bringup', 'recorder'),
}
#: Default params file of each ROS node inside its package's share/ (as the launch files use).
NODE_CONFIGS = {
    'camera': None,
    'obstacle_detector': ('fm_planner_vision', 'config/detector.yaml'),
    'planner': ('fm_planner_server', 'config/planner.yaml'),
    'executor': ('fm_planner_exec', 'config/sim.yaml'),
    'recorder': ('fm_planner_bringup', 'config/recorder.yaml'),
}
#: With the vehicle still on the ground, only empty paths ("no safe path") for this long
#: end the mission as NO_SAFE_PATH [s, mission clock] (the executor's max_hold_time
#: default: a hold that never ends ends with its reason, not with a timeout).
NO_PATH_FROM_START_TIMEOUT = 60.0

#: Executor states (fm_planner_msgs/ExecutorState) that end a mission.
FINAL_STATES = {'LANDED', 'HOLDING', 'ABORTED', 'LINK_LOST', 'ERROR'}
#: Executor states it enters only with a path it took.
FLYING_STATES = {'PRE_STREAM', 'ARMING', 'TAKEOFF', 'FOLLOWING', 'HOLDING', 'LANDING'}


def goal_answered(path_seen: bool, state) -> bool:
    """Whether the goal sent has been planned for: the runner saw a path on
    ``planned_path``, or the executor is already flying one. Only the first: in a
    lockstep mission the latched path reached the runner's own subscription after the
    executor had taken off (DDS delivers it late to one reader), 5 s of sim time went by
    at the speed cap and the runner sent the goal again (2 of 1,210 missions, a second
    plan during the flight)."""
    return path_seen or _state_name(state) in FLYING_STATES


def share_file(pkg: str, rel: str) -> Path:
    from ament_index_python.packages import get_package_share_directory
    return Path(get_package_share_directory(pkg)) / rel


@dataclass
class MissionOptions:
    """What one mission run needs (command-line flags map 1:1)."""

    scenario: str = 's2'
    planner: str = 'llm_local'
    fallback: str = 'astar'
    setpoint_rate: float = 20.0
    speed_factor: float = 1.0
    timeout: float = 300.0
    out_dir: str = 'out/mission'
    record: bool = True
    mission_config: str = ''
    obstacle_settle: float = 2.0
    quiet: bool = False
    extra_params: dict = field(default_factory=dict)
    #: 'sim' (the embedded vehicle simulator) or 'px4-sitl' (a real PX4 SITL from
    #: $FMP_PX4_SITL, started by ``fm_planner_sim px4_vehicle``; real time only).
    autopilot: str = 'sim'
    #: With px4-sitl: 'mocap' (emulated OptiTrack, as the QAV250) or 'gps'.
    px4_estimator: str = 'mocap'
    #: 'camera' (synthetic RGB-D camera + detector, as in flight) or 'ground_truth'
    #: (the scenario's boxes from the simulator, as the paper's simulated tables gave
    #: the planners the obstacle coordinates; no camera or detector process).
    obstacles: str = 'camera'
    #: Sim time in lockstep (embedded simulator only): the simulator waits for the
    #: executor's every tick and while the planner plans, so the flight does not depend
    #: on machine load; ``speed_factor`` is then a cap (sim time / wall time).
    lockstep: bool = False
    #: Draw trajectory.png and speed_bound.png in the run directory (about 0.8 CPU-s a
    #: mission, a tenth of a lockstep mission's CPU: benchmarks may leave them out).
    plots: bool = True

    @property
    def sim_time(self) -> bool:
        """Whether the nodes run on the simulator's /clock."""
        return self.lockstep or self.speed_factor != 1.0

    @property
    def slow_poses(self) -> bool:
        """Lockstep without a camera: vehicle/pose and sim/pose at
        :data:`LOCKSTEP_POSE_RATE_HZ`. No camera renders from them; the planner keeps the
        latest as its replanning start and goal check, and each message costs every reader
        a wake. The flown path and the safety-stop distances come from the simulator's
        own trajectory (every 0.05 s of sim time), not from these."""
        return self.lockstep and self.obstacles == 'ground_truth'


def configure_dds() -> None:
    """DDS settings every mission process inherits (unless the user set them).

    Fast DDS's default 0.5 MiB shared-memory segment drops best-effort 640x480 frames
    under load (see docs/benchmarks/recorder.md); the large-data profile fixes that.
    Discovery stays on this host: the simulated mission must not reach other machines.
    """
    os.environ.setdefault('FASTRTPS_DEFAULT_PROFILES_FILE', str(share_file(
        'fm_planner_bringup', 'config/fastdds_large_data.xml')))
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')


OBSTACLE_SOURCES = ('camera', 'ground_truth')
#: vehicle/pose and sim/pose [Hz] in a lockstep mission without a camera (else 50). The
#: obstacles are known and never change, so the planner plans once from the vehicle on
#: the ground; a replan (rare: a path the executor refused) starts from a pose up to
#: 0.5 s old. 10 -> 2 Hz saved about 0.1 CPU-s a mission.
LOCKSTEP_POSE_RATE_HZ = 2.0
#: Lockstep: the planner's and the runner's sim time comes from /clock_coarse at this
#: rate [Hz] (their deadlines, replanning intervals and timeouts are a second or more;
#: /clock itself goes at every control tick, and each message wakes each node on it:
#: 5 -> 2 Hz took 80 of the planner's 250 wakes a mission).
LOCKSTEP_COARSE_CLOCK_HZ = 2.0
#: Lockstep: /clock's rate [Hz] before the executor's first ack (see build_processes).
LOCKSTEP_CLOCK_RATE_HZ = 50.0
#: executor/state's periodic rate [Hz] there (else 10): every change of state or hold is
#: published at once anyway; the planner and the runner wake for each message.
LOCKSTEP_STATE_RATE_HZ = 2.0
#: The simulator's MAVLink streams [Hz] there (sim.yaml ``telemetry``; 101 messages per
#: simulated second by default, each a send, a parse and a wake of the executor's
#: receive thread): position and attitude not as streams but with each tick's time
#: (``lockstep_state_with_time``: the state at the tick, 20 a second at the default
#: control rate, where the 30 Hz stream gave one up to 33 ms old), system status at 1 Hz
#: and no POSITION_TARGET_LOCAL_NED echo (the executor reads neither). Heartbeat and
#: landed state stay as PX4 streams them.
LOCKSTEP_TELEMETRY = {'local_position_ned': 0.0, 'attitude': 0.0, 'sys_status': 1.0,
                      'position_target_local_ned': 0.0}


def mission_overrides(opt: MissionOptions, scenario, send_port: int, run_dir: Path) -> dict:
    """Per-run parameter values of each node (on top of the packages' and mission YAML)."""
    bounds = scenario.bounds
    per_node = {
        'camera': {'scenario': ''},
        # The arena: with the walls (1 m outside it) cropped away the detector also
        # reports near obstacles cut by the image's side borders.
        'obstacle_detector': {'roi': [bounds.xmin - ROI_MARGIN, bounds.xmax + ROI_MARGIN,
                                      bounds.ymin - ROI_MARGIN, bounds.ymax + ROI_MARGIN,
                                      bounds.zmin, bounds.zmax]},
        # Only the backends this mission uses: loading the LM (torch and its weights)
        # for an A* mission cost its planner 2-3 of its 3-5 CPU seconds.
        'planner': {'default_planner': opt.planner, 'fallback_planner': opt.fallback,
                    'planners': list(dict.fromkeys(p for p in (opt.planner, opt.fallback)
                                                   if p)),
                    'bounds.x': [bounds.xmin, bounds.xmax],
                    'bounds.y': [bounds.ymin, bounds.ymax],
                    'bounds.z': [bounds.zmin, bounds.zmax]},
        'executor': {'connection': f'udpin:127.0.0.1:{send_port}',
                     'setpoint_rate_hz': float(opt.setpoint_rate),
                     'geofence.x': [bounds.xmin - 0.5, bounds.xmax + 0.5],
                     'geofence.y': [bounds.ymin - 0.5, bounds.ymax + 0.5],
                     'geofence.z': [bounds.zmin, bounds.zmax]},
        'recorder': {'output': str(run_dir / 'mission.mcap')},
    }
    if opt.lockstep:
        per_node['executor']['lockstep'] = True
        if opt.obstacles == 'camera':
            # Planning takes no sim time in lockstep, so the replanner's rate limit (for a
            # planner that thinks for seconds in real time) buys nothing there; a replan
            # it deferred would come when the planner's coarse clock passed its time,
            # which depends on the wall clock: replan at once, when the frame's
            # obstacles are assessed (the simulator waits for that).
            per_node['planner']['replan_min_interval'] = 0.0
        if opt.slow_poses:
            per_node['executor']['pose_rate_hz'] = LOCKSTEP_POSE_RATE_HZ
            per_node['executor']['state_rate_hz'] = LOCKSTEP_STATE_RATE_HZ
    if opt.obstacles == 'ground_truth':
        # Known obstacles, not a camera's partial view: nothing stays unseen.
        per_node['executor']['perception'] = 'known_map'
    return per_node


def obstacles_topic(opt: MissionOptions) -> str:
    """Where the planner, the executor and the runner read obstacles from."""
    return 'sim/obstacles' if opt.obstacles == 'ground_truth' else 'obstacles'


def build_processes(opt: MissionOptions, run_dir: Path) -> tuple[list[ProcessSpec], dict]:
    """Process specs of the mission graph (same executables/params as the launch file)."""
    if opt.obstacles not in OBSTACLE_SOURCES:
        raise ValueError(f'obstacles must be one of {OBSTACLE_SOURCES}, got {opt.obstacles!r}')
    if opt.lockstep and opt.autopilot != 'sim':
        raise ValueError('lockstep needs the embedded simulator (PX4 SITL here flies in '
                         'real time)')
    scenario = load_scenario(opt.scenario)
    send_port, listen_port = free_udp_port(), free_udp_port()
    use_sim_time = opt.sim_time
    mission_cfg = Path(opt.mission_config) if opt.mission_config else share_file(
        'fm_planner_bringup', 'config/sim_mission.yaml')
    # Face the goal at boot, as a pilot would place the drone, so the camera sees ahead.
    dx, dy = (scenario.goal[0] - scenario.start[0], scenario.goal[1] - scenario.start[1])
    sim_cfg = run_dir / 'sim_vehicle.yaml'
    sim_yaml = {'sim': {'start_yaw_deg': math.degrees(yaw_enu_to_ned(math.atan2(dy, dx)))}}
    if opt.slow_poses:
        sim_yaml['ros'] = {'pose_rate_hz': LOCKSTEP_POSE_RATE_HZ}
        sim_yaml['telemetry'] = dict(LOCKSTEP_TELEMETRY)
        sim_yaml['sim']['lockstep_state_with_time'] = True
    if opt.lockstep:
        # After the executor's first ack /clock goes out where the simulator waits for a
        # tick; before it, at clock_rate_hz (250 by default), every message a wake of
        # every node on /clock: 50 Hz keeps the first tick within 20 ms of its time.
        sim_yaml.setdefault('ros', {}).update(coarse_clock_rate_hz=LOCKSTEP_COARSE_CLOCK_HZ,
                                              clock_rate_hz=LOCKSTEP_CLOCK_RATE_HZ)
    per_node = mission_overrides(opt, scenario, send_port, run_dir)
    for node, params in opt.extra_params.items():
        per_node.setdefault(node, {}).update(params)
    if opt.lockstep and opt.obstacles == 'camera':
        # The camera in lockstep: the simulator publishes the pose of each frame on
        # sim/camera_pose and holds its clock until the detector has handled the frame;
        # the camera renders each of those poses (not on its own timer), so what the
        # detector sees, and when in sim time, no longer depends on the CPU.
        rate = camera_rate(per_node, mission_cfg)
        sim_yaml['sim']['lockstep_camera_rate_hz'] = rate
        per_node.setdefault('camera', {}).update(render_on_pose=True,
                                                 pose_topic='sim/camera_pose', rate=rate)
        # In lockstep every frame's images and poses come one after the other: one
        # thread (rclpy's EventsExecutor, EXECUTOR_ENV) takes them in arrival order.
        per_node.setdefault('obstacle_detector', {})['spin_threads'] = 1
    sim_cfg.write_text(yaml.safe_dump(sim_yaml))
    common = {'use_sim_time': use_sim_time}
    # Lockstep processes wake for every control tick: no default QoS event handlers in
    # their wait sets (fm_planner_ros.node.QOS_EVENTS_ENV).
    lean_env = {QOS_EVENTS_ENV: '0'} if opt.lockstep else {}
    # ... and their single-threaded nodes spin on rclpy's EventsExecutor (EXECUTOR_ENV):
    # a quarter of the default executor's CPU per message or timer.
    if opt.lockstep:
        lean_env[EXECUTOR_ENV] = 'events'

    # Per-run values go into one params file passed last: node-specific entries of later
    # files win over earlier ones (a plain `-p` would lose to the files' node sections).
    run_params = run_dir / 'mission_params.yaml'
    if opt.autopilot == 'px4-sitl':
        vehicle = _px4_vehicle(opt, scenario, run_dir, per_node)
    else:
        vehicle = ProcessSpec('vehicle', [
            executable(*NODES['vehicle']), '--scenario', opt.scenario,
            '--send-port', str(send_port), '--listen-port', str(listen_port),
            '--speed-factor', str(opt.speed_factor), '--config', str(sim_cfg)]
            + (['--clock'] if use_sim_time else []) + (['--lockstep'] if opt.lockstep else [])
            + ['--trajectory', str(run_dir / TRUTH_FILE)],
            env=dict(lean_env), nice=SIM_NICE)
    run_params.write_text(yaml.safe_dump(
        {node: {'ros__parameters': {**common, **per_node.get(node, {})}}
         for node in ('camera', 'obstacle_detector', 'planner', 'executor', 'recorder')}))
    specs = [vehicle]
    configs = dict(NODE_CONFIGS)
    if opt.autopilot == 'px4-sitl':
        configs['executor'] = ('fm_planner_exec', 'config/px4_sitl.yaml')
    for node in ('camera', 'obstacle_detector', 'planner', 'executor', 'recorder'):
        if node == 'recorder' and not opt.record:
            continue
        if node in ('camera', 'obstacle_detector') and opt.obstacles == 'ground_truth':
            continue
        cmd = [str(executable(*NODES[node])), '--ros-args']
        if node in ('planner', 'executor') and opt.obstacles == 'ground_truth':
            cmd += ['-r', f'obstacles:={obstacles_topic(opt)}']
        if node in ('planner', 'camera', 'obstacle_detector') and opt.lockstep:
            # Sim time at a few Hz is all they need (the camera stamps each frame with
            # its pose's stamp, the detector its obstacles with the frame's): /clock
            # goes at every control tick, a wake of each of them, and with nobody
            # reading it the simulator does not publish it at all.
            cmd += ['-r', f'/clock:={COARSE_CLOCK_TOPIC}']
        if configs.get(node):
            cmd += ['--params-file', str(share_file(*configs[node]))]
        if mission_cfg.is_file():
            cmd += ['--params-file', str(mission_cfg)]
        cmd += ['--params-file', str(run_params)]
        relay = node == 'executor' and opt.autopilot == 'px4-sitl'  # PX4's mocap goes through it
        specs.append(ProcessSpec(node, cmd, dict(lean_env), nice=RELAY_NICE if relay else None,
                                 rt_priority=RELAY_RT if relay else 0))
    info = {'scenario': scenario, 'send_port': send_port, 'listen_port': listen_port,
            'use_sim_time': use_sim_time, 'obstacles_topic': obstacles_topic(opt),
            'run_params': run_params,
            'planner_params': {**common, **per_node.get('planner', {})}}
    return specs, info


def camera_rate(per_node: dict, mission_cfg: Path) -> float:
    """The camera's frame rate [Hz] in this mission: its per-run value, else the mission
    YAML's, else the camera's default."""
    rate = per_node.get('camera', {}).get('rate')
    if rate is None and mission_cfg.is_file():
        doc = yaml.safe_load(mission_cfg.read_text()) or {}
        rate = ((doc.get('camera') or {}).get('ros__parameters') or {}).get('rate')
    if rate is None:
        from fm_planner_sim.camera_node import PARAMS
        rate = next(p.default for p in PARAMS if p.name == 'rate')
    return float(rate)


AUTOPILOTS = ('sim', 'px4-sitl')


def _px4_vehicle(opt: MissionOptions, scenario, run_dir: Path, per_node: dict) -> ProcessSpec:
    """The PX4 SITL vehicle process; points the executor at its instance."""
    from fm_planner_sim import px4_sitl
    why = px4_sitl.unavailable_reason()
    if why:
        raise ValueError(why)
    if opt.speed_factor != 1.0:
        raise ValueError('PX4 SITL flies in real time: --speed-factor must be 1')
    # Pick a free instance (its lock is released again: the vehicle process claims it).
    claim = px4_sitl.Px4Sitl().reserve()
    instance = claim.instance
    claim.stop()
    start = [float(scenario.start[0]), float(scenario.start[1]), 0.0]
    per_node.setdefault('executor', {}).update({
        'connection': f'udpin:127.0.0.1:{px4_sitl.offboard_port(instance)}',
        'target_system': instance + 1,
        # PX4 boots at the scenario start: that is its local origin in the map.
        'local_origin_enu': start})
    if opt.px4_estimator == 'mocap':
        # As in the lab: the detector places what it sees with the OptiTrack pose. PX4's
        # height estimate wanders 0.1-0.2 m around it, enough to turn the floor into
        # obstacles.
        per_node.setdefault('obstacle_detector', {})['pose_topic'] = 'mocap/pose'
    return ProcessSpec('vehicle', [
        executable('fm_planner_sim', 'px4_vehicle'), '--scenario', opt.scenario,
        '--instance', str(instance), '--estimator', opt.px4_estimator,
        '--log', str(run_dir / 'logs' / 'px4.log')], nice=SIM_NICE, rt_priority=HARDWARE_RT)


#: The embedded simulator's ground-truth trajectory in the run directory (written at its
#: shutdown; the result's ``flown`` when present).
TRUTH_FILE = 'truth_trajectory.json'


def read_truth(run_dir: Path) -> tuple[list[float], list[tuple[float, float, float]]] | None:
    """The simulator's true trajectory: sim times [s] and positions [m, map ENU] (None:
    none written, e.g. PX4, or a simulator that did not shut down cleanly)."""
    try:
        data = json.loads((run_dir / TRUTH_FILE).read_text())
        xyz = [tuple(float(v) for v in p) for p in data['xyz']]
        ts = [float(t) for t in data['t']]
    except (OSError, ValueError, KeyError, TypeError):
        return None
    return (ts, xyz) if len(ts) == len(xyz) else None


def read_lockstep_stats(run_dir: Path) -> dict | None:
    """The lockstep simulator's bookkeeping from its trajectory file (``run_lockstep``'s
    return value), None when it wrote none."""
    try:
        stats = json.loads((run_dir / TRUTH_FILE).read_text()).get('lockstep')
    except (OSError, ValueError, AttributeError):
        return None
    return stats if isinstance(stats, dict) else None


def stop_distances_from_truth(ts: list[float], xyz: list, stops: list[tuple]) -> list[float]:
    """How far [m] the vehicle went during each safety stop ``(t0, t1)`` [s, sim time;
    ``t1`` None: still stopped at the end] from where it was at ``t0``, by the
    simulator's trajectory (``ts`` ascending). Exact at the trajectory's sampling (0.05 s):
    the runner's own pose subscription is slower in lockstep and drops samples under load."""
    def at(t: float):
        i = bisect.bisect_left(ts, t)
        if i <= 0:
            return xyz[0]
        if i >= len(ts):
            return xyz[-1]
        f = (t - ts[i - 1]) / (ts[i] - ts[i - 1]) if ts[i] > ts[i - 1] else 1.0
        return tuple(a + f * (b - a) for a, b in zip(xyz[i - 1], xyz[i]))

    out = []
    for t0, t1 in stops:
        end = ts[-1] if t1 is None else min(t1, ts[-1])
        p0 = at(t0)
        lo, hi = bisect.bisect_right(ts, t0), bisect.bisect_left(ts, end)
        pts = [at(end)] + xyz[lo:hi]
        out.append(max(math.dist(p0, p) for p in pts))
    return out


#: The embedded simulator (world + autopilot) and px4_vehicle (PX4 SITL + emulated mocap)
#: stand in for hardware: they run at HARDWARE_NICE (fm_planner_ros.runtime). At the
#: default priority a loaded machine starved the simulator (sim time 11.6 s behind the wall
#: clock in one safety-benchmark mission, its heartbeat 3.1 s late: LINK_LOST), an
#: artefact no real flight has. The nodes under test keep the default priority, so the
#: load still falls on them (the executor on PX4 excepted: it relays PX4's mocap). PX4
#: and its mocap also get a real-time priority (HARDWARE_RT; measurements in runtime.py).
SIM_NICE = HARDWARE_NICE

#: Margin [m] of the detector's crop box around the scenario bounds: half way to the
#: simulated walls (a crop closer to them cuts far-wall depth noise into fragments).
ROI_MARGIN = 0.5

#: Node name of the planner in the mission graph (the goal is sent once it subscribes).
PLANNER_NODE = 'planner'
EXECUTOR_NODE = 'executor'
#: The executor still IDLE this long [s, mission clock] after a path reached the runner:
#: it did not take that path (e.g. STALE: in lockstep a path that reached a just-started
#: executor late in wall time was seconds old in sim time); the goal is sent again.
PATH_NOT_TAKEN_AFTER = 5.0


class MissionMonitor:
    """The runner's own ROS node: sends the goal, watches the flight, collects results."""

    def __init__(self, scenario, use_sim_time: bool, obstacles_topic: str = 'obstacles',
                 qos_event_warnings: bool = True, clock_topic: str = '/clock',
                 events_executor: bool = False):
        import rclpy
        from fm_planner_ros.node import FmpNode
        from rclpy.qos import (DurabilityPolicy, QoSProfile, ReliabilityPolicy,
                               qos_profile_sensor_data)
        from geometry_msgs.msg import PoseStamped
        from nav_msgs.msg import Path as PathMsg
        from fm_planner_msgs.msg import ExecutorState, MissionReport, ObstacleArray, PlanReport

        self.scenario = scenario
        self.ctx = rclpy.context.Context()
        rclpy.init(context=self.ctx)
        self.node = FmpNode('mission', context=self.ctx, qos_event_warnings=qos_event_warnings,
                            parameter_overrides=[rclpy.parameter.Parameter(
                                'use_sim_time', value=use_sim_time)],
                            cli_args=(['--ros-args', '-r', f'/clock:={clock_topic}']
                                      if clock_topic != '/clock' else None))
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.lock = threading.Lock()
        self.use_sim_time = use_sim_time
        self.state = None
        self.report = None
        self.flown: list[tuple[float, float, float]] = []
        self.planned: list[list[tuple[float, float, float]]] = []
        self.plan_times: list[float] = []
        #: Every PlanReport of the flight (who planned, fallback, raw validity...), as dicts.
        self.plan_reports: list[dict] = []
        self.detected: list[Box] = []
        self.obstacle_msgs = 0
        #: Stamps [s] of the newest obstacle set and of the one that last changed it:
        #: the set's own clock (the frames' sim time), so whether it has settled does not
        #: depend on when this node gets to read it.
        self.obstacles_stamp = self.obstacles_changed_stamp = -math.inf
        #: How long [s] the set must stay the same before the goal goes out (see
        #: :meth:`settled`); the main loop sets ``goal_gate`` once a goal may go out,
        #: and with ``goal_on_frames`` the goal goes from the obstacle callback, on the
        #: frame that settles the set (see :meth:`_on_obstacles`).
        self.settle = 0.0
        self.goal_gate = False
        self.goal_on_frames = False
        self.goal_decided = False
        #: Who sent the first goal: 'frame' (the obstacle callback, on the frame that
        #: settled the set: a lockstep camera mission) or 'loop' (None: none yet).
        self.goal_sent_by: str | None = None
        self.goal_sent_at: float | None = None
        #: Goals sent again because the executor stayed IDLE with a path (PATH_NOT_TAKEN_AFTER).
        self.path_resends = 0
        self.first_path_latency: float | None = None
        #: Since when [mission clock s] every path received was empty (None: a real one
        #: came last).
        self.empty_since: float | None = None
        # (monotonic time, executor speed bound [m/s] (NaN: not following), hold reason)
        self.safety: list[tuple[float, float, str]] = []
        self.holds = 0
        # Safety stops: how far the vehicle went (ground truth) from the moment the
        # executor reported the stop until the hold ended [m].
        self.stop_distances: list[float] = []
        self._stop_from: tuple | None = None
        self._stop_max = 0.0
        #: The same stops as (start, end) [s] by the executor's state stamps (sim time in
        #: sim-time missions; end None while one lasts): measured on the simulator's
        #: trajectory when it has one (stop_distances_from_truth).
        self.stop_intervals: list[list] = []
        n = self.node
        # The executor's last states from before this reader matched too (it keeps 10).
        n.create_subscription(ExecutorState, 'executor/state', self._on_state, QoSProfile(
            depth=10, reliability=ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.TRANSIENT_LOCAL))
        n.create_subscription(MissionReport, 'sim/report', self._on_report, latched)
        n.create_subscription(PoseStamped, 'sim/pose', self._on_pose, qos_profile_sensor_data)
        n.create_subscription(PathMsg, 'planned_path', self._on_path, latched)
        # As the planner publishes it (depth 10): reports sent before this subscription
        # matched are delivered too.
        n.create_subscription(PlanReport, 'plan_report', self._on_plan_report, QoSProfile(
            depth=10, reliability=ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.TRANSIENT_LOCAL))
        # The simulator's ground truth is latched: so is the subscription then.
        n.create_subscription(ObstacleArray, obstacles_topic, self._on_obstacles,
                              latched if obstacles_topic == 'sim/obstacles' else 10)
        self.goal_pub = n.create_publisher(PoseStamped, 'goal_pose', 10)
        from std_msgs.msg import Header
        self._Header = Header
        self.seen_pub = n.create_publisher(Header, 'mission/obstacles_seen', QoSProfile(
            depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self._PoseStamped = PoseStamped
        self._spinner = BackgroundSpinner(n, context=self.ctx, period=0.1,
                                          events=events_executor)

    def now(self) -> float:
        """The mission's time [s]: sim time on /clock when the nodes use it, else wall."""
        if self.use_sim_time:
            return self.node.get_clock().now().nanoseconds * 1e-9
        return time.monotonic()

    def _on_state(self, msg):
        with self.lock:
            reason = getattr(msg, 'hold_reason', '')
            if reason and (not self.safety or not self.safety[-1][2]):
                self.holds += 1
            stamp = stamp_s(msg.header.stamp)
            stopping = reason.startswith('safety stop')
            if stopping and (not self.stop_intervals or self.stop_intervals[-1][1] is not None):
                self.stop_intervals.append([stamp, None])
            elif not stopping and self.stop_intervals and self.stop_intervals[-1][1] is None:
                self.stop_intervals[-1][1] = stamp
            if stopping and self._stop_from is None and self.flown:
                self._stop_from, self._stop_max = self.flown[-1], 0.0
            elif not stopping:
                self.end_stop()
            if hasattr(msg, 'speed_bound'):
                self.safety.append((self.now(), float(msg.speed_bound), reason))
            self.state = msg

    def _on_report(self, msg):
        with self.lock:
            self.report = msg

    def _on_pose(self, msg):
        p = msg.pose.position
        with self.lock:
            if not self.flown or math.dist(self.flown[-1], (p.x, p.y, p.z)) > 0.02:
                self.flown.append((p.x, p.y, p.z))
            if self._stop_from is not None:
                self._stop_max = max(self._stop_max, math.dist(self._stop_from,
                                                               (p.x, p.y, p.z)))

    def end_stop(self):
        """Close the safety stop in progress, if any (call with the lock held)."""
        if self._stop_from is not None:
            self.stop_distances.append(self._stop_max)
            self._stop_from = None

    def _on_path(self, msg):
        pts = [(q.pose.position.x, q.pose.position.y, q.pose.position.z) for q in msg.poses]
        with self.lock:
            self.planned.append(pts)
            self.plan_times.append(self.now())
            if pts:
                self.empty_since = None
            elif self.empty_since is None:
                self.empty_since = self.now()
            # From the goal the planner answered: the latest one sent before this path
            # (a resent goal replaces one the planner never saw).
            # Wall time, even in sim time: in lockstep planning takes no sim time, and
            # the reasoning time is what the planner cost.
            if self.goal_sent_at is not None and self.first_path_latency is None:
                self.first_path_latency = time.monotonic() - self.goal_sent_at

    def _on_plan_report(self, msg):
        with self.lock:
            self.plan_reports.append(report_msg_to_dict(msg))

    def _on_obstacles(self, msg):
        boxes = []
        for o in msg.obstacles:
            try:
                boxes.append(Box((o.center.x, o.center.y, o.center.z),
                                 (o.size.x, o.size.y, o.size.z), id=o.id, label=o.label,
                                 confidence=o.confidence))
            except ValueError:
                continue
        stamp = stamp_s(msg.header.stamp)
        ids = [b.id for b in boxes]
        with self.lock:
            self.obstacle_msgs += 1
            if self.obstacle_msgs == 1 or ids != [b.id for b in self.detected]:
                self.obstacles_changed_stamp = stamp
            self.obstacles_stamp = max(self.obstacles_stamp, stamp)
            self.detected = boxes
            gate = self.goal_on_frames and self.goal_gate
        # In lockstep the simulator holds its clock at this frame until this ack: the
        # goal goes out on the frame that settles the set, whatever the machine's speed,
        # and the ack's mark tells the simulator to wait for it.
        send = gate and self.settled() and self.take_goal('frame')
        if send:
            self.send_goal()
        self.seen_pub.publish(self._Header(stamp=msg.header.stamp,
                                           frame_id=GOAL_MARK if send else ''))

    def settled(self) -> bool:
        """Whether the obstacle set has stayed the same for ``settle`` [s] of its stamps
        (at once for a settle of 0 once a set came)."""
        with self.lock:
            return self.obstacle_msgs > 0 and \
                self.obstacles_stamp - self.obstacles_changed_stamp >= self.settle

    def take_goal(self, who: str) -> bool:
        """True once: for whoever sends the goal first (``who``: 'frame', the obstacle
        callback, or 'loop', the main loop)."""
        with self.lock:
            first, self.goal_decided = not self.goal_decided, True
            if first:
                self.goal_sent_by = who
            return first

    def send_goal(self):
        msg = self._PoseStamped()
        msg.header.frame_id = 'map'
        msg.header.stamp = self.node.get_clock().now().to_msg()
        msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = self.scenario.goal
        msg.pose.orientation.w = 1.0
        self.goal_pub.publish(msg)
        with self.lock:
            if self.first_path_latency is None:
                self.goal_sent_at = time.monotonic()

    def _subscribed(self, topic: str, node_name: str) -> bool:
        return any(info.node_name == node_name
                   for info in self.node.get_subscriptions_info_by_topic(
                       self.node.resolve_topic_name(topic)))

    def goal_subscribed(self) -> bool:
        """Whether the planner itself subscribes to goal_pose (the recorder does too,
        earlier, while the planner is still loading its model)."""
        return self._subscribed('goal_pose', PLANNER_NODE)

    def path_subscribed(self) -> bool:
        """Whether the executor's planned_path subscription is in the graph: a goal sent
        before it is could be planned before the executor can receive the path."""
        return self._subscribed('planned_path', EXECUTOR_NODE)

    def close(self):
        self._spinner.stop()
        self.node.destroy_node()
        import rclpy
        rclpy.try_shutdown(context=self.ctx)


def _state_name(state) -> str:
    return state.state_name if state is not None else 'STARTING'


def judge_flight(state, report, flying: bool) -> tuple[str, str] | None:
    """The mission's outcome from the latest ``executor/state`` and ``sim/report``, or
    None while it goes on.

    COLLISION as soon as the simulator reports one; NO_SAFE_PATH when the executor held
    without a safe path for its ``max_hold_time`` and landed (``gave_up``, the reason in
    ``hold_reason``); once flying, a final executor state ends it: SUCCESS when the
    simulator reports ARRIVED, FAILED otherwise. HOLDING with a ``hold_reason`` (a
    safety stop, an empty path: waiting for a safe path) is not final; HOLDING at the
    goal with landing disabled is.
    """
    if report is not None and report.result == report.RESULT_COLLISION:
        return 'COLLISION', report.detail
    if state is None or not flying:
        return None
    name = _state_name(state)
    if getattr(state, 'gave_up', False) and name in ('LANDED', 'ABORTED', 'ERROR'):
        return 'NO_SAFE_PATH', state.hold_reason or state.detail
    if name == 'HOLDING' and getattr(state, 'hold_reason', ''):
        return None
    if name not in FINAL_STATES:
        return None
    arrived = report is not None and report.result == report.RESULT_ARRIVED
    if name in ('LANDED', 'HOLDING') and arrived:
        return 'SUCCESS', f'executor {name}, simulator reports ARRIVED'
    return 'FAILED', f'executor {name}: {state.detail}'


def path_not_taken(monitor: MissionMonitor, state, now: float, last_goal: float) -> bool:
    """Whether the executor stayed IDLE for :data:`PATH_NOT_TAKEN_AFTER` [s, mission
    clock] after the latest (non-empty) path reached the runner and after the last goal
    was sent: it did not take the path, so the goal should go again."""
    if _state_name(state) != 'IDLE':
        return False
    with monitor.lock:
        if not monitor.planned or not monitor.planned[-1]:
            return False
        path_at = monitor.plan_times[-1]
    return now - max(path_at, last_goal) > PATH_NOT_TAKEN_AFTER


def no_path_from_start(monitor: MissionMonitor, now: float) -> tuple[str, str] | None:
    """NO_SAFE_PATH when the vehicle never took off and the planner has answered only
    "no safe path" for :data:`NO_PATH_FROM_START_TIMEOUT` (it keeps retrying: the
    mission ends with its reason instead of a timeout)."""
    with monitor.lock:
        since = monitor.empty_since
        last = monitor.plan_reports[-1] if monitor.plan_reports else {}
        n = len(monitor.planned)
    if since is None or now - since < NO_PATH_FROM_START_TIMEOUT:
        return None
    why = last.get('error_msg') or 'empty path'
    return 'NO_SAFE_PATH', (f'no safe path from the start for {now - since:.0f} s '
                            f'({n} answers, the vehicle stayed on the ground): {why}')


def new_run_dir(out: Path) -> Path:
    """A fresh ``out/run_<date>_<time>[_k]`` (created here, so two missions started in
    the same second, e.g. parallel benchmark workers, never share one: they would read
    each other's parameter files and ports)."""
    out.mkdir(parents=True, exist_ok=True)
    stamp = datetime.now().strftime('%Y%m%d_%H%M%S')
    for k in range(1, 10_000):
        run_dir = out / (f'run_{stamp}' if k == 1 else f'run_{stamp}_{k}')
        try:
            run_dir.mkdir()
            return run_dir
        except FileExistsError:
            continue
    raise RuntimeError(f'no free run directory under {out}')


#: What a benchmark worker's zygote imports once for the missions' node processes (see
#: zygote.py): rclpy first (its extension loads lttng-ust, whose listener threads are the
#: only threads a fork may leave behind: the zygote applies lttng-ust's fork protocol),
#: then the node modules and their heavy dependencies, none of which starts a thread.
ZYGOTE_PRELOAD = (
    'rclpy', 'rclpy.node', 'rclpy.executors', 'rclpy.experimental', 'fm_planner_ros.node',
    'fm_planner_ros.spinner',
    'fm_planner_sim.vehicle', 'fm_planner_sim.camera', 'fm_planner_sim.camera_node',
    'fm_planner_exec.executor_node', 'fm_planner_vision.detector_node',
    'fm_planner_exec.mavlink_link',
    'fm_planner_exec.offboard', 'fm_planner_exec.safety_monitor',
    'fm_planner_exec.local_frame', 'fm_planner_exec.safety', 'fm_planner_exec.mocap',
    'fm_planner_vision.pipeline', 'fm_planner_vision.depth_detector',
    'fm_planner_vision.tracking', 'fm_planner_vision.sync', 'cv2',
    'geometry_msgs.msg', 'nav_msgs.msg', 'sensor_msgs.msg', 'std_msgs.msg',
    'std_srvs.srv', 'rosgraph_msgs.msg', 'fm_planner_msgs.msg',
    # What every rclpy node creates (parameter services and events, rosout, the type
    # description service): their type support is loaded in the zygote too.
    'builtin_interfaces.msg', 'rcl_interfaces.msg', 'rcl_interfaces.srv',
    'type_description_interfaces.srv')


def _kept_planner_spec(specs: list[ProcessSpec], info: dict):
    """The planner's spec without the per-mission params file (the kept process's
    identity) and the per-mission planner parameters (set through its service), or
    (None, {}) when the mission has no planner process."""
    for spec in specs:
        if spec.name == 'planner':
            cmd = [str(c) for c in spec.cmd]
            run_params = ['--params-file', str(info['run_params'])]
            if cmd[-2:] == run_params:
                cmd = cmd[:-2]
            params = dict(info['planner_params'])
            # use_sim_time cannot change under a running node: part of its identity.
            cmd += ['-p', f"use_sim_time:={'true' if params.pop('use_sim_time') else 'false'}"]
            return ProcessSpec(spec.name, cmd, dict(spec.env), spec.required, spec.nice,
                               spec.rt_priority), params
    return None, {}


def run_mission(opt: MissionOptions, kept_planner=None, zygote=None) -> dict:
    """Run one mission; returns the result dict (also written to result.json).

    ``kept_planner`` (a :class:`~fm_planner_bringup.kept_planner.KeptPlanner`): fly with
    that planner process, started if needed and reset for this mission, instead of a new
    one (a benchmark worker's; the result's ``planner_process`` says which).
    ``zygote`` (a :class:`~fm_planner_bringup.zygote.Zygote`): fork the mission's node
    processes from it instead of exec'ing them (a benchmark worker's: they skip their
    imports; the result's ``processes`` says how each was started)."""
    configure_dds()
    run_dir = new_run_dir(Path(opt.out_dir))
    specs, info = build_processes(opt, run_dir)
    kept_spec, kept_params = (_kept_planner_spec(specs, info) if kept_planner is not None
                              else (None, {}))
    if kept_spec is not None:
        specs = [s for s in specs if s.name != 'planner']
    scenario = info['scenario']
    say = (lambda *_a, **_k: None) if opt.quiet else print
    say(f'FM-Planner mission: scenario {scenario.name} ({scenario.description}), planner '
        f'{opt.planner} (fallback {opt.fallback or "none"}), setpoints {opt.setpoint_rate:g} Hz, '
        f'speed factor {opt.speed_factor:g}')
    say(f'  logs and outputs: {run_dir}')
    interesting = ('ERROR', 'WARN', 'SIM REPORT', 'fallback', 'replan', 'plan ', 'rejected')
    sup = Supervisor(run_dir / 'logs', echo=None if opt.quiet else sys.stdout,
                     echo_filter=lambda line: any(k in line for k in interesting),
                     zygote=zygote)
    stop = threading.Event()
    old_handlers = {s: signal.signal(s, lambda *_: stop.set())
                    for s in (signal.SIGINT, signal.SIGTERM)}
    monitor = None
    outcome, reason = 'ERROR', ''
    t_start, cpu0 = time.monotonic(), time.process_time()
    planner_process, kept_cpu0, kept_log0 = 'fresh', 0.0, 0
    try:
        if kept_spec is not None:
            # Before any other node exists: the new executor (and this runner) must never
            # see the last mission's latched path (the reset gives the planner new writers).
            started = kept_planner.ensure(kept_spec, info['run_params'], kept_params)
            kept_cpu0 = 0.0 if started else kept_planner.cpu_seconds()
            kept_log0 = 0 if started else kept_planner.log_size()
            kept_planner.prepare(kept_params, timeout=120.0)
            planner_process = (f'kept: mission {kept_planner.missions} of planner process '
                               f'{kept_planner.starts} of this worker')
        monitor = MissionMonitor(scenario, info['use_sim_time'], info['obstacles_topic'],
                                 qos_event_warnings=not opt.lockstep,
                                 events_executor=opt.lockstep,
                                 clock_topic=COARSE_CLOCK_TOPIC if opt.lockstep else '/clock')
        for spec in specs:
            sup.start(spec)
        # The mission's clock (sim time when the nodes use it): timeouts, the obstacle
        # settle time and goal resends all count the simulated flight, not the machine.
        deadline = monitor.now() + opt.timeout
        # A stalled simulation must still end: a wall-clock backstop.
        wall_deadline = t_start + opt.timeout * (3.0 if info['use_sim_time'] else 1.0)
        phase = 'waiting for the vehicle link'
        # Ground truth is the whole map in its first message: nothing to settle.
        settle = 0.0 if opt.obstacles == 'ground_truth' else opt.obstacle_settle
        monitor.settle = settle
        monitor.goal_on_frames = opt.lockstep and opt.obstacles == 'camera'
        look_until = math.inf
        last_goal = 0.0
        last_status = 0.0
        while not stop.is_set():
            failure = sup.poll_failures() or (kept_planner.failure() if kept_spec is not None
                                              else None)
            if failure is not None:
                raise failure
            now, wall = monitor.now(), time.monotonic()
            if now > deadline or wall > wall_deadline:
                # Only in sim time can the wall backstop be what ran out first: there it
                # means the simulation stalled. In real time both count the same clock.
                stalled = info['use_sim_time'] and now <= deadline
                outcome, reason = 'TIMEOUT', (
                    f'mission did not finish within {opt.timeout:.0f} s'
                    + (' of sim time' if info['use_sim_time'] and not stalled else '')
                    + (f' ({wall - t_start:.0f} s of wall time: the simulation stalled)'
                       if stalled else ''))
                break
            with monitor.lock:
                state, report = monitor.state, monitor.report
                n_obs = len(monitor.detected)
            # The vehicle's judge reports once the vehicle is ready (PX4: ready for takeoff).
            if phase == 'waiting for the vehicle link' and state is not None \
                    and state.link_ok and report is not None:
                phase = 'looking for obstacles'
                look_until = now + 20.0
            # Send the goal once the detector's obstacle set has been stable for a while
            # (the planner replans when more obstacles come into view during the flight).
            # In lockstep the goal need not wait for the runner to see the executor's
            # path subscription (0.3 s of every mission's wall time: DDS discovery,
            # which is no proof the planner sees it anyway): the simulator holds its
            # clock until the executor has the path.
            if phase == 'looking for obstacles':
                ready = monitor.goal_subscribed() and (opt.lockstep
                                                       or monitor.path_subscribed())
                monitor.goal_gate = ready
                # With the camera in lockstep the obstacle callback sends it, on the
                # frame that settles the set; here only when none settles it in time.
                if ready and (now >= look_until or (not monitor.goal_on_frames
                                                    and monitor.settled())) \
                        and monitor.take_goal('loop'):
                    monitor.send_goal()
                if monitor.goal_decided:
                    last_goal = now
                    phase = 'planning'
                    say(f'  goal {scenario.goal} sent with {n_obs} obstacle(s) detected '
                        f'so far')
            if phase == 'planning' and goal_answered(bool(monitor.planned), state):
                phase = 'flying'
            if phase == 'planning' and now - last_goal > 5.0:
                last_goal = now
                monitor.send_goal()  # a goal lost before the planner's subscription matched
            if phase == 'flying' and path_not_taken(monitor, state, now, last_goal):
                last_goal = now
                monitor.path_resends += 1
                say('  the executor did not take the path (see its log); goal sent again')
                monitor.send_goal()
            verdict = judge_flight(state, report, flying=phase == 'flying')
            if verdict is None and phase == 'flying' and _state_name(state) == 'IDLE':
                verdict = no_path_from_start(monitor, now)
            if verdict is not None:
                outcome, reason = verdict
                break
            if not opt.quiet and wall - last_status > 0.5:
                last_status = wall
                # From the simulator's true pose: the executor reports a distance only
                # while it follows a path.
                with monitor.lock:
                    here = monitor.flown[-1] if monitor.flown else None
                d = math.dist(here, scenario.goal) if here is not None else float('nan')
                line = (f'  [{wall - t_start:6.1f} s] {phase:<22} executor '
                        f'{_state_name(state):<10} mode {getattr(state, "flight_mode", "-"):<11}'
                        f' to goal {d:5.1f} m  obstacles {n_obs}')
                sys.stdout.write('\r' + line[:118].ljust(118) if sys.stdout.isatty()
                                 else line + '\n')
                sys.stdout.flush()
            # The callbacks run on the monitor's spinner: this loop only looks, 50 times
            # a second (it used to spin flat out and cost a fifth of a core).
            stop.wait(0.02)
        else:
            outcome, reason = 'INTERRUPTED', 'stopped by the user (Ctrl-C)'
    except ProcessFailure as exc:
        outcome = 'ERROR'
        reason = f'{exc}; last output:\n    ' + '\n    '.join(exc.tail[-15:])
    except KeptPlannerError as exc:
        outcome, reason = 'ERROR', str(exc)
    finally:
        if not opt.quiet and sys.stdout.isatty():
            sys.stdout.write('\n')
        # Where the machine's time went (issue: faster than real time): per process.
        cpu = {**sup.cpu_seconds(), 'mission': round(time.process_time() - cpu0, 3)}
        started = sup.started_how()
        if kept_spec is not None:
            cpu['planner'] = round(kept_planner.cpu_seconds() - kept_cpu0, 3)
            (run_dir / 'logs' / 'planner.log').write_text(kept_planner.log_since(kept_log0))
        codes = sup.stop_all()
        for s, h in old_handlers.items():
            signal.signal(s, h)
    result = _summarize(opt, scenario, monitor, outcome, reason, run_dir, codes, t_start)
    result['cpu_seconds'] = cpu
    result['planner_process'] = planner_process
    # Per process, as the supervisor started it (a refused fork falls back to exec).
    result['processes'] = started
    if monitor is not None:
        monitor.close()
    (run_dir / 'result.json').write_text(json.dumps(result, indent=2))
    if not opt.quiet:
        _print_result(result)
    return result


def _summarize(opt, scenario, monitor, outcome, reason, run_dir, codes,
               t_wall0: float | None = None) -> dict:
    report = monitor.report if monitor else None
    success = outcome == 'SUCCESS'
    act = float(report.elapsed) if report is not None else math.nan
    pl = float(report.path_length) if report is not None else (
        path_length(monitor.flown) if monitor else math.nan)
    summary = summarize([Trial(success, act, pl)])
    # Judged by the truth (every 0.05 s of sim time); the monitor's subscription to
    # vehicle/pose drops samples on a loaded machine and is only the fallback.
    timed_truth = read_truth(run_dir)
    truth = timed_truth[1] if timed_truth is not None else None
    flown = truth if truth is not None else (monitor.flown if monitor else [])
    plot = None
    stop_distances = []
    if monitor is not None:
        with monitor.lock:
            monitor.end_stop()      # a stop still in progress counts as it stands
            stop_distances = list(monitor.stop_distances)
            if timed_truth is not None and monitor.use_sim_time and monitor.stop_intervals:
                # The executor's stamps and the trajectory share the simulator's clock.
                stop_distances = stop_distances_from_truth(*timed_truth,
                                                           monitor.stop_intervals)
    if monitor is not None and opt.plots:
        from .mission_plot import plot_mission
        with monitor.lock:
            plot = plot_mission(run_dir / 'trajectory.png', scenario.bounds,
                                scenario.obstacles, monitor.detected, monitor.planned,
                                flown, scenario.start, scenario.goal,
                                DEFAULT_CLEARANCE,
                                title=f'{scenario.name}: {outcome} ({opt.planner})')
            if monitor.safety:
                from .mission_plot import plot_speed_bound
                plot_speed_bound(run_dir / 'speed_bound.png', monitor.safety,
                                 title=f'{scenario.name}: executor speed bound')
    mcap = run_dir / 'mission.mcap'
    return {
        'scenario': scenario.name, 'planner': opt.planner, 'fallback': opt.fallback,
        'setpoint_rate_hz': opt.setpoint_rate, 'speed_factor': opt.speed_factor,
        'lockstep': opt.lockstep, 'obstacles': opt.obstacles,
        'wall_time': time.monotonic() - t_wall0 if t_wall0 is not None else None,
        'outcome': outcome, 'reason': reason, 'SR': summary.sr, 'ACT': act, 'PL': pl,
        'ESS': summary.ess,
        'reasoning_time': monitor.first_path_latency if monitor else None,
        'plans_received': len(monitor.planned) if monitor else 0,
        'path_resends': monitor.path_resends if monitor else 0,
        'goal_sent_by': monitor.goal_sent_by if monitor else None,
        'holds': monitor.holds if monitor else 0,
        'stop_distances': stop_distances,
        'plan_reports': list(monitor.plan_reports) if monitor else [],
        'detected_obstacles': [o.to_dict() for o in monitor.detected] if monitor else [],
        'min_clearance': float(report.min_clearance) if report is not None else math.nan,
        'flown': [tuple(round(v, 3) for v in p) for p in flown[::4 if truth else 5]],
        'flown_source': 'simulator truth, every 0.2 s' if truth else 'vehicle/pose',
        # What the lockstep simulator waited for (wall seconds per node, frames the
        # detector handled) and how many waits it gave up: 0 means no node's slowness
        # reached the flight.
        'lockstep_waits': read_lockstep_stats(run_dir) if opt.lockstep else None,
        'mcap': str(mcap) if mcap.exists() else None,
        'plot': str(plot) if plot else None,
        'exit_codes': codes,
    }


def _print_result(r: dict) -> None:
    def f(v, unit=''):
        return '-' if v is None or (isinstance(v, float) and math.isnan(v)) else f'{v:.2f}{unit}'
    print(f'\nMission {r["outcome"]}: {r["reason"]}')
    print('| scenario | planner | SR | ACT [s] | PL [m] | ESS [%/s] | reasoning time [s] | '
          'plans | min clearance [m] |')
    print('|---|---|---|---|---|---|---|---|---|')
    print(f'| {r["scenario"]} | {r["planner"]} | {100 * r["SR"]:.0f} % | {f(r["ACT"])} | '
          f'{f(r["PL"])} | {f(r["ESS"])} | {f(r["reasoning_time"])} | {r["plans_received"]} | '
          f'{f(r["min_clearance"])} |')
    print(f'MCAP recording: {r["mcap"] or "(none)"}')
    print(f'Trajectory plot: {r["plot"] or "(none)"}')


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--scenario', default='s2',
                    help='shipped scenario name (s1, s2, obs4, obs5, t1, t2, t3) or a YAML path')
    ap.add_argument('--planner', default='llm_local', help='planner backend id')
    ap.add_argument('--fallback', default='astar', help="fallback backend id ('' = none)")
    ap.add_argument('--setpoint-rate', type=float, default=20.0, help='executor rate [Hz]')
    ap.add_argument('--speed-factor', type=float, default=1.0,
                    help='simulation speed / wall clock (> 1 runs faster, uses /clock)')
    ap.add_argument('--timeout', type=float, default=300.0, help='mission time limit [s]')
    ap.add_argument('--out', default='out/mission', help='output directory')
    ap.add_argument('--no-record', action='store_true', help='do not start the recorder')
    ap.add_argument('--no-plots', action='store_true',
                    help='no trajectory / speed-bound plots in the run directory')
    ap.add_argument('--config', default='', help='mission params file (ROS params YAML)')
    ap.add_argument('--quiet', action='store_true')
    ap.add_argument('--autopilot', choices=AUTOPILOTS, default='sim',
                    help="'sim': the embedded vehicle simulator; 'px4-sitl': a real PX4 SITL "
                         '(from $FMP_PX4_SITL)')
    ap.add_argument('--px4-estimator', choices=('mocap', 'gps'), default='mocap',
                    help='with px4-sitl: what PX4 fuses (emulated OptiTrack or GPS)')
    ap.add_argument('--obstacles', choices=OBSTACLE_SOURCES, default='camera',
                    help="'camera': synthetic RGB-D camera + detector; 'ground_truth': the "
                         "scenario's boxes, no camera (as the paper's simulated tables)")
    ap.add_argument('--lockstep', action='store_true',
                    help='sim time in lockstep with the executor and the planner: the '
                         'result does not depend on machine load; --speed-factor caps it')
    args = ap.parse_args(argv)
    opt = MissionOptions(scenario=args.scenario, planner=args.planner, fallback=args.fallback,
                         setpoint_rate=args.setpoint_rate, speed_factor=args.speed_factor,
                         timeout=args.timeout, out_dir=args.out, record=not args.no_record,
                         mission_config=args.config, quiet=args.quiet,
                         autopilot=args.autopilot, px4_estimator=args.px4_estimator,
                         obstacles=args.obstacles, lockstep=args.lockstep,
                         plots=not args.no_plots)
    try:
        result = run_mission(opt)
    except ValueError as e:
        print(f'mission: {e}', file=sys.stderr)
        return 2
    return 0 if result['outcome'] == 'SUCCESS' else 1


if __name__ == '__main__':
    sys.exit(main())
