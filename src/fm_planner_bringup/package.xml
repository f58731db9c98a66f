<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fm_planner_bringup</name>
  <version>0.1.0</version>
  <description>FM-Planner bringup: rosbag2-compatible MCAP recorder (raw CDR, offered QoS, crash-safe chunks), replayer (recorded QoS, rate, /clock, remaps), recover tool for killed recordings, and the recorder throughput benchmark.</description>
  <maintainer email="dev@fm-planner.local">FM-Planner developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>fm_planner_msgs</exec_depend>
  <exec_depend>fm_planner_core</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>fm_planner_llm</exec_depend>
  <exec_depend>fm_planner_server</exec_depend>
  <exec_depend>fm_planner_ros</exec_depend>
  <exec_depend>fm_planner_exec</exec_depend>
  <exec_depend>fm_planner_vision</exec_depend>
  <exec_depend>fm_planner_sim</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- launch files (real ROS installs) -->
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <!-- pip: mcap, mcap-ros2-support, zstandard (requirements.txt) -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
