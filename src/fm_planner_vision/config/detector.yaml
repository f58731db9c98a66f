# obstacle_detector defaults (the same values are the code defaults in detector_node.py).
obstacle_detector:
  ros__parameters:
    backend: depth              # 'depth' (no weights) or 'yolo_onnx'
    model_path: ""              # yolo_onnx: e.g. /models/yolov8n.onnx (see README)
    classes: ["__all__"]        # yolo_onnx: names or ids to keep, e.g. ["chair", "suitcase"]
    onnx_runtime: opencv        # or onnxruntime (pip install onnxruntime)
    imgsz: 640
    confidence_threshold: 0.25  # yolo_onnx detections below this are dropped
    iou_threshold: 0.45
    depth_unit_scale: 0.001     # 16UC1 millimetres (RealSense)
    min_range: 0.3              # [m]
    max_range: 8.0              # [m]
    floor_height: 0.10          # points below this map z are floor [m]
    max_height: 3.0             # [m]
    roi: [0.0]                  # [xmin, xmax, ymin, ymax, zmin, zmax] crop in map; [0.0] = none
    min_region_px: 300          # [px] at full resolution
    edge_rel: 0.04              # relative depth jump separating regions
    max_obstacle_size: 3.0      # wider regions are walls/structure [m]
    max_obstacle_height: 2.5    # [m]
    downsample: 2
    median_ksize: 5
    reject_side_regions: true   # drop regions touching the left/right image border (with an roi: only far ones)
    side_cut_max_range: 3.0     # [m] with an roi, nearer side-cut regions are reported as partial boxes
    noise_coeff: 0.005          # expected depth sigma = 0.002 + coeff * z^2 (D435i-like)
    sync_slop: 0.02             # [s]
    sync_queue_size: 10
    pose_topic: vehicle/pose
    pose_buffer_length: 2.0     # [s]
    pose_tolerance: 0.1         # [s]
    tracker_confirm_frames: 3   # k
    tracker_max_misses: 5       # m
    tracker_gate: 0.6           # [m]
    tracker_smoothing: 0.3
    camera_mount_xyz: [0.1, 0.0, 0.0]   # base_link (FLU) [m]
    camera_mount_rpy: [0.0, 0.0, 0.0]   # [rad], pitch > 0 looks down
    map_frame: map
