# One robot step's sensor readings, scaled to [0, 1] exactly as fed to the network
# (MODEL.md §1 input order: light0, light2, light5, ir0, ir2, ir5), in one message so a
# lock-step controller never mixes readings of different steps.
std_msgs/Header header
uint64 step
uint32 trial_id
uint8 phase
float64[3] light
float64[3] ir
bool bump_left
bool bump_right
