# State of the offboard executor (fm_planner_exec/executor).

uint8 STATE_IDLE = 0          # no link yet or waiting for a path
uint8 STATE_CONNECTING = 1    # waiting for heartbeat / position estimate
uint8 STATE_PRE_STREAM = 2    # streaming hold setpoints before OFFBOARD
uint8 STATE_ARMING = 3        # switching to OFFBOARD and arming
uint8 STATE_TAKEOFF = 4       # climbing to the takeoff altitude
uint8 STATE_FOLLOWING = 5     # following the planned path
uint8 STATE_HOLDING = 6       # holding position (goal reached with land disabled, safety stop, no safe path; see hold_reason)
uint8 STATE_LANDING = 7       # NAV_LAND sent, waiting for landed + disarmed
uint8 STATE_LANDED = 8        # mission finished on the ground
uint8 STATE_ABORTED = 9       # pilot or failsafe took over; executor stopped commanding
uint8 STATE_LINK_LOST = 10    # no heartbeat from the vehicle within the link timeout
uint8 STATE_ERROR = 11        # a step was refused; see detail

std_msgs/Header header
uint8 state
# Human-readable state name and, on errors, the reason.
string state_name
string detail
bool armed
# PX4 flight mode name, e.g. "OFFBOARD", "AUTO.LAND", "AUTO.RTL".
string flight_mode
# Index of the path pose the follower is currently heading for (-1 without a path).
int32 waypoint_index
# Remaining distance along the path to the goal [m] (NaN without a path).
float32 distance_to_goal
bool link_ok
# Safety monitor (fm_planner_exec/safety_monitor.py): while FOLLOWING, the highest speed
# from which the vehicle can still stop where it must (before an obstacle that
# invalidates the path, before space the camera has not seen, or now when perception is
# stale) [m/s]; capped at max_speed; NaN when not following.
float32 speed_bound
# Why the vehicle holds without a safe path ("safety stop: ...", "no safe path ...");
# empty otherwise. Kept through the landing that a too-long hold ends in.
string hold_reason
# The hold lasted longer than max_hold_time: the vehicle lands and the mission is over
# (hold_reason says why).
bool gave_up
