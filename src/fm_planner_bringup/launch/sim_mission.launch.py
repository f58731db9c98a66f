"""The simulated mission graph (what `make demo` / `ros2 run fm_planner_bringup mission` runs).

    ros2 launch fm_planner_bringup sim_mission.launch.py scenario:=s2 planner:=llm_local

Declares nodes, arguments and params files only. The goal is sent on `goal_pose`
(RViz "2D Goal Pose", or `ros2 run fm_planner_bringup mission` which also judges the run).
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def _cfg(pkg, name):
    return os.path.join(get_package_share_directory(pkg), 'config', name)


def generate_launch_description():
    mission = _cfg('fm_planner_bringup', 'sim_mission.yaml')
    scenario = LaunchConfiguration('scenario')
    return LaunchDescription([
        DeclareLaunchArgument('scenario', default_value='s2',
                              description='scenario name or YAML path'),
        DeclareLaunchArgument('planner', default_value='llm_local',
                              description='planner backend id'),
        DeclareLaunchArgument('setpoint_rate', default_value='20.0',
                              description='executor setpoint rate [Hz]'),
        Node(package='fm_planner_sim', executable='vehicle', name='sim_vehicle',
             arguments=['--scenario', scenario, '--send-port', '14540',
                        '--listen-port', '14580'], output='screen'),
        Node(package='fm_planner_sim', executable='camera', name='camera',
             parameters=[mission], output='screen'),
        Node(package='fm_planner_vision', executable='obstacle_detector',
             name='obstacle_detector',
             parameters=[_cfg('fm_planner_vision', 'detector.yaml'), mission],
             output='screen'),
        Node(package='fm_planner_server', executable='planner', name='planner',
             parameters=[_cfg('fm_planner_server', 'planner.yaml'), mission,
                         {'default_planner': LaunchConfiguration('planner')}],
             output='screen'),
        Node(package='fm_planner_exec', executable='executor', name='executor',
             parameters=[_cfg('fm_planner_exec', 'sim.yaml'), mission,
                         {'connection': 'udpin:0.0.0.0:14540',
                          'setpoint_rate_hz': LaunchConfiguration('setpoint_rate')}],
             output='screen'),
        Node(package='fm_planner_bringup', executable='recorder', name='recorder',
             parameters=[_cfg('fm_planner_bringup', 'recorder.yaml')], output='screen'),
    ])
