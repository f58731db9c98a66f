# PX4 SITL (built-in SIH quadrotor, headless) beside the FM-Planner stack, host networking:
# PX4's offboard MAVLink link sends to UDP 14540, where the executor listens.
#   docker compose -f docker/compose.yaml up
services:
  px4:
    image: px4io/px4-sitl:v1.15.4
    network_mode: host
    environment:
      PX4_SIM_MODEL: sihsim_quadx
      HEADLESS: "1"
    tty: true

  fm-planner:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    network_mode: host
    depends_on: [px4]
    command: ["ros2", "launch", "fm_planner_bringup", "px4_sitl.launch.py"]
