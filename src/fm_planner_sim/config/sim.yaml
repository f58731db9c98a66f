# fm_planner_sim/vehicle defaults (the same values are built into vehicle.py).
# Every key is optional; command-line flags override this file. Units: m, s, Hz (sim time).

link:                       # MAVLink 2 over UDP, shaped like PX4 SITL's offboard link
  host: 127.0.0.1           # --host: where telemetry goes
  send_port: 14540          # --send-port: PX4 SITL sends to 14540 (offboard API)
  listen_port: 14580        # --listen-port: PX4 SITL listens on 14580
  bind_address: 0.0.0.0
  sysid: 1
  compid: 1
  statustext_to_gcs_only: true  # as PX4: STATUSTEXT only to peers that sent a GCS heartbeat

sim:
  scenario: s1              # --scenario: obstacles, start (x, y on the floor) and goal
  start: null               # --start X Y Z (map ENU); null = below the scenario start
  start_yaw_deg: 0.0        # NED heading at boot (0 = north = map +y)
  speed_factor: 1.0         # --speed-factor: sim time runs this many times wall time
  physics_rate_hz: 250.0    # >= 250
  estimator_bias_z: 0.0     # --estimator-bias-z: added to the reported NED z (SITL: ~-0.4)
  estimator_bias_z_range: null  # [lo, hi]: plus a bias drawn per boot from seed (SITL: [-0.58, 0.71])
  position_noise_std: 0.0   # estimator drift std [m] (first-order Gauss-Markov); 0 = perfect
  position_noise_tau: 2.0   # its time constant [s]
  seed: 0                   # --seed: drift RNG seed
  max_lag_s: 0.1            # when the CPU can't keep up, sim time slows instead of bursting
  lockstep: false           # --lockstep: wait for the executor's ticks and the planner (README)
  lockstep_timeout_s: 10.0  # wall time a silent executor is waited for before going on
  lockstep_planner_timeout_s: 120.0  # same for a planner that stays busy
  lockstep_state_with_time: false  # lockstep: position + attitude go with each tick's time
  lockstep_camera_rate_hz: 0.0     # lockstep: camera frames [Hz, sim] the detector is waited for (0: none)
  lockstep_camera_timeout_s: 5.0   # wall time a silent detector is waited for before going on

telemetry:                  # stream rates [Hz]; 0 disables (PX4 onboard link in comments)
  heartbeat: 1.0            # 1 Hz
  local_position_ned: 30.0  # 30 Hz (SITL measured 27.5), only with a valid estimate
  attitude: 50.0            # PX4: 100 Hz; halved to spare the CPU
  extended_sys_state: 5.0   # 5 Hz
  sys_status: 5.0           # 5 Hz
  position_target_local_ned: 10.0  # 10 Hz

px4:                        # commander / navigator (PX4 parameter names in comments)
  com_of_loss_t: 1.0        # COM_OF_LOSS_T: offboard stream timeout
  failsafe_action: rtl      # --failsafe land|rtl|hold (SITL without RC: rtl, no hold first)
  failsafe_delay: 0.2       # extra delay before the action (SITL: ~1.2 s after the last setpoint)
  failsafe_resume_offboard: true   # SITL (RTL, no RC) returns to OFFBOARD when the stream resumes
  failsafe_resume_delay: 0.25
  arm_delay: 0.5            # ACK -> armed; the 1 Hz heartbeat adds 0..1 s (SITL: ~1 s)
  spoolup_time: 1.0         # COM_SPOOLUP_TIME
  disarm_preflight: 10.0    # COM_DISARM_PRFLT
  disarm_land: 2.0          # COM_DISARM_LAND
  takeoff_detect_time: 0.3
  land_detect_time: 1.5
  land_speed: 0.7           # MPC_LAND_SPEED
  takeoff_alt: 1.5          # MIS_TAKEOFF_ALT (NAV_TAKEOFF without an altitude)
  rtl_return_alt: 1.5       # RTL_RETURN_ALT (kept inside the 3 m workspace)
  estimator_init_time: 1.5  # boot -> LOCAL_POSITION_NED valid
  position_source: internal # internal | vision (needs VISION_POSITION_ESTIMATE, like the QAV250)
  vision_timeout: 0.5
  rc_available: false       # manual modes (POSCTL, ...) are refused without RC, as in PX4
  double_set_mode_ack: true # SITL acks DO_SET_MODE twice
  offboard_needs_signal: false  # PX4 main switches to OFFBOARD with no stream (ARM is refused)
  deny_offboard: false      # fault injection: refuse every switch to OFFBOARD
  deny_arming: false        # fault injection: refuse every arm command

dynamics:                   # QAV250-like multicopter position control
  xy_vel_max: 3.0           # MPC_XY_VEL_MAX
  z_vel_max_up: 1.5         # MPC_Z_VEL_MAX_UP
  z_vel_max_dn: 1.0         # MPC_Z_VEL_MAX_DN
  acc_hor_max: 3.0          # MPC_ACC_HOR_MAX
  acc_up_max: 3.0           # MPC_ACC_UP_MAX
  acc_down_max: 3.0         # MPC_ACC_DOWN_MAX
  jerk_max: 8.0             # MPC_JERK_MAX
  xy_p: 0.95                # MPC_XY_P
  z_p: 1.0                  # MPC_Z_P
  xy_vel_p: 1.8             # MPC_XY_VEL_P_ACC
  z_vel_p: 4.0              # MPC_Z_VEL_P_ACC
  tilt_max_deg: 45.0        # MPC_TILTMAX_AIR
  thrust_to_weight: 2.0
  idle_thrust: 0.1
  yaw_p: 2.8                # MC_YAW_P
  yaw_rate_max_deg: 60.0    # MPC_YAWRAUTO_MAX

ground_truth:               # judging the flight (sim/report)
  vehicle_radius: 0.2       # QAV250 incl. propellers
  arrival_tolerance: 0.3    # --arrival-tolerance
  arrival_mode: xy          # xy (horizontal distance to the goal) | xyz
  bounds_are_walls: true    # leaving the scenario bounds counts as a collision
  bounds_tolerance: 0.1
  timeout: 0.0              # RESULT_TIMEOUT when not arrived this long after take-off; 0 = off

ros:                        # only without --no-ros
  node_name: sim_vehicle
  frame_id: map
  pose_rate_hz: 50.0        # sim/pose (best effort)
  report_rate_hz: 2.0       # sim/report (latched), also sent at once on a change
  clock_rate_hz: 250.0      # /clock with --clock
  coarse_clock_rate_hz: 0.0 # also /clock_coarse at this rate [Hz] (0: off); see vehicle.py
  clock: false              # --clock
  obstacles_rate_hz: 1.0    # sim/obstacles (latched) is sent again at this rate (volatile readers)
