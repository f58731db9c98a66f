<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fm_planner_exec</name>
  <version>0.1.0</version>
  <description>Offboard executor: pymavlink link to PX4 (SITL, QAV250 or the embedded simulator), the PX4 offboard state machine, a rate-independent path follower, safety checks, mocap forwarding, and the executor node.</description>
  <maintainer email="dev@fm-planner.local">FM-Planner developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>fm_planner_msgs</exec_depend>
  <exec_depend>fm_planner_core</exec_depend>
  <exec_depend>fm_planner_ros</exec_depend>
  <!-- run time: bench_rates and harness (also used by bringup.regression) start fm_planner_sim/vehicle -->
  <exec_depend>fm_planner_sim</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-pymavlink</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
