"""Record the bag-replay regression fixtures and regenerate their golden files.

    ros2 run fm_planner_bringup record_fixtures              # all fixtures + goldens
    ros2 run fm_planner_bringup record_fixtures --only s1_planner
    ros2 run fm_planner_bringup record_fixtures --golden-only   # keep bags, redo goldens

Each fixture is recorded by the installed ``recorder`` from the simulated sources (see
:mod:`fm_planner_bringup.regression` for the list and what each test compares):

* camera fixtures: ``fm_planner_sim/camera`` renders the task's room (sensor imperfections
  off, 10 Hz, so a fixture stays far below 2 MB) while this script plays the vehicle,
  publishing ``sim/pose`` (for the camera) and ``vehicle/pose`` (recorded) as it moves from
  the task's start towards its goal (0.1 m/s, 0.3 m);
* executor fixture: this script publishes the planner's S1 path (the s1_planner golden
  path) latched on ``/planned_path``, as the planner does;
* planner fixtures: this script publishes what the mission feeds the planner: the
  scenario's boxes on ``/obstacles`` (2 Hz, as the detector), ``/vehicle/pose`` at the start
  (20 Hz) and one ``/goal_pose`` 1 s into the recording.

Golden files are the outputs of the real nodes when the fixture is replayed into them (the
same :func:`~fm_planner_bringup.regression.replay` the tests use); camera fixtures are
replayed GOLDEN_RUNS times: obstacles found in every run are required, the others
optional. Every process runs with the large-data Fast DDS profile
(config/fastdds_large_data.xml) so no frame is lost.
"""

from __future__ import annotations

from fm_planner_ros.runtime import ensure_ros_domain
import argparse
import json
import math
import os
import sys
import tempfile
import time
from pathlib import Path

from fm_planner_bringup import regression as rg

GOLDEN_RUNS = 3  # replays per camera fixture when making its golden file


def _pose_msg(node, pos, yaw):
    from fm_planner_core.frames import quat_from_yaw
    from geometry_msgs.msg import PoseStamped
    m = PoseStamped()
    m.header.stamp = node.get_clock().now().to_msg()
    m.header.frame_id = 'map'
    m.pose.position.x, m.pose.position.y, m.pose.position.z = (float(v) for v in pos)
    q = quat_from_yaw(yaw)
    m.pose.orientation.w, m.pose.orientation.x = q[0], q[1]
    m.pose.orientation.y, m.pose.orientation.z = q[2], q[3]
    return m


class Source:
    """The mission side of a fixture, in this process: pose/obstacle/goal publishers."""

    def __init__(self, context, fixture: rg.Fixture):
        import rclpy
        from fm_planner_core.scenarios import load_scenario
        from fm_planner_msgs.msg import ObstacleArray
        from geometry_msgs.msg import PoseStamped
        from fm_planner_ros.spinner import BackgroundSpinner
        from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
        self.fx = fixture
        self.sc = load_scenario(fixture.scenario)
        self.node = rclpy.create_node('fixture_source', context=context)
        self.moving_since = None
        self.goal_at = None
        reliable = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE)
        self.pose_pubs = [self.node.create_publisher(PoseStamped, '/vehicle/pose',
                                                     qos_profile_sensor_data)]
        if fixture.kind == 'executor':
            self._publish_planned_path(context)
        elif fixture.kind == 'camera':
            self.pose_pubs.append(self.node.create_publisher(PoseStamped, '/sim/pose',
                                                             qos_profile_sensor_data))
            self.node.create_timer(1.0 / 30.0, self._pose_tick)
        else:
            self.obst_pub = self.node.create_publisher(ObstacleArray, '/obstacles', reliable)
            self.goal_pub = self.node.create_publisher(PoseStamped, '/goal_pose', reliable)
            self.node.create_timer(1.0 / 20.0, self._pose_tick)
            self.node.create_timer(0.5, self._obstacle_tick)
            self.node.create_timer(0.05, self._goal_tick)
        self.spinner = BackgroundSpinner(self.node, context=context)

    def _publish_planned_path(self, context):
        from nav_msgs.msg import Path as PathMsg
        from geometry_msgs.msg import PoseStamped
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
        golden = rg.load_golden('s1_planner')  # the planner's S1 output
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.path_pub = self.node.create_publisher(PathMsg, '/planned_path', latched)
        m = PathMsg()
        m.header.frame_id = 'map'
        m.header.stamp = self.node.get_clock().now().to_msg()
        for x, y, z in golden['path']:
            p = PoseStamped()
            p.header = m.header
            p.pose.position.x, p.pose.position.y, p.pose.position.z = x, y, z
            p.pose.orientation.w = 1.0
            m.poses.append(p)
        self.path_pub.publish(m)
        self.pose_pubs = []

    def _pose_tick(self):
        s, g = self.sc.start, self.sc.goal
        yaw = math.atan2(g[1] - s[1], g[0] - s[0])
        pos = s
        if self.fx.kind == 'camera' and self.moving_since is not None:
            # slow and short: the camera must stay beyond its minimum range of every box
            d = min(0.1 * (time.monotonic() - self.moving_since), 0.3)
            u = [(b - a) / math.dist(s, g) for a, b in zip(s, g)]
            pos = tuple(a + d * k for a, k in zip(s, u))
        m = _pose_msg(self.node, pos, yaw)
        for p in self.pose_pubs:
            p.publish(m)

    def _obstacle_tick(self):
        from fm_planner_msgs.msg import Obstacle, ObstacleArray
        m = ObstacleArray()
        m.header.frame_id = 'map'
        m.header.stamp = self.node.get_clock().now().to_msg()
        for b in self.sc.obstacles:
            o = Obstacle(id=str(b.id), label=str(b.label or 'box'), confidence=1.0)
            o.center.x, o.center.y, o.center.z = (float(v) for v in b.center)
            o.size.x, o.size.y, o.size.z = (float(v) for v in b.size)
            m.obstacles.append(o)
        self.obst_pub.publish(m)

    def _goal_tick(self):
        if self.goal_at is not None and time.monotonic() >= self.goal_at:
            self.goal_at = None
            self.goal_pub.publish(_pose_msg(self.node, self.sc.goal, 0.0))

    def start(self):
        """t = 0 of the recording: start moving / schedule the goal."""
        self.moving_since = time.monotonic()
        if self.fx.kind == 'planner':
            self.goal_at = time.monotonic() + 1.0

    def close(self):
        self.spinner.stop()
        self.node.destroy_node()


def record(fixture: rg.Fixture, out: Path, context, log_dir: Path) -> dict:
    """Record one fixture to ``out``; returns the recorder's message counts per topic."""
    from fm_planner_ros.testing import executable, wait_for
    env = rg.child_env()
    procs = []
    source = Source(context, fixture)
    try:
        if fixture.kind == 'camera':
            procs.append(rg._start([executable('fm_planner_sim', 'camera'), '--ros-args',
                                    '-p', f'scenario:={fixture.scenario}', '-p', 'rate:=10.0',
                                    '-p', 'imperfections:=false'],
                                   log_dir / 'camera.log', env))
        out.unlink(missing_ok=True)
        rec_log = log_dir / f'recorder_{fixture.name}.log'
        rec = rg._start([executable('fm_planner_bringup', 'recorder'), '--ros-args',
                         '-p', f'output:={out}', '-p', 'metadata_yaml:=false',
                         '-p', 'topics:=[' + ', '.join(f'"{t}"' for t in fixture.topics) + ']'],
                        rec_log, env)
        procs.append(rec)
        ok = wait_for(lambda: all(f'recording {t} ' in rec_log.read_text()
                                  for t in fixture.topics), 30.0, 0.1)
        if not ok:
            raise RuntimeError(f'recorder did not subscribe to all of {fixture.topics}:\n'
                               + rec_log.read_text()[-2000:])
        time.sleep(0.5)
        source.start()
        time.sleep(fixture.duration)
        rg._stop(rec)
        if rec.returncode != 0:
            raise RuntimeError(f'recorder failed:\n{rec_log.read_text()[-2000:]}')
    finally:
        source.close()
        for p in reversed(procs):
            rg._stop(p)
    return bag_counts(out)


def bag_counts(bag: Path) -> dict:
    """Messages per topic in a recording."""
    from mcap.reader import make_reader
    with open(bag, 'rb') as f:
        summary = make_reader(f).get_summary()
    return {ch.topic: summary.statistics.channel_message_counts.get(cid, 0)
            for cid, ch in sorted(summary.channels.items())}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--out', type=Path, default=rg.fixtures_dir(),
                    help='fixture directory (default: the package test/fixtures)')
    ap.add_argument('--only', nargs='+', choices=sorted(rg.FIXTURES), help='fixture names')
    ap.add_argument('--golden-only', action='store_true', help='keep the bags, redo goldens')
    args = ap.parse_args(argv)
    ensure_ros_domain()
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    import rclpy
    from tqdm import tqdm
    args.out.mkdir(parents=True, exist_ok=True)
    names = [n for n in rg.FIXTURES if not args.only or n in args.only]  # planner before executor
    ctx = rclpy.context.Context()
    rclpy.init(context=ctx)
    rows = []
    try:
        with tempfile.TemporaryDirectory() as tmp:
            for name in tqdm(names, desc='fixtures', unit='fixture'):
                fx = rg.FIXTURES[name]
                bag = args.out / f'{name}.mcap'
                counts = bag_counts(bag) if args.golden_only else record(fx, bag, ctx, Path(tmp))
                result = rg.replay(fx, bag, ctx, Path(tmp))
                if fx.kind == 'camera':
                    # what the detector finds in every one of GOLDEN_RUNS replays is
                    # required, what it finds only sometimes is optional
                    runs = [result] + [rg.replay(fx, bag, ctx, Path(tmp))
                                       for _ in range(GOLDEN_RUNS - 1)]
                    required, optional = rg.stable_obstacles(
                        [r.get('obstacles', []) for r in runs])
                    result = {'messages': [r['messages'] for r in runs],
                              'obstacles': required, 'optional_obstacles': optional}
                golden = {
                    'fixture': name, 'kind': fx.kind, 'scenario': fx.scenario,
                    'node': ' '.join(Path(a).name if i == 0 else a
                                     for i, a in enumerate(rg.node_command(fx.kind))),
                    'recorded_counts': counts,
                    'tolerances': {'obstacle_pos_m': rg.OBSTACLE_POS_TOL,
                                   'obstacle_size_m': rg.OBSTACLE_SIZE_TOL,
                                   'path_length_rel': rg.PATH_LENGTH_TOL,
                                   'endpoint_m': rg.ENDPOINT_TOL,
                                   'path_clearance_m': rg.PATH_CLEARANCE},
                    **result,
                }
                problems = []
                if fx.kind == 'camera' and not result.get('obstacles'):
                    problems.append('detector found nothing')
                if fx.kind == 'executor' and result.get('final') != 'LANDED':
                    problems.append(f'flight did not land: {result}')
                if fx.kind == 'planner':
                    problems = rg.compare_path(result, result, fx.scenario) \
                        if result.get('path') else ['no path']
                if problems:
                    print(f'{name}: golden output looks wrong: {problems}', file=sys.stderr)
                    for log in sorted(Path(tmp).glob('*.log')):
                        print(f'--- {log.name}\n{log.read_text()[-1500:]}', file=sys.stderr)
                    return 1
                (args.out / f'{name}.golden.json').write_text(json.dumps(golden, indent=1)
                                                              + '\n')
                rows.append((name, bag.stat().st_size, counts, result))
    finally:
        rclpy.try_shutdown(context=ctx)
    print('| fixture | size [kB] | recorded messages | golden |')
    print('|---|---:|---|---|')
    for name, size, counts, result in rows:
        if 'obstacles' in result:
            summary = f"{len(result['obstacles'])} obstacles"
        elif 'states' in result:
            summary = ' > '.join(result['states'])
        else:
            summary = f"path {result['length']:.2f} m, {len(result['path'])} points"

        print(f'| {name} | {size / 1e3:.0f} | {counts} | {summary} |')
    return 0


if __name__ == '__main__':
    sys.exit(main())
