"""Node tests over real DDS: the synthetic camera and the detector as installed
executables in their own processes; the test plays the vehicle (publishes its pose)."""

from __future__ import annotations

import math
import threading

import pytest

from fm_planner_core.frames import quat_from_yaw
from fm_planner_core.scenarios import load_scenario
from fm_planner_ros.testing import executable, wait_for

pytestmark = pytest.mark.node


class _Peer:
    """Test-side node: publishes the vehicle pose, collects obstacles."""

    def __init__(self, ctx, pose_topics=('sim/pose', 'vehicle/pose')):
        import rclpy
        from fm_planner_msgs.msg import ObstacleArray
        from geometry_msgs.msg import PoseStamped
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
        self.node = rclpy.create_node('vision_test_peer', context=ctx)
        self.PoseStamped = PoseStamped
        self.pubs = [self.node.create_publisher(PoseStamped, t, qos_profile_sensor_data)
                     for t in pose_topics]
        self.obstacles = []
        self.gt = []
        self.node.create_subscription(ObstacleArray, 'obstacles', self.obstacles.append,
                                      QoSProfile(depth=10,
                                                 reliability=ReliabilityPolicy.RELIABLE))
        self.node.create_subscription(ObstacleArray, 'camera/ground_truth/obstacles',
                                      self.gt.append, qos_profile_sensor_data)
        self.pose = None
        self.executor = SingleThreadedExecutor(context=ctx)
        self.executor.add_node(self.node)
        self._stop = threading.Event()
        self.node.create_timer(1.0 / 30.0, self._tick)
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def _spin(self):
        while not self._stop.is_set():
            self.executor.spin_once(timeout_sec=0.05)

    def _tick(self):
        if self.pose is None:
            return
        pos, yaw = self.pose
        m = self.PoseStamped()
        m.header.stamp = self.node.get_clock().now().to_msg()
        m.header.frame_id = 'map'
        m.pose.position.x, m.pose.position.y, m.pose.position.z = pos
        q = quat_from_yaw(yaw)
        m.pose.orientation.w, m.pose.orientation.x = q[0], q[1]
        m.pose.orientation.y, m.pose.orientation.z = q[2], q[3]
        for p in self.pubs:
            p.publish(m)

    def close(self):
        self._stop.set()
        self.thread.join(2)
        self.executor.shutdown()
        self.node.destroy_node()


def _start(processes, scenario, extra_cam=(), extra_det=(), env=None):
    cam = processes.start([executable('fm_planner_sim', 'camera'), '--ros-args',
                           '-p', f'scenario:={scenario}', *extra_cam], 'camera', env=env)
    det = processes.start([executable('fm_planner_vision', 'obstacle_detector'), '--ros-args',
                           '-p', 'tracker_confirm_frames:=2', *extra_det], 'detector',
                          env=env)
    return cam, det


def _matches(msg, expected, tol):
    got = [(o.center.x, o.center.y) for o in msg.obstacles]
    if len(got) != len(expected):
        return False
    return all(min(math.dist(e, g) for g in got) <= tol for e in expected)


@pytest.mark.parametrize('encoding', ['16UC1', '32FC1'])
def test_camera_to_detector_matches_scenario(processes, rclpy_context, encoding):
    """Vehicle at (0, 3, 0.5) facing -y sees S1's first cube 4 m ahead (second hidden)."""
    sc = load_scenario('s1')
    # 32FC1 at 640x480 is 1.2 MB per frame, which best-effort DDS over loopback UDP drops
    # under load; a 320x240 frame tests the encoding just as well.
    small = ['-p', 'width:=320', '-p', 'height:=240', '-p', 'fx:=307.5', '-p', 'fy:=307.5']
    cam, det = _start(processes, 's1', extra_cam=['-p', 'imperfections:=true',
                                                  '-p', f'depth_encoding:={encoding}',
                                                  *(small if encoding == '32FC1' else [])])
    peer = _Peer(rclpy_context)
    try:
        peer.pose = ((0.0, 3.0, 0.5), -math.pi / 2)
        expected = [sc.obstacles[0].center[:2]]
        ok = wait_for(lambda: peer.obstacles and _matches(peer.obstacles[-1], expected, 0.15),
                      timeout=50.0, period=0.2)
        assert ok, (f'last obstacles: {peer.obstacles[-1] if peer.obstacles else None}\n'
                    + processes.log(det)[-3000:])
        last = peer.obstacles[-1]
        assert last.header.frame_id == 'map'
        o = last.obstacles[0]
        assert o.id.startswith('v') and 0.0 < o.confidence <= 1.0
        assert abs(o.size.x - 1.0) < 0.2 and abs(o.size.y - 1.0) < 0.2
        # ground truth lists only what is in view: o1 (o2 is hidden behind it)
        assert wait_for(lambda: peer.gt, 5.0)
        assert [g.id for g in peer.gt[-1].obstacles] == ['o1']
        # the vehicle turns around: nothing new in view, and the cube stays tracked
        # (it is out of view, not gone)
        peer.pose = ((0.0, 3.0, 0.5), math.pi / 2)
        n = len(peer.obstacles)
        assert wait_for(lambda: len(peer.obstacles) > n + 10, 30.0), processes.log(det)[-3000:]
        assert _matches(peer.obstacles[-1], expected, 0.15), (
            f'{peer.obstacles[-1]}\n{processes.log(det)[-3000:]}')
    finally:
        peer.close()
    assert cam.poll() is None and det.poll() is None


def test_detector_without_pose_publishes_nothing_and_warns(processes, rclpy_context):
    """Images (camera at a fixed pose) but no vehicle pose for the detector: no
    obstacles invented, a warning in the log."""
    cam, det = _start(processes, 's1',
                      extra_cam=['-p', 'initial_pose:=[0.0, 3.0, 0.5, -1.5708]'])
    peer = _Peer(rclpy_context, pose_topics=('unused/pose',))
    try:
        assert wait_for(lambda: 'no vehicle pose' in processes.log(det)
                        or 'no pose for it' in processes.log(det), 30.0)
        assert not any(m.obstacles for m in peer.obstacles)
    finally:
        peer.close()


def test_with_the_vehicle_simulator_process(processes, rclpy_context):
    """vehicle (sim/pose, sim/obstacles) -> camera -> detector -> obstacles ~ T1's o1."""
    try:
        vehicle_exe = executable('fm_planner_sim', 'vehicle')
    except FileNotFoundError:
        pytest.skip('fm_planner_sim vehicle not installed')
    from fm_planner_ros.testing import free_udp_port
    sc = load_scenario('t1')
    # On the ground 2 m in front of o1's face, heading north (+y) as the vehicle boots.
    veh = processes.start([vehicle_exe, '--scenario', 't1', '--start', '0.5', '0.0', '0.0',
                           '--send-port', str(free_udp_port()),
                           '--listen-port', str(free_udp_port())], 'vehicle')
    cam = processes.start([executable('fm_planner_sim', 'camera'), '--ros-args',
                           '-p', 'bounds:=[-3.0, 5.0, -1.0, 9.0, 0.0, 5.0]',
                           '-p', 'imperfections:=true'], 'camera')
    det = processes.start([executable('fm_planner_vision', 'obstacle_detector'), '--ros-args',
                           '-p', 'pose_topic:=sim/pose', '-p', 'tracker_confirm_frames:=2'],
                          'detector')
    peer = _Peer(rclpy_context, pose_topics=())
    try:
        o1 = sc.obstacles[0].center[:2]

        def seen():
            return peer.obstacles and any(
                math.dist(o1, (o.center.x, o.center.y)) < 0.15
                for o in peer.obstacles[-1].obstacles)
        assert wait_for(seen, 45.0, 0.2), (processes.log(veh)[-1500:] + processes.log(cam)[-1500:]
                                           + processes.log(det)[-2000:])
        # every published obstacle is one of the scenario's (no floor/wall obstacles)
        for o in peer.obstacles[-1].obstacles:
            assert min(math.dist(b.center[:2], (o.center.x, o.center.y))
                       for b in sc.obstacles) < 0.3
    finally:
        peer.close()
    assert veh.poll() is None and cam.poll() is None and det.poll() is None


def test_a_camera_on_poses_renders_each_pose_and_the_detector_handles_each_frame_once(
        processes, rclpy_context):
    """``render_on_pose`` (lockstep): a frame for each pose message on its pose topic;
    the detector acks every frame on ``obstacles/frame_done``, with the map frame when
    obstacles went out for it and empty when it dropped it, and never handles a stamp
    twice (the simulator re-sends a frame's pose while it waits): a frame rendered again
    gets the same ack again and no second obstacle message."""
    import rclpy
    from fm_planner_msgs.msg import ObstacleArray
    from geometry_msgs.msg import PoseStamped
    from sensor_msgs.msg import Image
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
    from std_msgs.msg import Header
    from ament_index_python.packages import get_package_share_directory
    # As a mission runs them: with Fast DDS's default 0.5 MiB shared-memory segment most
    # single 640x480 depth frames are lost (a stream at 15 Hz gets some through).
    profile = (f"{get_package_share_directory('fm_planner_bringup')}"
               f"/config/fastdds_large_data.xml")
    cam, det = _start(processes, 's1', extra_cam=['-p', 'render_on_pose:=true',
                                                  '-p', 'pose_topic:=sim/camera_pose'],
                      env={'FASTRTPS_DEFAULT_PROFILES_FILE': profile})
    node = rclpy.create_node('frame_peer', context=rclpy_context)
    reliable = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    pub_cam = node.create_publisher(PoseStamped, 'sim/camera_pose', reliable)
    pub_veh = node.create_publisher(PoseStamped, 'vehicle/pose', qos_profile_sensor_data)
    done = []
    node.create_subscription(Header, 'obstacles/frame_done', done.append, reliable)
    obstacles = []
    node.create_subscription(ObstacleArray, 'obstacles', obstacles.append, reliable)
    ex = SingleThreadedExecutor(context=rclpy_context)
    ex.add_node(node)
    stop = threading.Event()
    spin = threading.Thread(target=lambda: [ex.spin_once(timeout_sec=0.05)
                                            for _ in iter(stop.is_set, True)], daemon=True)
    spin.start()

    def pose(t: float):
        m = PoseStamped()
        m.header.stamp.sec, m.header.stamp.nanosec = int(t), int(round((t % 1) * 1e9))
        m.header.frame_id = 'map'
        m.pose.position.x, m.pose.position.y, m.pose.position.z = 0.0, 3.0, 0.5
        q = quat_from_yaw(-math.pi / 2)
        m.pose.orientation.w, m.pose.orientation.x = q[0], q[1]
        m.pose.orientation.y, m.pose.orientation.z = q[2], q[3]
        return m

    def acks(t: float):
        return [h for h in list(done) if h.stamp == pose(t).header.stamp]

    def send_until_acked(t: float, vehicle: bool = False, timeout: float = 30.0) -> bool:
        def go():
            if vehicle:
                pub_veh.publish(pose(t))
            pub_cam.publish(pose(t))
            return bool(acks(t))
        return wait_for(go, timeout, 0.2)
    try:
        # No vehicle pose: the frame is dropped, and acked all the same (empty frame_id).
        # The first one waits for both processes to start and discover each other (an ack
        # sent before the detector's publisher matched our subscription is lost: the
        # re-rendered frame is acked again).
        assert send_until_acked(1.0, timeout=90.0), (processes.log(cam)[-2000:]
                                                     + processes.log(det)[-2000:])
        n = len(acks(1.0))
        for _ in range(3):
            pub_cam.publish(pose(1.0))      # rendered again: acked again, not handled again
        assert wait_for(lambda: len(acks(1.0)) > n, 30.0)
        assert send_until_acked(1.5)
        assert {h.frame_id for h in acks(1.0)} == {''}
        # With the vehicle's pose at the frame's stamp: used, obstacles out, 'map'.
        t = 2.0
        while t < 40.0 and not any(h.frame_id == 'map' for h in acks(t)):
            t += 0.1
            assert send_until_acked(t, vehicle=True)
        assert t < 40.0, processes.log(det)[-3000:]
        for _ in range(3):
            pub_cam.publish(pose(t))
        k = len(acks(t))
        assert wait_for(lambda: len(acks(t)) > k, 30.0)
        assert {h.frame_id for h in acks(t)} == {'map'}
        stamp = pose(t).header.stamp
        assert wait_for(lambda: any(o.header.stamp == stamp for o in obstacles), 10.0)
        assert len([o for o in obstacles if o.header.stamp == stamp]) == 1  # handled once
        # The depth backend reads no colour, so no colour is rendered; a reader gets it.
        assert node.count_subscribers('camera/aligned_depth_to_color/image_raw') == 1
        assert node.count_subscribers('camera/color/image_raw') == 0
        colour = []
        node.create_subscription(Image, 'camera/color/image_raw', colour.append,
                                 qos_profile_sensor_data)
        assert send_until_acked(t + 0.1, vehicle=True)

        def colour_arrives():
            pub_cam.publish(pose(t + 0.2))
            return bool(colour)
        assert wait_for(colour_arrives, 30.0, 0.2)
        assert colour[-1].encoding == 'rgb8' and colour[-1].width == 640
    finally:
        stop.set()
        spin.join(2)
        ex.shutdown()
        node.destroy_node()
    assert cam.poll() is None and det.poll() is None


def test_bad_parameters_are_refused(processes, rclpy_context):
    """A missing model stops the node with a clear error; bad runtime values are refused."""
    import rclpy
    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters
    from fm_planner_ros.services import call_service
    bad = processes.start([executable('fm_planner_vision', 'obstacle_detector'), '--ros-args',
                           '-p', 'backend:=yolo_onnx', '-p', 'model_path:=/nonexistent.onnx'],
                          'bad')
    assert bad.wait(30) == 2
    assert 'no ONNX model' in processes.log(bad)
    det = processes.start([executable('fm_planner_vision', 'obstacle_detector')], 'detector')
    from rclpy.executors import SingleThreadedExecutor
    node = rclpy.create_node('param_client', context=rclpy_context)
    ex = SingleThreadedExecutor(context=rclpy_context)
    ex.add_node(node)
    try:
        cli = node.create_client(SetParameters, '/obstacle_detector/set_parameters')
        assert cli.wait_for_service(timeout_sec=20.0)

        def set_(name, value):
            if isinstance(value, list):
                v = ParameterValue(type=ParameterType.PARAMETER_DOUBLE_ARRAY,
                                   double_array_value=value)
            else:
                v = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=value)
            return call_service(ex, cli, SetParameters.Request(
                parameters=[Parameter(name=name, value=v)]), 30.0, resend_after=3.0).results[0]
        assert not set_('roi', [1.0, 2.0, 3.0]).successful  # needs 6 values
        assert not set_('min_range', 9.0).successful  # >= max_range 8.0
        assert not set_('tracker_smoothing', 0.0).successful  # outside its range
        assert set_('max_range', 6.0).successful
    finally:
        ex.shutdown()
        node.destroy_node()
    assert det.poll() is None
