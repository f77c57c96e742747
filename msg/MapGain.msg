# What one scan added to the SLAM grid: G_t of thesis eq. 14, for exactly that scan.
time stamp                # the scan's stamp: match it with the simulator step that produced it
int64 gain                # change of known (occupied + free) cells caused by this scan
int64 known
int64 occupied
int64 free
geometry_msgs/Pose2D pose # map -> base_link, estimated
bool matched              # the scan matcher's correction was accepted
uint32 invalid_readings   # NaN, -inf or out-of-range readings dropped from this scan
float32 update_ms         # grid and matcher time for this scan
