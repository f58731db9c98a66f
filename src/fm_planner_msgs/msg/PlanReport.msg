# Who did what in one plan: published on plan_report with every planned_path (the first
# plan for a goal and each replan) and returned in PlanPath's response.

std_msgs/Header header
# What asked for the plan: "goal_pose", "replan" or "plan_path".
string trigger
# The backend asked for, and the one whose path was returned (the fallback's id when
# fallback_used).
string planner_requested
string planner_used
bool fallback_used
# Decoding of a language model's answer ("none" for planners that are not models):
# what the decoding mask knew (see fm_planner_llm's docs); "none" also when a server
# refused the grammar and the model answered unconstrained.
string decoding
# The backend's own answer (its waypoints, unrepaired) passed the shared collision
# checker as it was.
bool raw_valid
# The refiner moved or added points to make the answer valid.
bool repaired
# The refiner dropped points of a valid answer (shortcuts).
bool shortcut_applied
# Answers the backend produced for this query, and the index of the one chosen (-1: none).
uint32 candidates
int32 chosen
# The model (id, and sha256 of its weight files; empty for non-model planners).
string model_id
string model_sha256
# Wall-clock planning time [s].
float64 planning_time
# PlanPath error code (0 = a path was returned) and message.
uint16 error_code
string error_msg
# Lengths [m] of the backend's own answer (start and goal added) and of the returned path.
float64 raw_length
float64 path_length
