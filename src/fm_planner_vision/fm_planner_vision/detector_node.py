"""ROS 2 node ``obstacle_detector``: RGB-D frames -> fm_planner_msgs/ObstacleArray.

Subscribes (sensor QoS, best effort; RealSense driver names, relative):
  camera/aligned_depth_to_color/image_raw (16UC1 with ``depth_unit_scale`` m per unit,
  or 32FC1 m), camera/color/camera_info, camera/color/image_raw (rgb8/bgr8; only for a
  backend that reads colour: ``yolo_onnx``, not ``depth``), and the vehicle pose
  (``pose_topic``, geometry_msgs/PoseStamped, map ENU).
Publishes (reliable): ``obstacles`` (fm_planner_msgs/ObstacleArray, map frame, stamped
with the image stamp) and ``obstacles/markers`` (visualization_msgs/MarkerArray), and
after every frame it has handled, used or dropped, ``obstacles/frame_done``
(std_msgs/Header: the frame's stamp; ``frame_id`` the map frame when ``obstacles`` went
out for it, empty when it was dropped): the lockstep simulator holds its clock on it. No
stamp is handled twice: the synchroniser drops images as old as a set it emitted (a
lockstep camera renders a frame again when its images were lost on the way); depth of
the stamp last acked is acked again, unchanged (the first ack can go out before the
publisher has matched the simulator's subscription, and would otherwise be lost).

Depth, camera info and (for a backend that reads it) colour are matched by stamp
(:mod:`.sync`); the vehicle pose at the image stamp is interpolated from a short buffer.
All logic lives in the pure modules; this file only adapts messages.
"""

from __future__ import annotations

import time

import numpy as np
from fm_planner_core.params import ParamSpec
from fm_planner_msgs.msg import Obstacle, ObstacleArray
from fm_planner_ros.conversions import stamp_s
from fm_planner_ros.node import FmpNode, run_node
from fm_planner_ros.params import NodeParameters
from geometry_msgs.msg import PoseStamped
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy,
                       qos_profile_sensor_data)
from sensor_msgs.msg import CameraInfo, Image
from std_msgs.msg import Header
from visualization_msgs.msg import Marker, MarkerArray

from fm_planner_core.geometry import Bounds

from .depth_detector import DepthConfig
from .pipeline import Pipeline, make_backend
from .projection import (CameraModel, FrameError, Mount, PoseBuffer, PoseLookupError,
                         depth_to_meters)
from .sync import ApproximateSync
from .tracking import TrackerConfig

_THROTTLE = 5.0  # [s] between repeats of one warning


#: The detector's parameters.
PARAMS = (
    ParamSpec('backend', 'depth', "detector backend: 'depth' (no weights) or 'yolo_onnx'",
              choices=('depth', 'yolo_onnx'), read_only=True),
    ParamSpec('model_path', '', 'YOLOv8/YOLO11 .onnx file (backend yolo_onnx)', read_only=True),
    ParamSpec('classes', ['__all__'], "class names or ids to keep (yolo_onnx); ['__all__'] = all",
              read_only=True),
    ParamSpec('onnx_runtime', 'opencv', "'opencv' (OpenCV DNN) or 'onnxruntime'",
              choices=('opencv', 'onnxruntime'), read_only=True),
    ParamSpec('imgsz', 640, 'network input size [px] (yolo_onnx)', 32, 2048, read_only=True),
    ParamSpec('confidence_threshold', 0.25, 'least detection confidence kept [0-1]', 0, 1),
    ParamSpec('iou_threshold', 0.45, 'NMS IoU threshold (yolo_onnx) [0-1]', 0, 1),
    ParamSpec('depth_unit_scale', 0.001, 'metres per unit of integer depth (16UC1: 0.001)',
              1e-6, 1.0),
    ParamSpec('min_range', 0.3, 'nearest depth used [m]', 0.0, 20.0),
    ParamSpec('max_range', 8.0, 'farthest depth used [m]', 0.1, 50.0),
    ParamSpec('floor_height', 0.10, 'points below this map z are floor [m]', -1.0, 2.0),
    ParamSpec('max_height', 3.0, 'points above this map z are ignored [m]', 0.1, 50.0),
    ParamSpec('roi', [0.0], 'map crop [xmin, xmax, ymin, ymax, zmin, zmax] [m]; [0.0] = none'),
    ParamSpec('min_region_px', 300, 'smallest obstacle region at full resolution [px]',
              1, 1000000),
    ParamSpec('edge_rel', 0.04, 'relative depth jump that separates regions', 0.001, 1.0),
    ParamSpec('max_obstacle_size', 3.0, 'wider regions are structure (walls) [m]', 0.1, 50.0),
    ParamSpec('max_obstacle_height', 2.5, 'taller regions are structure [m]', 0.1, 50.0),
    ParamSpec('downsample', 2, 'process every n-th pixel (1, 2 or 4)', 1, 4),
    ParamSpec('median_ksize', 5, 'depth median filter size (0, 3 or 5)', 0, 5),
    ParamSpec('reject_side_regions',
              True, 'drop regions touching the left/right image border (wall '
              'patches beside near obstacles); with an roi only those '
              'farther than side_cut_max_range'),
    ParamSpec('side_cut_max_range',
              3.0, 'with an roi, regions cut by a side border are reported as '
              'partial boxes up to this range [m]', 0.0, 20.0),
    ParamSpec('noise_coeff', 0.005, 'expected depth noise sigma = 0.002 + coeff * z^2 [1/m]',
              0.0, 1.0),
    ParamSpec('sync_slop', 0.02, 'largest stamp difference of depth, info (and colour) [s]',
              0.0, 1.0),
    ParamSpec('sync_queue_size', 10, 'messages kept per synchronised stream',
              1, 100, read_only=True),
    ParamSpec('pose_topic', 'vehicle/pose', 'vehicle pose (PoseStamped, map ENU)', read_only=True),
    ParamSpec('pose_buffer_length', 2.0, 'pose history kept [s]', 0.1, 60.0),
    ParamSpec('pose_tolerance', 0.1, 'how far an image stamp may lie outside the pose history [s]',
              0.0, 5.0),
    ParamSpec('tracker_confirm_frames', 3, 'frames an obstacle must be seen before it is '
              'published (k)', 1, 100),
    ParamSpec('tracker_max_misses', 5, 'expected-but-unseen frames before it is dropped (m)',
              1, 1000),
    ParamSpec('tracker_gate', 0.6, 'association gate on the horizontal centre distance [m]',
              0.01, 10.0),
    ParamSpec('tracker_smoothing', 0.3, 'weight of a new observation (1 = no smoothing)',
              0.01, 1.0),
    ParamSpec('camera_mount_xyz', [0.1, 0.0, 0.0], 'camera in base_link (FLU) [m]',
              length=3, read_only=True),
    ParamSpec('camera_mount_rpy', [0.0, 0.0, 0.0], 'camera roll, pitch (>0 down), yaw [rad]',
              length=3, read_only=True),
    ParamSpec('map_frame', 'map', 'frame of the published obstacles', read_only=True),
    ParamSpec('spin_threads', 2, 'threads spinning the node: 2 lets poses in while a frame is '
              'processed; 1 handles every message in arrival order (a lockstep mission: '
              "rclpy's multi-threaded executor was a third of this node's CPU there)",
              1, 2, read_only=True),
)


def image_to_array(msg: Image) -> np.ndarray:
    """sensor_msgs/Image -> numpy (HxW or HxWx3), honouring step and endianness."""
    enc = msg.encoding.lower()
    h, w, step = msg.height, msg.width, msg.step
    if enc in ('rgb8', 'bgr8'):
        ch, dt = 3, np.dtype(np.uint8)
    elif enc in ('16uc1', 'mono16'):
        ch, dt = 1, np.dtype('>u2' if msg.is_bigendian else '<u2')
    elif enc == '32fc1':
        ch, dt = 1, np.dtype('>f4' if msg.is_bigendian else '<f4')
    else:
        raise FrameError(f'unsupported image encoding {msg.encoding!r}')
    if h == 0 or w == 0 or step < w * ch * dt.itemsize or len(msg.data) < h * step:
        raise FrameError(f'{msg.encoding} image {w}x{h} step {step} holds {len(msg.data)} '
                         f'bytes: size mismatch')
    buf = np.frombuffer(msg.data, dtype=np.uint8, count=h * step).reshape(h, step)
    arr = buf[:, :w * ch * dt.itemsize].copy().view(dt)
    arr = arr.reshape(h, w, ch) if ch == 3 else arr.reshape(h, w)
    if enc == 'bgr8':
        arr = arr[:, :, ::-1]
    return arr.astype(dt.newbyteorder('='), copy=False)


class ObstacleDetectorNode(FmpNode):
    """Thin ROS adapter around :class:`~.pipeline.Pipeline`."""

    def __init__(self, **kwargs):
        super().__init__('obstacle_detector', **kwargs)
        self.params = NodeParameters(self, PARAMS, validator=self._validated,
                                     on_change=self._on_params)
        p = self.params.values
        mount = Mount(tuple(p['camera_mount_xyz']), tuple(p['camera_mount_rpy']))
        depth_cfg, trk_cfg = self._configs(p)
        classes = [c for c in p['classes'] if c != '__all__']
        backend = make_backend(p['backend'], depth_cfg, p['model_path'], classes,
                               p['confidence_threshold'], p['iou_threshold'],
                               p['onnx_runtime'], p['imgsz'])
        self.pipeline = Pipeline(backend, depth_cfg, trk_cfg, mount,
                                 min_confidence=0.0 if p['backend'] == 'depth'
                                 else p['confidence_threshold'])
        self.poses = PoseBuffer(p['pose_buffer_length'], p['pose_tolerance'])
        self.unit_scale = p['depth_unit_scale']
        self.frame_id = p['map_frame']
        self.spin_threads = int(p['spin_threads'])

        # The streams matched by stamp: depth and camera_info, and colour for a backend
        # that reads it (the depth backend does not: the camera then renders none).
        self.uses_color = bool(getattr(backend, 'uses_color', True))
        streams = ('depth', 'info', 'color') if self.uses_color else ('depth', 'info')
        self.sync = ApproximateSync(len(streams), p['sync_slop'], p['sync_queue_size'],
                                    self._on_frame)
        self._last = {k: 0.0 for k in streams}
        self._emitted_before = 0
        self._done: Header | None = None    # the last frame_done sent
        self.frames = 0
        images = MutuallyExclusiveCallbackGroup()
        other = MutuallyExclusiveCallbackGroup()
        sensor = QoSProfile(reliability=ReliabilityPolicy.BEST_EFFORT,
                            history=HistoryPolicy.KEEP_LAST, depth=2,
                            durability=DurabilityPolicy.VOLATILE)
        self.create_subscription(Image, 'camera/aligned_depth_to_color/image_raw',
                                 lambda m: self._on_msg(0, 'depth', m), sensor,
                                 callback_group=images)
        self.create_subscription(CameraInfo, 'camera/color/camera_info',
                                 lambda m: self._on_msg(1, 'info', m), sensor,
                                 callback_group=images)
        if self.uses_color:
            self.create_subscription(Image, 'camera/color/image_raw',
                                     lambda m: self._on_msg(2, 'color', m), sensor,
                                     callback_group=images)
        self.create_subscription(PoseStamped, p['pose_topic'], self._on_pose,
                                 qos_profile_sensor_data, callback_group=other)
        reliable = QoSProfile(reliability=ReliabilityPolicy.RELIABLE,
                              history=HistoryPolicy.KEEP_LAST, depth=10)
        self.pub = self.create_publisher(ObstacleArray, 'obstacles', reliable)
        self.pub_markers = self.create_publisher(MarkerArray, 'obstacles/markers', reliable)
        self.pub_done = self.create_publisher(Header, 'obstacles/frame_done', reliable)
        self.create_timer(1.0, self._watchdog, callback_group=other)
        self.get_logger().info(
            f"obstacle_detector: backend {p['backend']}, pose from '{p['pose_topic']}', "
            f"k={trk_cfg.confirm_frames} m={trk_cfg.max_misses}")

    # ------------------------------------------------------------ parameters
    @staticmethod
    def _configs(p: dict) -> tuple[DepthConfig, TrackerConfig]:
        roi = list(p['roi'])
        bounds = None
        if len(roi) == 6:
            bounds = Bounds(*[float(v) for v in roi])
        elif roi not in ([], [0.0]):
            raise ValueError(f'roi needs 6 values [xmin, xmax, ymin, ymax, zmin, zmax], '
                             f'got {roi}')
        depth = DepthConfig(
            min_range=p['min_range'], max_range=p['max_range'],
            floor_height=p['floor_height'], max_height=p['max_height'], roi=bounds,
            min_region_px=p['min_region_px'], edge_rel=p['edge_rel'],
            max_obstacle_size=p['max_obstacle_size'],
            max_obstacle_height=p['max_obstacle_height'], downsample=p['downsample'],
            median_ksize=p['median_ksize'], noise_coeff=p['noise_coeff'],
            reject_side_regions=p['reject_side_regions'],
            side_cut_max_range=p['side_cut_max_range'])
        trk = TrackerConfig(p['tracker_confirm_frames'], p['tracker_max_misses'],
                            p['tracker_gate'], p['tracker_smoothing'])
        return depth, trk

    @classmethod
    def _validated(cls, p: dict) -> dict:
        """``p`` (types, ranges, choices checked) when its values fit together."""
        if not p['pose_topic']:
            raise ValueError('pose_topic must not be empty')
        cls._configs(p)
        return p

    def _on_params(self, p: dict, changes: set) -> None:
        depth_cfg, trk_cfg = self._configs(p)
        self.pipeline.depth_config = depth_cfg
        if hasattr(self.pipeline.backend, 'config'):
            self.pipeline.backend.config = depth_cfg
        self.pipeline.tracker.config = trk_cfg
        self.unit_scale = p['depth_unit_scale']
        self.sync.slop = p['sync_slop']
        self.poses.length = p['pose_buffer_length']
        self.poses.tolerance = p['pose_tolerance']
        if 'confidence_threshold' in changes and p['backend'] != 'depth':
            self.pipeline.min_confidence = p['confidence_threshold']
            self.pipeline.backend.conf_threshold = p['confidence_threshold']
        if 'iou_threshold' in changes and p['backend'] != 'depth':
            self.pipeline.backend.iou_threshold = p['iou_threshold']

    # ------------------------------------------------------------ inputs
    def _on_pose(self, msg: PoseStamped) -> None:
        p, q = msg.pose.position, msg.pose.orientation
        try:
            self.poses.add(stamp_s(msg.header.stamp), (p.x, p.y, p.z), (q.w, q.x, q.y, q.z))
        except ValueError as e:
            self.get_logger().warn(f'ignoring pose: {e}', throttle_duration_sec=_THROTTLE)

    def _on_msg(self, stream: int, key: str, msg) -> None:
        self._last[key] = time.monotonic()
        if key == 'depth' and self._done is not None and msg.header.stamp == self._done.stamp:
            self.pub_done.publish(self._done)   # handled already: the same answer again
            return
        try:
            self.sync.add(stream, stamp_s(msg.header.stamp), msg)
        except ValueError as e:
            self.get_logger().warn(f'{key}: {e}', throttle_duration_sec=_THROTTLE)

    def _watchdog(self) -> None:
        now = time.monotonic()
        fresh = {k: now - t < 2.0 for k, t in self._last.items()}
        images = fresh.get('color', False) or fresh['depth']
        if any(fresh.values()) and not all(fresh.values()):
            missing = ', '.join(k for k, ok in fresh.items() if not ok)
            self.get_logger().warn(f'no {missing} for 2 s while the other camera topics '
                                   f'arrive: no detections', throttle_duration_sec=_THROTTLE)
        all_in = all(fresh.values())
        if all_in and self.sync.emitted == self._emitted_before:
            what = 'colour, depth and camera_info' if self.uses_color else 'depth and camera_info'
            self.get_logger().warn(
                f'{what} arrive but their stamps never agree within '
                f'sync_slop = {self.sync.slop:.3f} s', throttle_duration_sec=_THROTTLE)
        self._emitted_before = self.sync.emitted
        if images and len(self.poses) == 0:
            self.get_logger().warn(f"images arrive but no vehicle pose on "
                                   f"'{self.get_parameter('pose_topic').value}'",
                                   throttle_duration_sec=_THROTTLE)

    # ------------------------------------------------------------ processing
    def _on_frame(self, depth: Image, info: CameraInfo, color: Image | None = None) -> None:
        done = Header()
        done.stamp = depth.header.stamp
        try:
            if self._handle_frame(depth, info, color):
                done.frame_id = self.frame_id
        finally:
            self._done = done
            self.pub_done.publish(done)

    def _handle_frame(self, depth: Image, info: CameraInfo, color: Image | None) -> bool:
        """One synchronised frame (``color`` None for a backend without colour); True when
        obstacles were published for it."""
        log = self.get_logger()
        t = stamp_s(depth.header.stamp)
        try:
            cam = CameraModel.from_k(info.width, info.height, list(info.k))
            d_raw = image_to_array(depth)
            rgb = None if color is None else image_to_array(color)
            if d_raw.ndim != 2:
                raise FrameError(f'depth encoding {depth.encoding} is not single-channel')
            if rgb is not None and rgb.ndim != 3:
                raise FrameError(f'colour encoding {color.encoding} is not rgb8/bgr8')
            if d_raw.shape != (cam.height, cam.width) or (rgb is not None
                                                          and rgb.shape[:2] != d_raw.shape):
                size = '' if rgb is None else f'colour {rgb.shape[1]}x{rgb.shape[0]}, '
                raise FrameError(f'size mismatch: {size}depth {d_raw.shape[1]}x'
                                 f'{d_raw.shape[0]}, camera_info {cam.width}x{cam.height}')
            depth_m = depth_to_meters(d_raw, depth.encoding, self.unit_scale)
        except FrameError as e:
            log.warn(f'frame dropped: {e}', throttle_duration_sec=_THROTTLE)
            return False
        try:
            pos, quat = self.poses.lookup(t)
        except PoseLookupError as e:
            log.warn(f'frame dropped, no pose for it: {e}', throttle_duration_sec=_THROTTLE)
            return False
        try:
            res = self.pipeline.process(depth_m, cam, pos, quat, rgb, t)
        except (FrameError, ValueError) as e:
            log.warn(f'frame dropped: {e}', throttle_duration_sec=_THROTTLE)
            return False
        if res.warning:
            log.warn(f'no detections from this frame: {res.warning}',
                     throttle_duration_sec=_THROTTLE)
        self.frames += 1
        self._publish(res.obstacles, depth.header.stamp)
        return True

    def _publish(self, boxes, stamp) -> None:
        arr = ObstacleArray()
        arr.header.stamp = stamp
        arr.header.frame_id = self.frame_id
        # Markers only for someone who looks (RViz, a recorder): three messages per box
        # each frame were a tenth of this node's CPU in a lockstep mission.
        markers = None
        if self.pub_markers.get_subscription_count() > 0:
            markers = MarkerArray()
            clear = Marker()
            clear.header = arr.header
            clear.action = Marker.DELETEALL
            markers.markers.append(clear)
        for i, b in enumerate(boxes):
            o = Obstacle()
            o.id, o.label, o.confidence = b.id, b.label, float(b.confidence)
            o.center.x, o.center.y, o.center.z = (float(v) for v in b.center)
            o.size.x, o.size.y, o.size.z = (float(v) for v in b.size)
            arr.obstacles.append(o)
            if markers is None:
                continue
            cube = Marker()
            cube.header = arr.header
            cube.ns, cube.id, cube.type, cube.action = 'obstacles', i, Marker.CUBE, Marker.ADD
            cube.pose.position = o.center
            cube.pose.orientation.w = 1.0
            cube.scale = o.size
            cube.color.r, cube.color.g, cube.color.b, cube.color.a = 0.9, 0.3, 0.1, 0.6
            text = Marker()
            text.header = arr.header
            text.ns, text.id = 'labels', i
            text.type, text.action = Marker.TEXT_VIEW_FACING, Marker.ADD
            text.pose.position.x, text.pose.position.y = o.center.x, o.center.y
            text.pose.position.z = o.center.z + 0.5 * o.size.z + 0.2
            text.pose.orientation.w = 1.0
            text.scale.z = 0.25
            text.color.r = text.color.g = text.color.b = text.color.a = 1.0
            text.text = f'{b.id} {b.label} {b.confidence:.2f}'
            markers.markers += [cube, text]
        self.pub.publish(arr)
        if markers is not None:
            self.pub_markers.publish(markers)


def main(args=None):
    # ValueError: bad parameters; RuntimeError: a model that won't load.
    return run_node(ObstacleDetectorNode, 'obstacle_detector', args=args,
                    threads=lambda node: node.spin_threads, fatal=(ValueError, RuntimeError))


if __name__ == '__main__':
    import sys
    sys.exit(main())
