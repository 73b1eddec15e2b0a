# Progress of the running trial (MODEL.md §6, §7); task is "phototaxis" or "tmaze".
std_msgs/Header header
uint32 trial_id
string task
uint8 phase
uint64 step
float64 fitness
bool reached_r1
bool reached_r2
bool reached_goal
bool done
