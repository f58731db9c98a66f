# Executor against PX4 SITL (make px4_sitl gz_x500 / sihsim_quadx, or
# ../shared/px4-sitl/run-sih.sh -i N): PX4 sends its onboard/offboard link to UDP
# 14540+N and listens on 14580+N; its system id is N+1. With emulated motion capture
# (fm_planner_sim px4_vehicle --estimator mocap, the default) the executor forwards
# mocap/pose to PX4 as VISION_POSITION_ESTIMATE, as on the QAV250 with OptiTrack.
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
    mocap_forward_rate_hz: 50.0
    # PX4's own TIMESYNC rate (answered always). Asking it for 50 Hz gave ~185 answers/s and,
    # with the executor at normal priority (the tests), setpoints fell to 7.7 Hz: PX4 then
    # trusts the capture-time stamps only ~50 s after boot (500 answers).
    timesync_rate_hz: 0.0
    # Answering PX4's TIMESYNC (so it fuses mocap at its capture time) is off until its
    # effect on PX4 SITL is measured on its own (docs/benchmarks/px4_sitl_load).
    timesync: false
    # Vertical motion on PX4 SIH drifts sideways (0.5-0.7 m at a step to 1.5 m, measured):
    # climb on a ramp, and descend under offboard control over the landing point down to
    # the ground (NAV_LAND once PX4 detects the touchdown: it disarms).
    climb_speed: 0.5               # [m/s]
    takeoff_xy_tolerance: 0.3      # [m]
    land_descent_speed: 0.4        # [m/s]
    land_handover_height: 0.3      # [m] (unused with land_mode touchdown)
    land_mode: touchdown           # AUTO.LAND drifted 0.4-0.7 m even from 0.3 m: land ourselves
    # PX4 SIH tracks a moving setpoint with ~1 s lag and wanders 0.2-0.45 m in a hold
    # (docs/benchmarks/px4_sitl.md): the follower's corner speeds and the safety
    # monitor's stopping distance use the lag, and it stops further before unseen space.
    response_time: 1.0             # [s]
    known_margin: 0.5              # [m]
    stop_margin: 0.5               # [m] a braking hold overshoots its point by ~0.45 m on PX4
    state_rate_hz: 10.0
    perception: camera             # README "Safety": the D435i bounds the speed by what it saw
    body_radius: 0.2               # [m] QAV250; the geofence is shrunk by it
