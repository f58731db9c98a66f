"""Bag-replay regression: fixture catalogue, node commands, replay-and-collect, comparisons.

Shared by ``record_fixtures`` (which records the fixtures and writes the golden files) and
the tests in ``test/test_replay_regression.py`` (which replay the fixtures into the real
node executables and compare with the golden files), so both run the nodes identically.

Fixtures (``test/fixtures/<name>.mcap``, golden ``test/fixtures/<name>.golden.json``):

* ``t1_camera``, ``t2_camera``, ``t3_camera`` - the simulator's RGB-D camera (colour, aligned
  depth, camera_info) and ``/vehicle/pose`` while the vehicle moves 0.3 m from the task's
  start towards its goal; replayed into ``fm_planner_vision/obstacle_detector``; compared:
  the final ``/obstacles`` set: every golden obstacle found (centre and size within a
  tolerance), no detection that is neither golden nor one of the scenario's boxes.
* ``s1_planner``, ``s2_planner`` - ``/obstacles`` (the scenario's boxes, as a detector would
  publish them), ``/vehicle/pose`` at the start, one ``/goal_pose``; replayed into
  ``fm_planner_server/planner``; compared: ``/planned_path`` starts/ends at start/goal, is
  collision-free with the scenario's boxes and its length is within a tolerance of the
  golden one.
* ``s1_executor`` - the latched ``/planned_path`` the planner produced for S1 (its golden
  path); replayed into ``fm_planner_exec/executor`` flying the embedded simulator
  ``fm_planner_sim/vehicle`` over UDP MAVLink; compared: the executor's state sequence
  (``executor/state`` names, repeats collapsed) from PRE_STREAM on, and that it ends LANDED.
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Dict, List, Optional

COLOR_TOPIC = '/camera/color/image_raw'
CAMERA_TOPICS = [COLOR_TOPIC, '/camera/aligned_depth_to_color/image_raw',
                 '/camera/color/camera_info', '/vehicle/pose']
PLANNER_TOPICS = ['/obstacles', '/vehicle/pose', '/goal_pose']
EXECUTOR_TOPICS = ['/planned_path']


@dataclass(frozen=True)
class Fixture:
    """One fixture: what it records and which node it is replayed into."""

    name: str
    kind: str          # 'camera' | 'planner' | 'executor'
    scenario: str
    duration: float    # recorded stream length [s]

    @property
    def topics(self) -> List[str]:
        """What the fixture's bag records (a camera's bag has colour, as a RealSense's)."""
        return {'camera': CAMERA_TOPICS, 'planner': PLANNER_TOPICS,
                'executor': EXECUTOR_TOPICS}[self.kind]

    @property
    def read_topics(self) -> List[str]:
        """What the node under replay subscribes to, which the replayer waits for: the
        detector's depth backend reads no colour."""
        if self.kind == 'camera':
            return [t for t in CAMERA_TOPICS if t != COLOR_TOPIC]
        return self.topics


FIXTURES: Dict[str, Fixture] = {f.name: f for f in [
    Fixture('t1_camera', 'camera', 't1', 3.0),
    Fixture('t2_camera', 'camera', 't2', 3.0),
    Fixture('t3_camera', 'camera', 't3', 3.0),
    Fixture('s1_planner', 'planner', 's1', 2.5),
    Fixture('s2_planner', 'planner', 's2', 2.5),
    Fixture('s1_executor', 'executor', 's1', 1.0),
]}
FINAL_STATES = ('LANDED', 'ABORTED', 'ERROR', 'LINK_LOST')
FLIGHT_TIMEOUT = 120.0   # [s] wall time for the executor fixture's flight

#: tolerances of the comparisons (documented in the golden files too)
OBSTACLE_POS_TOL = 0.3   # [m] horizontal centre distance to the golden obstacle
OBSTACLE_SIZE_TOL = 0.3  # [m] per axis
PATH_LENGTH_TOL = 0.10   # relative to the golden length
ENDPOINT_TOL = 0.35      # [m] path start/end vs the scenario's start/goal
PATH_CLEARANCE = 0.7     # [m] surface clearance the planner uses by default


def fixtures_dir() -> Path:
    """``test/fixtures`` of this package's source tree (develop installs point at it)."""
    return Path(__file__).resolve().parent.parent / 'test' / 'fixtures'


def large_data_profile() -> Optional[str]:
    """Path of config/fastdds_large_data.xml (source tree or installed share)."""
    here = Path(__file__).resolve().parent.parent / 'config' / 'fastdds_large_data.xml'
    if here.is_file():
        return str(here)
    try:
        from ament_index_python.packages import get_package_share_directory
        p = Path(get_package_share_directory('fm_planner_bringup')) / 'config' / \
            'fastdds_large_data.xml'
        return str(p) if p.is_file() else None
    except Exception:  # noqa: BLE001 - not installed: Fast DDS defaults
        return None


def node_commands(kind: str) -> List[List[str]]:
    """Command lines of the process(es) a fixture kind is replayed into."""
    if kind != 'executor':
        return [node_command(kind)]
    from fm_planner_ros.runtime import free_udp_port
    from fm_planner_exec.harness import executor_command, sim_command
    send, listen = free_udp_port(), free_udp_port()
    return [sim_command(send, listen, 's1', 1.0), executor_command(send, 20.0)]


def node_command(kind: str) -> List[str]:
    """Command line of the node a fixture kind is replayed into (installed executable)."""
    from fm_planner_ros.runtime import executable
    if kind == 'executor':
        return [str(executable('fm_planner_exec', 'executor')), '--ros-args']
    if kind == 'camera':
        return [str(executable('fm_planner_vision', 'obstacle_detector')), '--ros-args',
                '-p', 'tracker_confirm_frames:=2']
    if kind == 'planner':
        return [str(executable('fm_planner_server', 'planner')), '--ros-args',
                '-p', 'default_planner:=astar']
    raise ValueError(kind)


def replayer_command(bag: Path, wait_topics: List[str], rate: float = 1.0,
                     restamp: List[str] = ()) -> List[str]:
    """``restamp``: topics played with fresh header stamps (see the replayer)."""
    from fm_planner_ros.runtime import executable
    cmd = [str(executable('fm_planner_bringup', 'replayer')), '--ros-args',
           '-p', f'bag:={bag}', '-p', f'rate:={rate}', '-p', 'linger:=1.0',
           '-p', 'wait_timeout:=30.0',
           '-p', 'wait_for_subscribers:=[' + ', '.join(f'"{t}"' for t in wait_topics) + ']']
    if restamp:
        cmd += ['-p', 'restamp:=[' + ', '.join(f'"{t}"' for t in restamp) + ']']
    return cmd


# --------------------------------------------------------------------------- collecting

class Collector:
    """In-process rclpy node collecting a node's outputs (obstacles or planned path)."""

    def __init__(self, context, kind: str):
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
        self.node = rclpy.create_node('regression_collector', context=context)
        self.messages: list = []
        if kind == 'executor':
            from fm_planner_msgs.msg import ExecutorState
            self.node.create_subscription(ExecutorState, '/executor/state',
                                          self.messages.append, 50)
        elif kind == 'camera':
            from fm_planner_msgs.msg import ObstacleArray
            self.node.create_subscription(ObstacleArray, '/obstacles', self.messages.append,
                                          QoSProfile(depth=100,
                                                     reliability=ReliabilityPolicy.RELIABLE))
        else:
            from nav_msgs.msg import Path as PathMsg
            self.node.create_subscription(PathMsg, '/planned_path', self.messages.append,
                                          QoSProfile(depth=1,
                                                     reliability=ReliabilityPolicy.RELIABLE,
                                                     durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self.executor = SingleThreadedExecutor(context=context)
        self.executor.add_node(self.node)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self):
        while not self._stop.is_set():
            try:
                self.executor.spin_once(timeout_sec=0.05)
            except Exception:  # noqa: BLE001 - context gone at shutdown
                return

    def close(self):
        self._stop.set()
        self._thread.join(2)
        self.node.destroy_node()


def obstacles_to_json(msg) -> List[dict]:
    return [{'id': o.id, 'label': o.label,
             'center': [round(o.center.x, 3), round(o.center.y, 3), round(o.center.z, 3)],
             'size': [round(o.size.x, 3), round(o.size.y, 3), round(o.size.z, 3)]}
            for o in msg.obstacles]


def path_to_json(msg) -> List[List[float]]:
    return [[round(p.pose.position.x, 3), round(p.pose.position.y, 3),
             round(p.pose.position.z, 3)] for p in msg.poses]


def result_from(kind: str, messages: list) -> dict:
    """The comparable result of one replay: final obstacles, or the planned path."""
    if not messages:
        return {'messages': 0}
    last = messages[-1]
    if kind == 'executor':
        seq = []
        for m in messages:
            if not seq or seq[-1] != m.state_name:
                seq.append(m.state_name)
        return {'messages': len(messages), 'states': seq, 'final': last.state_name,
                'detail': last.detail}
    if kind == 'camera':
        return {'messages': len(messages), 'obstacles': obstacles_to_json(last)}
    from fm_planner_core.geometry import path_length
    pts = path_to_json(last)
    return {'messages': len(messages), 'path': pts, 'length': round(path_length(pts), 3)}


def _start(args, log: Path, env: dict) -> subprocess.Popen:
    return subprocess.Popen([str(a) for a in args], stdout=open(log, 'w'),
                            stderr=subprocess.STDOUT, env=env, start_new_session=True)


def _stop(p: subprocess.Popen, timeout: float = 10.0):
    if p.poll() is None:
        try:
            os.killpg(p.pid, signal.SIGINT)
            p.wait(timeout)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait(5)
        except ProcessLookupError:
            pass


def child_env() -> dict:
    env = dict(os.environ)
    prof = large_data_profile()
    if prof and 'FASTRTPS_DEFAULT_PROFILES_FILE' not in env:
        env['FASTRTPS_DEFAULT_PROFILES_FILE'] = prof
    return env


def replay(fixture: Fixture, bag: Path, context, log_dir: Path,
           start: Optional[Callable] = None, settle: float = 2.0) -> dict:
    """Replay ``bag`` into the fixture's node; return :func:`result_from` + logs on failure.

    ``start(args, name)`` starts a process (tests pass their ``processes.start``); by
    default processes are started and stopped here.
    """
    env = child_env()
    own: list = []

    def launch(args, name):
        if start is not None:
            return start(args, name)
        p = _start(args, log_dir / f'{name}.log', env)
        own.append(p)
        return p

    collector = Collector(context, fixture.kind)
    try:
        nodes = [launch(cmd, f'{fixture.kind}_node{i}')
                 for i, cmd in enumerate(node_commands(fixture.kind))]
        if fixture.kind == 'executor':
            # the state sequence is the result: be matched to the executor before the path
            # (and with it the flight) starts, however slow discovery is today
            end = time.monotonic() + 30.0
            while not collector.messages and time.monotonic() < end:
                time.sleep(0.05)
            if not collector.messages:
                raise RuntimeError('no executor/state within 30 s of starting the executor')
        # half speed for images: the detector keeps up even on a loaded 2-core machine
        rate = 0.5 if fixture.kind == 'camera' else 1.0
        # The executor ignores paths planned before it started (planned_path is latched):
        # the recorded path is replayed as if planned now.
        restamp = ['/planned_path'] if fixture.kind == 'executor' else []
        rep = launch(replayer_command(bag, fixture.read_topics, rate, restamp), 'replayer')
        end = time.monotonic() + 2 * fixture.duration + 60.0
        while rep.poll() is None and time.monotonic() < end:
            time.sleep(0.1)
        if rep.poll() is None:
            raise RuntimeError(f'replayer still running after {fixture.duration + 60:.0f} s')
        if rep.returncode != 0:
            raise RuntimeError(f'replayer exited with {rep.returncode}')
        if fixture.kind == 'executor':  # the flight itself takes a while
            end = time.monotonic() + FLIGHT_TIMEOUT
            while time.monotonic() < end and not (
                    collector.messages and collector.messages[-1].state_name in FINAL_STATES):
                time.sleep(0.2)
        time.sleep(settle)  # the node finishes the last frames / plan
        for node in nodes:
            if node.poll() is not None:
                raise RuntimeError(f'{fixture.kind} process died with {node.returncode}')
        return result_from(fixture.kind, list(collector.messages))
    finally:
        collector.close()
        for p in reversed(own):
            _stop(p)


# --------------------------------------------------------------------------- comparing

def stable_obstacles(runs: List[List[dict]], pos_tol: float = OBSTACLE_POS_TOL):
    """Split detections of repeated replays into (required, optional) golden obstacles.

    Detections are clustered across runs by horizontal centre distance; a cluster seen in
    every run is required (mean centre and size), one seen in only some runs (a box at the
    edge of the view, a sliver behind another) is optional.
    """
    clusters: List[List[dict]] = []
    for run in runs:
        for o in run:
            for c in clusters:
                if math.dist(c[0]['center'][:2], o['center'][:2]) <= pos_tol:
                    c.append(o)
                    break
            else:
                clusters.append([o])
    required, optional = [], []
    for c in clusters:
        mean = {'id': c[0]['id'], 'label': c[0]['label'], 'seen_in_runs': len(c),
                'center': [round(sum(o['center'][k] for o in c) / len(c), 3) for k in range(3)],
                'size': [round(sum(o['size'][k] for o in c) / len(c), 3) for k in range(3)]}
        (required if len(c) >= len(runs) else optional).append(mean)
    return required, optional


def compare_obstacles(got: dict, golden: dict, pos_tol: float = OBSTACLE_POS_TOL,
                      size_tol: float = OBSTACLE_SIZE_TOL) -> List[str]:
    """Differences between a detector result and its golden (empty list = match).

    Every golden ``obstacles`` entry must be detected (centre within ``pos_tol``, each size
    within ``size_tol``); every detection must be a golden or ``optional_obstacles`` entry.
    """
    diffs = []
    g_obs = got.get('obstacles')
    e_obs, optional = golden['obstacles'], golden.get('optional_obstacles', [])
    if g_obs is None:
        return ['detector published no obstacles at all']
    free = list(g_obs)
    for e in e_obs:
        best = min(free, key=lambda g: math.dist(g['center'][:2], e['center'][:2]),
                   default=None)
        d = math.dist(best['center'][:2], e['center'][:2]) if best else math.inf
        if d > pos_tol:
            near = f'nearest detection {best["center"]} is {d:.2f} m away' if best else \
                'nothing left to match'
            diffs.append(f'golden obstacle at {e["center"]} not detected ({near}, '
                         f'tolerance {pos_tol} m)')
            continue
        free.remove(best)
        ds = [abs(a - b) for a, b in zip(best['size'], e['size'])]
        if max(ds) > size_tol:
            diffs.append(f'obstacle at {e["center"]}: size {best["size"]} vs golden '
                         f'{e["size"]} (tolerance {size_tol} m)')
    for g in free:
        if not any(math.dist(g['center'][:2], o['center'][:2]) <= pos_tol for o in optional):
            diffs.append(f'unexpected obstacle at {g["center"]} size {g["size"]} (golden: '
                         f'{[o["center"] for o in e_obs]}, optional: '
                         f'{[o["center"] for o in optional]})')
    return diffs


def compare_path(got: dict, golden: dict, scenario: str,
                 length_tol: float = PATH_LENGTH_TOL) -> List[str]:
    """Differences between a planner result and its golden (empty list = match)."""
    from fm_planner_core.geometry import CollisionChecker, interpolate
    from fm_planner_core.scenarios import load_scenario
    if not got.get('path'):
        return ['planner published no planned_path']
    sc = load_scenario(scenario)
    pts = [tuple(p) for p in got['path']]
    diffs = []
    if math.dist(pts[0], sc.start) > ENDPOINT_TOL:
        diffs.append(f'path starts at {pts[0]}, scenario start {sc.start}')
    if math.dist(pts[-1], sc.goal) > ENDPOINT_TOL:
        diffs.append(f'path ends at {pts[-1]}, scenario goal {sc.goal}')
    checker = CollisionChecker(sc.obstacles, sc.bounds, clearance=PATH_CLEARANCE - 0.01)
    bad = checker.first_violation(interpolate(pts, 0.05))
    if bad is not None:
        diffs.append(f'path violates {PATH_CLEARANCE} m clearance: {bad}')
    g, e = got['length'], golden['length']
    if abs(g - e) > length_tol * e:
        diffs.append(f'path length {g:.2f} m vs golden {e:.2f} m '
                     f'(tolerance {100 * length_tol:.0f} %)')
    return diffs


def compare_states(got: dict, golden: dict) -> List[str]:
    """Executor state sequences from PRE_STREAM on must be equal and end LANDED."""
    def flight(seq):
        return seq[seq.index('PRE_STREAM'):] if 'PRE_STREAM' in seq else seq
    if not got.get('states'):
        return ['executor published no state']
    diffs = []
    g, e = flight(got['states']), flight(golden['states'])
    if g != e:
        diffs.append(f'state sequence {g} != golden {e} (whole run: {got["states"]})')
    if got['final'] != 'LANDED':
        diffs.append(f'final state {got["final"]} ({got.get("detail", "")}), expected LANDED')
    return diffs


def compare(fixture: Fixture, got: dict, golden: dict) -> List[str]:
    if fixture.kind == 'executor':
        return compare_states(got, golden)
    if fixture.kind == 'camera':
        # a detection of a real box of the scenario is never "unexpected", even if the
        # golden replays missed it (a sliver behind another box, the edge of the view)
        from fm_planner_core.scenarios import load_scenario
        truth = [{'center': list(b.center)} for b in load_scenario(fixture.scenario).obstacles]
        golden = {**golden, 'optional_obstacles': golden.get('optional_obstacles', []) + truth}
        return compare_obstacles(got, golden)
    return compare_path(got, golden, fixture.scenario)


def load_golden(name: str, directory: Optional[Path] = None) -> dict:
    path = (directory or fixtures_dir()) / f'{name}.golden.json'
    return json.loads(path.read_text())
