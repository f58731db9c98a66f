<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fm_planner_ros</name>
  <version>0.1.0</version>
  <description>Shared ROS 2 plumbing of FM-Planner's nodes: run_node() (spin/shutdown), the declarative parameter-table helper, a background spinner for tools and tests, message conversions, and process helpers for tools and tests.</description>
  <maintainer email="dev@fm-planner.local">FM-Planner developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>fm_planner_msgs</exec_depend>
  <exec_depend>fm_planner_core</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
