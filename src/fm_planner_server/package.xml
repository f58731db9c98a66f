<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fm_planner_server</name>
  <version>0.1.0</version>
  <description>The planner server (nav2-style): serves plan_path and replans goal_pose goals with any installed planner plugin (entry-point group fm_planner.planners: the classical planners of fm_planner_core, the LLM backends of fm_planner_llm, third-party ones).</description>
  <maintainer email="dev@fm-planner.local">FM-Planner developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>fm_planner_msgs</exec_depend>
  <exec_depend>fm_planner_core</exec_depend>
  <exec_depend>fm_planner_ros</exec_depend>
  <!-- the LLM backends (plugins); the server runs without them -->
  <exec_depend>fm_planner_llm</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
