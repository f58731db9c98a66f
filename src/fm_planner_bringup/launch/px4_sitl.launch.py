"""FM-Planner against real PX4 SITL (e.g. `make px4_sitl sihsim_quadx`, or docker/compose.yaml).

    ros2 launch fm_planner_bringup px4_sitl.launch.py camera:=true scenario:=s2

PX4 SITL's offboard link sends to UDP 14540: the executor listens there. With
`camera:=true` the synthetic camera renders the scenario's boxes from `vehicle/pose`
(PX4's estimate) so the vision node stays in the loop; without it, publish `obstacles`.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def _cfg(pkg, name):
    return os.path.join(get_package_share_directory(pkg), 'config', name)


def generate_launch_description():
    return LaunchDescription([
        DeclareLaunchArgument('camera', default_value='false',
                              description='run the synthetic camera + detector'),
        DeclareLaunchArgument('scenario', default_value='s2',
                              description='obstacles the synthetic camera renders'),
        Node(package='fm_planner_exec', executable='executor', name='executor',
             parameters=[_cfg('fm_planner_exec', 'px4_sitl.yaml')], output='screen'),
        Node(package='fm_planner_server', executable='planner', name='planner',
             parameters=[_cfg('fm_planner_server', 'planner.yaml'),
                         _cfg('fm_planner_bringup', 'px4_sitl.yaml')], output='screen'),
        Node(package='fm_planner_sim', executable='camera', name='camera',
             parameters=[_cfg('fm_planner_bringup', 'px4_sitl.yaml'),
                         {'scenario': LaunchConfiguration('scenario'),
                          'pose_topic': 'vehicle/pose'}],
             condition=IfCondition(LaunchConfiguration('camera')), output='screen'),
        Node(package='fm_planner_vision', executable='obstacle_detector',
             name='obstacle_detector',
             parameters=[_cfg('fm_planner_vision', 'detector.yaml')],
             condition=IfCondition(LaunchConfiguration('camera')), output='screen'),
        Node(package='fm_planner_bringup', executable='recorder', name='recorder',
             parameters=[_cfg('fm_planner_bringup', 'recorder.yaml')], output='screen'),
    ])
