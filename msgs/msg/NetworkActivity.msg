# What the network did during one robot step (the data of the paper's Figure 10).
std_msgs/Header header
uint64 step
uint32[2] output_spikes
float64 mean_weight
uint32 weight_changes
uint32 lrs_synapses
