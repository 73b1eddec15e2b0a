# Wheel speeds chosen by the controller for one robot step (MODEL.md §4).
std_msgs/Header header
uint64 step
float64 left
float64 right
string action
