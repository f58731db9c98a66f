# Ground-truth judgement of a flight, published by the simulator (fm_planner_sim/vehicle).

uint8 RESULT_IN_PROGRESS = 0
uint8 RESULT_ARRIVED = 1      # reached the goal within tolerance, no collision so far
uint8 RESULT_COLLISION = 2    # vehicle body touched an obstacle (or left the workspace)
uint8 RESULT_TIMEOUT = 3

std_msgs/Header header
uint8 result
string detail
# Time since takeoff [s].
float32 elapsed
# Flown path length so far [m].
float32 path_length
# Smallest distance between vehicle body and any obstacle so far [m].
float32 min_clearance
# Id of the obstacle involved in a collision (empty otherwise).
string obstacle_id
