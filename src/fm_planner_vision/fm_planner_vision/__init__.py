"""FM-Planner vision encoder: RGB-D frames -> 3D box obstacles in the map.

Pure modules (no rclpy): :mod:`.projection`, :mod:`.depth_detector`, :mod:`.yolo_onnx`,
:mod:`.tracking`, :mod:`.sync`, :mod:`.pipeline`. The ROS adapter is
:mod:`.detector_node`.
"""
