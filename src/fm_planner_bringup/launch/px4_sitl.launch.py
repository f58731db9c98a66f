"""FM-Planner on a real PX4 SITL: the same graph as `mission --autopilot px4-sitl`.

    ros2 launch fm_planner_bringup px4_sitl.launch.py scenario:=s2 instance:=0

`fm_planner_sim px4_vehicle` starts PX4 SITL (from $FMP_PX4_SITL, instance N: UDP
14540+N, system id N+1) at the scenario start and publishes its ground truth
(`sim/pose`, `sim/report`) and an emulated OptiTrack stream (`mocap/pose`) that the
executor forwards to PX4. The executor's `local_origin_enu` is the scenario start (PX4's
local origin in the map). With `camera:=true` (default) the synthetic camera renders the
scenario from the true pose and the detector places what it sees with the mocap pose;
without it, publish `obstacles` yourself. Then send a goal on `goal_pose`.

The mission runner (`make demo AUTOPILOT=px4`) starts the same processes without
`ros2 launch` (not installable from PyPI) and is what the tests run.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def _cfg(pkg, name):
    return os.path.join(get_package_share_directory(pkg), 'config', name)


def _nodes(context):
    from fm_planner_core.scenarios import load_scenario
    scenario = LaunchConfiguration('scenario').perform(context)
    instance = int(LaunchConfiguration('instance').perform(context))
    sc = load_scenario(scenario)
    b = sc.bounds
    start = [float(sc.start[0]), float(sc.start[1]), 0.0]
    camera = IfCondition(LaunchConfiguration('camera'))
    return [
        Node(package='fm_planner_sim', executable='px4_vehicle', name='sim_vehicle',
             arguments=['--scenario', scenario, '--instance', str(instance)],
             output='screen'),
        Node(package='fm_planner_exec', executable='executor', name='executor',
             parameters=[_cfg('fm_planner_exec', 'px4_sitl.yaml'), {
                 'connection': f'udpin:127.0.0.1:{14540 + instance}',
                 'target_system': instance + 1,
                 'local_origin_enu': start,
                 'geofence.x': [b.xmin - 0.5, b.xmax + 0.5],
                 'geofence.y': [b.ymin - 0.5, b.ymax + 0.5]}], output='screen'),
        Node(package='fm_planner_server', executable='planner', name='planner',
             parameters=[_cfg('fm_planner_server', 'planner.yaml'),
                         _cfg('fm_planner_bringup', 'px4_sitl.yaml'),
                         {'bounds.x': [b.xmin, b.xmax], 'bounds.y': [b.ymin, b.ymax]}],
             output='screen'),
        Node(package='fm_planner_sim', executable='camera', name='camera',
             parameters=[_cfg('fm_planner_bringup', 'px4_sitl.yaml'),
                         {'scenario': scenario, 'pose_topic': 'sim/pose'}],
             condition=camera, output='screen'),
        Node(package='fm_planner_vision', executable='obstacle_detector',
             name='obstacle_detector',
             parameters=[_cfg('fm_planner_vision', 'detector.yaml'),
                         {'pose_topic': 'mocap/pose',
                          'roi': [b.xmin - 0.5, b.xmax + 0.5, b.ymin - 0.5, b.ymax + 0.5,
                                  b.zmin, b.zmax]}],
             condition=camera, output='screen'),
        Node(package='fm_planner_bringup', executable='recorder', name='recorder',
             parameters=[_cfg('fm_planner_bringup', 'recorder.yaml')], output='screen'),
    ]


def generate_launch_description():
    return LaunchDescription([
        DeclareLaunchArgument('camera', default_value='true',
                              description='run the synthetic camera + detector'),
        DeclareLaunchArgument('scenario', default_value='s2',
                              description='scenario: start, goal and the true boxes'),
        DeclareLaunchArgument('instance', default_value='0',
                              description='PX4 SITL instance 0..9'),
        OpaqueFunction(function=_nodes),
    ])
