# Executor against PX4 SITL (make px4_sitl gz_x500 / sihsim_quadx): PX4 sends its
# onboard/offboard link to UDP 14540 and listens on 14580.
/**:
  ros__parameters:
    connection: "udpin:0.0.0.0:14540"
    target_system: 1
    target_component: 1
    source_system: 1
    source_component: 191
    frame_id: map
    setpoint_rate_hz: 20.0
    takeoff_altitude: 0.0
    cruise_speed: 1.0
    lookahead: 1.0
    max_accel: 0.7
    goal_tolerance: 0.5            # SITL's estimate drifts ~0.4 m in z: judge with >= 0.5 m
    velocity_feedforward: true
    yaw_mode: path
    land_at_goal: true
    auto_start: true
    link_timeout: 2.5           # [s] heartbeat age before LINK_LOST
    pre_stream_time: 1.0
    geofence.x: [-3.5, 3.5]
    geofence.y: [-8.5, 8.5]
    geofence.z: [0.0, 3.0]
    max_speed: 2.0
    local_origin_enu: [0.0, 0.0, 0.0]   # map origin = PX4 home (where SITL boots)
    mocap_forward_rate_hz: 30.0
    state_rate_hz: 10.0
    perception: camera             # README "Safety": the D435i bounds the speed by what it saw
    body_radius: 0.2               # [m] QAV250; the geofence is shrunk by it
