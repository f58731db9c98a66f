<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fm_planner_vision</name>
  <version>0.1.0</version>
  <description>Vision encoder of FM-Planner: RGB-D frames (RealSense topics) to 3D box obstacles in the map. Weights-free depth segmentation backend, YOLOv8/YOLO11 ONNX backend, robust back-projection with the vehicle pose at the image stamp, multi-frame tracking, and the obstacle_detector node.</description>
  <maintainer email="dev@fm-planner.local">FM-Planner developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>fm_planner_msgs</exec_depend>
  <exec_depend>fm_planner_core</exec_depend>
  <exec_depend>fm_planner_ros</exec_depend>
  <!-- run time: bench_detector and eval_accuracy render frames with fm_planner_sim.camera -->
  <exec_depend>fm_planner_sim</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <!-- the synthetic camera feeds the tests, the benchmark and the evaluation -->
  <test_depend>python3-pytest</test_depend>
  <!-- only to export the test model (torch.onnx) -->
  <test_depend>python3-torch</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
