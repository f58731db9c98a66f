# Executor against the embedded simulator (fm_planner_sim/vehicle, default ports).
# ros2 run fm_planner_exec executor --ros-args --params-file config/sim.yaml
/**:
  ros__parameters:
    connection: "udpin:127.0.0.1:14540"   # the sim sends to 14540, listens on 14580
    baud: 921600
    target_system: 1
    target_component: 1
    source_system: 1
    source_component: 191
    frame_id: map
    setpoint_rate_hz: 20.0         # any rate 2-250 Hz flies the same trajectory
    takeoff_altitude: 0.0          # 0 = the path's first z (0.5 m in the paper scenarios)
    cruise_speed: 1.0              # [m/s]
    lookahead: 1.0                 # [m] most the setpoint leads the vehicle along the path
    max_accel: 0.7                 # [m/s^2]
    goal_tolerance: 0.3            # [m]
    velocity_feedforward: true
    yaw_mode: path
    land_at_goal: true
    auto_start: true
    link_timeout: 2.5           # [s] heartbeat age before LINK_LOST
    pre_stream_time: 1.0           # [s] PX4 wants the stream before OFFBOARD
    geofence.x: [-3.5, 3.5]        # paper workspace x in [-3, 3] plus 0.5 m
    geofence.y: [-8.5, 8.5]        # y in [-8, 8] plus 0.5 m
    geofence.z: [0.0, 3.0]
    max_speed: 2.0                 # [m/s]
    local_origin_enu: [0.0, 0.0, 0.0]   # the sim's local NED origin is the map origin
    mocap_forward_rate_hz: 30.0
    state_rate_hz: 10.0
    # Safety (README "Safety"): values must match the planner's clearance settings.
    perception: camera             # obstacles from the detector; known_map: given obstacles
    clearance: 0.7                 # [m] surface to centre, incl. the body radius
    clearance_mode: surface
    replan_tolerance: 0.1          # [m] hysteresis: jitter of a few cm does not brake
    body_radius: 0.2               # [m] QAV250; the geofence is shrunk by it
    stop_margin: 0.15              # [m] a safety stop holds this far before the violation
    known_free_horizon: 5.0        # [s] camera views older than this are forgotten
    known_margin: 0.3              # [m] can always stop this far before unseen space
    perception_timeout: 2.0        # [s] no obstacles for this long: slow to a stop
    max_hold_time: 60.0            # [s] no safe path for this long: land (mission over)
    max_path_age: 5.0              # [s] older paths (e.g. a latched leftover) are ignored
