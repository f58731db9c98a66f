# A set of obstacles observed or known at header.stamp, in header.frame_id (normally "map").
std_msgs/Header header
Obstacle[] obstacles
