# Executor on the QAV250's Jetson, PX4 on TELEM2 (921600 baud), indoor flight on
# OptiTrack: mocap/pose (map ENU, e.g. from a VRPN/NatNet bridge) is forwarded as
# VISION_POSITION_ESTIMATE; PX4 needs EKF2_EV_CTRL=11 and EKF2_HGT_REF=3 (vision), and
# refuses to arm until the vision data flows.
/**:
  ros__parameters:
    connection: "/dev/ttyTHS0"
    baud: 921600
    target_system: 1
    target_component: 1
    source_system: 1
    source_component: 191
    frame_id: map
    setpoint_rate_hz: 20.0
    takeoff_altitude: 0.6          # the physical tasks T1-T3 fly at z = 0.6 m
    cruise_speed: 0.5              # [m/s] tame indoors
    lookahead: 0.6
    max_accel: 0.5
    goal_tolerance: 0.25
    velocity_feedforward: true
    yaw_mode: fixed                # keep the camera heading of takeoff
    land_at_goal: true
    auto_start: false              # a person calls executor/start after checking the path
    link_timeout: 2.0           # [s] heartbeat age before LINK_LOST
    pre_stream_time: 1.0
    geofence.x: [-2.8, 2.8]        # the flight arena, mocap frame = map
    geofence.y: [-0.5, 7.0]
    geofence.z: [0.0, 1.8]
    max_speed: 1.0
    local_origin_enu: [0.0, 0.0, 0.0]   # PX4's vision frame origin is the mocap origin
    mocap_forward_rate_hz: 50.0    # OptiTrack 120 Hz, downsampled
    state_rate_hz: 10.0
    perception: camera             # README "Safety": the D435i bounds the speed by what it saw
    body_radius: 0.2               # [m] QAV250; the geofence is shrunk by it
