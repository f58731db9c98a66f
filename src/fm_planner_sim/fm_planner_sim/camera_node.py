"""ROS 2 node ``camera``: the synthetic RealSense-like RGB-D camera of the simulator.

Subscribes the simulator's ground truth, ``sim/pose`` (geometry_msgs/PoseStamped, map
ENU, best effort) and ``sim/obstacles`` (fm_planner_msgs/ObstacleArray, transient
local) -- or loads a scenario itself (parameter ``scenario`` or ``--scenario NAME``)
when run standalone. Publishes with the RealSense driver's names (sensor QoS):

* ``camera/color/image_raw`` (rgb8; rendered only while it has a subscriber: the depth
  backend of the detector does not read it)
* ``camera/aligned_depth_to_color/image_raw`` (16UC1 mm, 0 = no data; or 32FC1 m)
* ``camera/color/camera_info`` (D435i-like 640x480 intrinsics)
* ``camera/ground_truth/obstacles`` (ObstacleArray, map: only boxes in view; for
  evaluation, never for the planner)

Every frame is stamped with the stamp of the pose it was rendered from (sim time when
the simulator runs with sim time), so a detector can look the pose up exactly. Without
a pose the camera renders nothing, unless ``initial_pose`` is set (then it renders from
that pose, stamped with the node clock, until the first pose arrives).

With ``render_on_pose`` the camera renders one frame for every pose message instead of
at ``rate``: a lockstep mission points ``pose_topic`` at ``sim/camera_pose``, where the
simulator publishes the pose at each frame time and holds its clock until the detector
has handled that frame (it sends the pose again while it waits: a frame lost on the way
is rendered again; the detector never handles a stamp twice, it acks it again).
The rendering runs on a worker thread, newest pose first.
"""

from __future__ import annotations

import array
import math
import sys
import threading

import numpy as np

from fm_planner_core.params import ParamSpec
from fm_planner_msgs.msg import Obstacle, ObstacleArray
from fm_planner_ros.conversions import stamp_ns
from fm_planner_ros.node import FmpNode, run_node
from fm_planner_ros.params import NodeParameters
from geometry_msgs.msg import PoseStamped
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy,
                       qos_profile_sensor_data)
from sensor_msgs.msg import CameraInfo, Image

from fm_planner_core.frames import quat_from_yaw
from fm_planner_core.geometry import Bounds, Box
from fm_planner_core.scenarios import load_scenario

from .camera import (CameraInfoData, Imperfections, Intrinsics, Mount, RGBDCamera,
                     room_from_bounds)


_RS = Imperfections.realsense()
#: The camera's parameters.
PARAMS = (
    ParamSpec('scenario', '', "scenario name or YAML path to load obstacles from "
              "('' = sim/obstacles)", read_only=True),
    ParamSpec('rate', 15.0, 'frames per second [Hz]', 0.1, 120.0, read_only=True),
    ParamSpec('width', 640, 'image width [px]', 16, 4096, read_only=True),
    ParamSpec('height', 480, 'image height [px]', 16, 4096, read_only=True),
    ParamSpec('fx', 615.0, 'focal length x at width x height [px]', 1.0, 1e5, read_only=True),
    ParamSpec('fy', 615.0, 'focal length y [px]', 1.0, 1e5, read_only=True),
    ParamSpec('cx', -1.0, 'principal point x [px] (-1 = centre)', -1.0, 1e5, read_only=True),
    ParamSpec('cy', -1.0, 'principal point y [px] (-1 = centre)', -1.0, 1e5, read_only=True),
    ParamSpec('depth_encoding', '16UC1', "'16UC1' (mm, 0 = no data) or '32FC1' (m, NaN = "
              "no data)", choices=('16UC1', '32FC1'), read_only=True),
    ParamSpec('camera_mount_xyz', [0.1, 0.0, 0.0], 'camera in base_link (FLU) [m]', read_only=True),
    ParamSpec('camera_mount_rpy', [0.0, 0.0, 0.0], 'camera roll, pitch (>0 down), yaw [rad]',
              read_only=True),
    ParamSpec('frame_id', 'camera_color_optical_frame', 'frame of the images', read_only=True),
    ParamSpec('bounds', [0.0], 'workspace [xmin, xmax, ymin, ymax, zmin, zmax] the walls surround, '
              'with sim/obstacles; [0.0] = the paper workspace', read_only=True),
    ParamSpec('wall_margin', 1.0, 'walls this far outside the scenario bounds [m]; < 0 = no '
              'walls', -1.0, 100.0, read_only=True),
    ParamSpec('pose_topic', 'sim/pose', 'ground-truth vehicle pose (PoseStamped)', read_only=True),
    ParamSpec('render_on_pose', False, 'render a frame for each pose message on pose_topic '
              '(the simulator\'s frame times in lockstep) instead of at rate', read_only=True),
    ParamSpec('initial_pose', [0.0], "[x, y, z, yaw] to render from until a pose arrives on "
              "pose_topic, frames stamped with the node clock (a detector then needs "
              "the same pose); [0.0] = render nothing until a pose arrives", read_only=True),
    ParamSpec('imperfections', False, 'enable the sensor imperfections below'),
    ParamSpec('min_range', _RS.min_range, 'depth nearer than this reads 0 [m]', 0.0, 100.0),
    ParamSpec('max_range', _RS.max_range, 'depth farther than this reads 0 [m]', 0.1, 100.0),
    ParamSpec('depth_noise_base', _RS.depth_noise_base, 'depth sigma constant part [m]',
              0.0, 1.0),
    ParamSpec('depth_noise_coeff', _RS.depth_noise_coeff, 'depth sigma = base + coeff * z^2 '
              '[1/m]', 0.0, 1.0),
    ParamSpec('edge_hole_px', _RS.edge_hole_px, 'half-width of hole bands at depth edges [px]',
              0, 50),
    ParamSpec('edge_hole_prob', _RS.edge_hole_prob, 'hole probability in those bands',
              0.0, 1.0),
    ParamSpec('dropout_prob', _RS.dropout_prob, 'probability of a pixel without depth',
              0.0, 1.0),
    ParamSpec('color_noise_std', _RS.color_noise_std, 'colour noise sigma [0-255]',
              0.0, 255.0),
    ParamSpec('exposure_std', _RS.exposure_std, 'relative per-frame gain jitter', 0.0, 1.0),
    ParamSpec('seed', 0, 'noise seed', 0, 2 ** 31 - 1, read_only=True),
    ParamSpec('ground_truth_min_px', 20, 'pixels a box needs to count as in view', 1, 100000),
)


class CameraNode(FmpNode):
    """Renders and publishes one RGB-D frame per timer tick from the newest pose."""

    def __init__(self, scenario: str | None = None, **kwargs):
        super().__init__('camera', **kwargs)
        self.params = NodeParameters(self, PARAMS, validator=self._imperfections,
                                     on_change=self._on_params)
        g = dict(self.params.values)
        if scenario:
            g['scenario'] = scenario
        w, h = g['width'], g['height']
        self.intr = Intrinsics(w, h, g['fx'], g['fy'], g['cx'] if g['cx'] >= 0 else w / 2.0,
                               g['cy'] if g['cy'] >= 0 else h / 2.0)
        if len(g['camera_mount_xyz']) != 3 or len(g['camera_mount_rpy']) != 3:
            raise ValueError('camera_mount_xyz and camera_mount_rpy need 3 values each')
        mount = Mount(tuple(g['camera_mount_xyz']), tuple(g['camera_mount_rpy']))
        self.cam = RGBDCamera((), None, self.intr, mount, self._imperfections(g), g['seed'])
        self.wall_margin = g['wall_margin']
        b = list(g['bounds'])
        if len(b) == 6:
            self.bounds = Bounds(*[float(v) for v in b])
        elif b == [0.0]:
            self.bounds = Bounds()
        else:
            raise ValueError(f'bounds needs 6 values, got {b}')
        self.encoding = g['depth_encoding']
        self.frame_id = g['frame_id']
        self.info = CameraInfoData.from_intrinsics(self.intr)
        self._lock = threading.Lock()
        self._pose = None  # (stamp msg or None, position, quaternion)
        self._rendered_stamp = None
        self._pose_seq = self._rendered_seq = 0   # render_on_pose: poses received, rendered
        self._last_frame = None     # (Frame, boxes) of _rendered_stamp
        if g['scenario']:
            sc = load_scenario(g['scenario'])
            self._set_world(sc.obstacles, sc.bounds)
            self.get_logger().info(f"camera: scenario {sc.name}, {len(sc.obstacles)} obstacles")
        ip = list(g['initial_pose'])
        if len(ip) == 4:
            self._pose = (None, tuple(ip[:3]), quat_from_yaw(ip[3]))
        elif ip != [0.0]:
            raise ValueError(f'initial_pose needs [x, y, z, yaw], got {ip}')

        inputs = MutuallyExclusiveCallbackGroup()
        render = MutuallyExclusiveCallbackGroup()
        self.create_subscription(PoseStamped, g['pose_topic'], self._on_pose,
                                 qos_profile_sensor_data, callback_group=inputs)
        if not g['scenario']:
            latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                                 durability=DurabilityPolicy.TRANSIENT_LOCAL,
                                 history=HistoryPolicy.KEEP_LAST)
            self.create_subscription(ObstacleArray, 'sim/obstacles', self._on_obstacles,
                                     latched, callback_group=inputs)
        sensor = qos_profile_sensor_data
        self.pub_color = self.create_publisher(Image, 'camera/color/image_raw', sensor)
        self.pub_depth = self.create_publisher(
            Image, 'camera/aligned_depth_to_color/image_raw', sensor)
        self.pub_info = self.create_publisher(CameraInfo, 'camera/color/camera_info', sensor)
        self.pub_gt = self.create_publisher(ObstacleArray, 'camera/ground_truth/obstacles',
                                            sensor)
        self.frames = 0
        self.render_on_pose = bool(g['render_on_pose'])
        self._wake = threading.Condition(self._lock)
        self._stopping = False
        if self.render_on_pose:
            self._worker = threading.Thread(target=self._render_loop, name='camera_render',
                                            daemon=True)
            self._worker.start()
        else:
            self.create_timer(1.0 / g['rate'], self._tick, callback_group=render)

    @staticmethod
    def _imperfections(g: dict) -> Imperfections:
        if not g['imperfections']:
            return Imperfections(min_range=g['min_range'], max_range=g['max_range'])
        return Imperfections(g['min_range'], g['max_range'], g['depth_noise_base'],
                             g['depth_noise_coeff'], g['edge_hole_px'], g['edge_hole_prob'],
                             dropout_prob=g['dropout_prob'],
                             color_noise_std=g['color_noise_std'],
                             exposure_std=g['exposure_std'])

    def _on_params(self, imperfections: Imperfections, changed) -> None:
        self.cam.imperfections = imperfections

    def _set_world(self, boxes, bounds=None) -> None:
        with self._lock:
            self.cam.set_obstacles(boxes)
            self._last_frame = None     # another world: a resent stamp renders it
            if bounds is not None and self.wall_margin >= 0.0:
                self.cam.room = room_from_bounds(bounds, self.wall_margin)

    def _on_obstacles(self, msg: ObstacleArray) -> None:
        boxes = []
        for o in msg.obstacles:
            try:
                boxes.append(Box((o.center.x, o.center.y, o.center.z),
                                 (o.size.x, o.size.y, o.size.z), id=o.id, label=o.label))
            except ValueError as e:
                self.get_logger().warn(f'ignoring obstacle {o.id!r}: {e}')
        self._set_world(boxes, self.bounds)

    def _on_pose(self, msg: PoseStamped) -> None:
        p, q = msg.pose.position, msg.pose.orientation
        vals = (p.x, p.y, p.z, q.w, q.x, q.y, q.z)
        if not all(math.isfinite(v) for v in vals) or (q.w, q.x, q.y, q.z) == (0, 0, 0, 0):
            self.get_logger().warn('ignoring a non-finite pose', throttle_duration_sec=5.0)
            return
        with self._lock:
            self._pose = (msg.header.stamp, (p.x, p.y, p.z), (q.w, q.x, q.y, q.z))
            self._pose_seq += 1
            if self.render_on_pose:
                self._wake.notify()

    def _tick(self, again: bool = False) -> None:
        """Render and publish a frame from the newest pose; ``again``: even when its stamp
        was rendered already."""
        with self._lock:
            pose = self._pose
            if pose is None:
                return
            stamp, pos, quat = pose
            same = stamp is not None and stamp == self._rendered_stamp
            if same and not again:
                return  # no new pose since the last frame (paused sim): nothing new to see
            self._rendered_seq = self._pose_seq
            # Colour only for a reader: the depth backend reads depth and camera_info
            # alone, and a 640x480 colour image is 0.9 MB to render, send and receive.
            color = self.pub_color.get_subscription_count() > 0
            cached = self._last_frame
            if same and cached is not None and (cached[0].color is not None or not color):
                # The same stamp again (a lockstep simulator resends a frame's pose when
                # no ack came): the same images, not a new render, whose noise draws
                # would change every later frame by how often the pose was resent.
                frame, boxes = cached
            else:
                self._rendered_stamp = stamp
                frame = self.cam.render(pos, quat, color=color, stamp_ns=None if stamp is None
                                        else stamp_ns(stamp))
                boxes = self.cam.obstacles
                self._last_frame = (frame, boxes)
        if stamp is None:
            stamp = self.get_clock().now().to_msg()
        self._publish(frame, stamp, boxes)

    def _render_loop(self) -> None:
        """``render_on_pose``: a frame for each pose message (the newest when several came
        meanwhile), off the executor's thread (a frame is milliseconds of numpy; the pose
        callback only hands the pose over)."""
        while True:
            with self._lock:
                while not self._stopping and self._pose_seq == self._rendered_seq:
                    self._wake.wait()
                if self._stopping:
                    return
            try:
                self._tick(again=True)
            except Exception as e:  # noqa: BLE001 - a bad frame must not end the camera
                self.get_logger().error(f'frame not rendered: {e}',
                                        throttle_duration_sec=5.0)

    def destroy_node(self):
        with self._lock:
            self._stopping = True
            self._wake.notify_all()
        if self.render_on_pose and self._worker.is_alive():
            self._worker.join(timeout=2.0)
        return super().destroy_node()

    def _publish(self, frame, stamp, boxes) -> None:
        h, w = self.intr.height, self.intr.width
        depth = Image()
        depth.header.stamp, depth.header.frame_id = stamp, self.frame_id
        depth.height, depth.width = h, w
        if self.encoding == '16UC1':
            depth.encoding, depth.step = '16UC1', 2 * w
            raw = frame.depth_16uc1()
        else:
            depth.encoding, depth.step = '32FC1', 4 * w
            raw = frame.depth_32fc1()
        depth.is_bigendian = int(sys.byteorder == 'big')
        depth.data = _bytes_array(raw)
        info = CameraInfo()
        info.header = depth.header
        info.width, info.height = w, h
        info.distortion_model = self.info.distortion_model
        info.d, info.k, info.r, info.p = (list(self.info.d), list(self.info.k),
                                          list(self.info.r), list(self.info.p))
        if frame.color is not None:
            color = Image()
            color.header = depth.header
            color.height, color.width, color.encoding, color.step = h, w, 'rgb8', 3 * w
            color.data = _bytes_array(frame.color)
            self.pub_color.publish(color)
        self.pub_depth.publish(depth)
        self.pub_info.publish(info)
        if self.pub_gt.get_subscription_count() > 0:   # for evaluation only
            gt = ObstacleArray()
            gt.header.stamp, gt.header.frame_id = stamp, 'map'
            min_px = self.get_parameter('ground_truth_min_px').value
            for i, b in enumerate(boxes):
                if frame.visible.get(b.id or str(i), 0) >= min_px:
                    o = Obstacle()
                    o.id, o.label, o.confidence = b.id or str(i), b.label, 1.0
                    o.center.x, o.center.y, o.center.z = b.center
                    o.size.x, o.size.y, o.size.z = b.size
                    gt.obstacles.append(o)
            self.pub_gt.publish(gt)
        self.frames += 1


def _bytes_array(a) -> array.array:
    """An image's bytes as the array.array('B') an Image's ``data`` takes, copied once
    (``tobytes()`` and then array.array would copy 0.9 MB twice per colour frame)."""
    out = array.array('B')
    out.frombytes(memoryview(np.ascontiguousarray(a)).cast('B'))
    return out


def main(args=None):
    argv = list(sys.argv if args is None else args)
    scenario = None
    if '--scenario' in argv:  # convenience flag besides -p scenario:=NAME
        i = argv.index('--scenario')
        if i + 1 >= len(argv):
            print('--scenario needs a name or a YAML path', file=sys.stderr)
            return 2
        scenario = argv[i + 1]
        del argv[i:i + 2]
    # Rendering on poses, the work is on the node's worker: one thread spins (rclpy's
    # EventsExecutor in a lockstep mission).
    return run_node(lambda: CameraNode(scenario=scenario), 'camera', args=argv,
                    threads=lambda node: 1 if node.render_on_pose else 2)


if __name__ == '__main__':
    sys.exit(main())
