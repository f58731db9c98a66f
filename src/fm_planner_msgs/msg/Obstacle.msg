# One obstacle, modelled as an axis-aligned box in the header's frame (map, ENU).

# Stable identifier (tracker id or scenario index); empty if unknown.
string id
# Class label, e.g. "box", "chair" (YOLO class name) or "unknown".
string label
# Detection confidence in [0, 1]; 1.0 for ground truth / scenario obstacles.
float32 confidence
# Box centre [m].
geometry_msgs/Point center
# Full box extent along x, y, z [m] (not half sizes).
geometry_msgs/Vector3 size
