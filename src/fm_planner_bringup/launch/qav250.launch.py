"""The real QAV250: Jetson Xavier NX companion, PX4 on TELEM2, OptiTrack, RealSense D435i.

    ros2 launch fm_planner_bringup qav250.launch.py
    # plus, started separately: realsense2_camera (align_depth.enable:=true) and an
    # OptiTrack bridge (e.g. mocap4r2 / vrpn) publishing the body pose on mocap/pose.

Conservative limits and an 8 x 10 x 5 m room geofence live in fm_planner_exec's
config/qav250.yaml; the planner's workspace in fm_planner_bringup's config/qav250.yaml.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch_ros.actions import Node


def _cfg(pkg, name):
    return os.path.join(get_package_share_directory(pkg), 'config', name)


def generate_launch_description():
    room = _cfg('fm_planner_bringup', 'qav250.yaml')
    return LaunchDescription([
        Node(package='fm_planner_exec', executable='executor', name='executor',
             parameters=[_cfg('fm_planner_exec', 'qav250.yaml')], output='screen'),
        Node(package='fm_planner_vision', executable='obstacle_detector',
             name='obstacle_detector',
             parameters=[_cfg('fm_planner_vision', 'detector.yaml'), room], output='screen'),
        Node(package='fm_planner_server', executable='planner', name='planner',
             parameters=[_cfg('fm_planner_server', 'planner.yaml'), room], output='screen'),
        Node(package='fm_planner_bringup', executable='recorder', name='recorder',
             parameters=[_cfg('fm_planner_bringup', 'recorder.yaml')], output='screen'),
    ])
