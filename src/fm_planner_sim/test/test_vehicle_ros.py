"""The vehicle process with ROS: ground-truth topics and /clock over real DDS."""

import threading
import time

import pytest

from fm_planner_ros.testing import executable, free_udp_port, wait_for
from fm_planner_sim.testing import MavClient

pytestmark = pytest.mark.node


class Listener:
    """A test-side node recording the simulator's topics in a spin thread."""

    def __init__(self, ctx, name='sim_listener'):
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.qos import (DurabilityPolicy, QoSProfile, ReliabilityPolicy,
                               qos_profile_sensor_data)
        from fm_planner_msgs.msg import MissionReport, ObstacleArray
        from geometry_msgs.msg import PoseStamped
        from rosgraph_msgs.msg import Clock
        self.node = rclpy.create_node(name, context=ctx)
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.got = {'report': [], 'obstacles': [], 'pose': [], 'clock': [], 'coarse': []}
        lock = threading.Lock()

        def rec(key):
            def cb(msg):
                with lock:
                    self.got[key].append((time.monotonic(), msg))
            return cb
        self.node.create_subscription(MissionReport, 'sim/report', rec('report'), latched)
        self.node.create_subscription(ObstacleArray, 'sim/obstacles', rec('obstacles'), latched)
        self.node.create_subscription(PoseStamped, 'sim/pose', rec('pose'),
                                      qos_profile_sensor_data)
        best_effort = QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT)
        self.node.create_subscription(Clock, '/clock', rec('clock'), best_effort)
        self.node.create_subscription(Clock, '/clock_coarse', rec('coarse'), best_effort)
        self.executor = SingleThreadedExecutor(context=ctx)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self.executor.spin, daemon=True)
        self.thread.start()

    def results(self):
        return [m.result for _, m in self.got['report']]

    def close(self):
        self.executor.shutdown(timeout_sec=2.0)
        self.node.destroy_node()


def test_reports_pose_obstacles_and_clock(processes, rclpy_context):
    from fm_planner_msgs.msg import MissionReport
    k = 2.0
    send, listen = free_udp_port(), free_udp_port()
    c = MavClient(send)
    lis = Listener(rclpy_context)
    # Start 2 m east of s1's goal (map (0, -7)); the goal is 1 m south of obstacle o2.
    p = processes.start([executable('fm_planner_sim', 'vehicle'), '--send-port', send,
                         '--listen-port', listen, '--speed-factor', k, '--clock',
                         '--start', '2', '-7', '0'], 'vehicle')
    try:
        assert c.wait_vehicle(20.0), processes.log(p)
        assert wait_for(lambda: lis.got['obstacles'] and lis.got['pose'] and lis.got['clock'],
                        15.0), {k: len(v) for k, v in lis.got.items()}
        obs = lis.got['obstacles'][-1][1]
        assert [o.id for o in obs.obstacles] == ['o1', 'o2']
        assert (obs.obstacles[1].center.y, obs.obstacles[1].size.x) == (-5.5, 1.0)
        pose = lis.got['pose'][-1][1]
        assert pose.header.frame_id == 'map'
        assert (pose.pose.position.x, pose.pose.position.y) == pytest.approx((2.0, -7.0))
        # /clock runs at k x wall time; pose stamps are sim time.
        t0, c0 = lis.got['clock'][-1][0], lis.got['clock'][-1][1].clock
        time.sleep(1.0)
        t1, c1 = lis.got['clock'][-1][0], lis.got['clock'][-1][1].clock
        rate = ((c1.sec + c1.nanosec * 1e-9) - (c0.sec + c0.nanosec * 1e-9)) / (t1 - t0)
        assert 0.5 * k <= rate <= 1.2 * k      # slower only if the CPU cannot keep up
        assert abs(lis.got['pose'][-1][1].header.stamp.sec - c1.sec) <= 1
        assert lis.results()[-1] == MissionReport.RESULT_IN_PROGRESS
        # Take off and fly to the goal (NED (-7, 0, -0.5)): ARRIVED.
        assert c.wait('LOCAL_POSITION_NED', timeout=5.0, since=0.0)
        target = [-7.0, 2.0, -0.5]
        c.start_stream(lambda: tuple(target), 20.0)
        time.sleep(0.3)
        assert c.command(176, 1, 6).result == 0
        assert c.command(400, 1).result == 0
        target[:] = [-7.0, 0.0, -0.5]
        assert wait_for(lambda: MissionReport.RESULT_ARRIVED in lis.results(), 12.0), \
            processes.log(p)
        arrived = next(m for _, m in lis.got['report']
                       if m.result == MissionReport.RESULT_ARRIVED)
        assert 1.5 <= arrived.path_length <= 3.0          # ~0.5 m up, ~1.7 m across
        assert 0.5 < arrived.min_clearance < 1.0          # o2's face is 1 m away, minus 0.2
        assert arrived.elapsed > 0.5
        assert 'SIM REPORT: ARRIVED' in processes.log(p)
        # Now into o2 (NED (-5.5, 0)): COLLISION overrides the arrival, and stays.
        target[:] = [-5.5, 0.0, -0.5]
        assert wait_for(lambda: MissionReport.RESULT_COLLISION in lis.results(), 10.0)
        hit = next(m for _, m in lis.got['report'] if m.result == MissionReport.RESULT_COLLISION)
        assert hit.obstacle_id == 'o2' and hit.min_clearance < 0.0
        assert 'SIM REPORT: COLLISION with o2' in processes.log(p)
        time.sleep(1.0)
        assert lis.results()[-1] == MissionReport.RESULT_COLLISION
        # A late subscriber still gets the latched report.
        late = Listener(rclpy_context, 'late_listener')
        try:
            assert wait_for(lambda: late.got['report'], 5.0)
            assert late.got['report'][0][1].result == MissionReport.RESULT_COLLISION
        finally:
            late.close()
        c.stop_stream()
        assert processes.stop(p) == 0
    finally:
        c.close()
        lis.close()


def test_coarse_clock_goes_at_its_rate_beside_clock(processes, rclpy_context, tmp_path):
    """``ros.coarse_clock_rate_hz``: /clock_coarse carries /clock's time at most that
    often (the lockstep planner and runner read it); without it, there is none."""
    send, listen = free_udp_port(), free_udp_port()
    cfg = tmp_path / 'sim.yaml'
    cfg.write_text('ros: {coarse_clock_rate_hz: 5.0}\n')
    lis = Listener(rclpy_context)
    p = processes.start([executable('fm_planner_sim', 'vehicle'), '--send-port', send,
                         '--listen-port', listen, '--speed-factor', 4.0, '--clock',
                         '--config', cfg], 'vehicle')
    try:
        assert wait_for(lambda: len(lis.got['coarse']) >= 8, 30.0), processes.log(p)
        secs = [m.clock.sec + m.clock.nanosec * 1e-9 for _, m in list(lis.got['coarse'])[-7:]]
        gaps = [b - a for a, b in zip(secs, secs[1:])]
        # Never faster than 5 Hz of sim time; one /clock step (4 ms) late at most, or a
        # few when the CPU lags behind the speed factor.
        assert min(gaps) >= 0.2 - 1e-6 and sum(gaps) / len(gaps) < 0.26, gaps
        # Each is a /clock time (the same message, published on both): a whole number of
        # physics steps (4 ms at 250 Hz), which /clock reaches too. (Not "a /clock message
        # this listener received": /clock at 250 Hz keeps one sample, so a loaded
        # listener misses some, the one with the coarse time among them.)
        step_ns = 4_000_000
        stamps = [m.clock.sec * 1_000_000_000 + m.clock.nanosec
                  for _, m in list(lis.got['coarse'])]
        assert all(t % step_ns == 0 for t in stamps), stamps
        last = stamps[-1]
        assert wait_for(lambda: max(m.clock.sec * 1_000_000_000 + m.clock.nanosec
                                    for _, m in list(lis.got['clock'])) >= last, 5.0)
        assert p.poll() is None
    finally:
        lis.close()
        processes.stop(p)
