# Written by the evaluator at the start and at the end of each fixed episode,
# so that a bag alone is enough to score an evaluation.
time stamp                  # sim time of the event
uint32 index                # the episode's index in the world's fixed episodes
string event                # "start" or "end" of an episode; "complete" once after the last episode's end (index:
                            # the count of episodes run), so that a bag cut short can be told from a whole one
string world
string policy               # checkpoint path
geometry_msgs/Pose2D start  # the episode's start pose (world frame)
float64 goal_x
float64 goal_y
string outcome              # at "end": goal | collision | timeout
string collision_with       # at "end" of a collision: the obstacle touched (model::link::collision)
bool collision_moving       # at "end" of a collision: it (or another touched at once) was a moving obstacle
uint32 steps                # at "end": control steps taken
float64 reward              # at "end": cumulative reward
string[] term_names         # at "end": the reward's terms ...
float64[] term_values       # ... and their sums over the episode
string own_reward_name      # at "end": the reward the policy was trained with (its run's reward and coefficients),
                            # empty for the baseline or a checkpoint without its run
float64 own_reward          # at "end": the cumulative reward under it (`reward` is the evaluator's ~reward, the
                            # same yardstick for every policy)
