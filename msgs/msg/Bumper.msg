# Bump sensors of the robot's left and right front (true while touching a wall).
std_msgs/Header header
bool left
bool right
