"""Evaluates a trained policy on a world's fixed episodes through the lockstep
simulator (the thesis code's test_velodyne_<algorithm>.py): deterministic
actions, one line per episode and the totals."""
import rospy

from drl_nav.agents import CheckpointError, load_agent
from drl_nav.common.paths import world_files
from drl_nav.common.rundir import RunDir
from drl_nav.rl.env import NavEnv
from drl_nav.rl.evaluation import evaluate
from drl_nav.rl.rewards import Reward, load_config
from drl_nav.ros import params
from drl_nav.ros.mapper_client import MapperClient
from drl_nav.ros.sim_client import SimClient


def main(algorithm=None):
    rospy.init_node("policy_test", disable_signals=True)
    policy = RunDir.resolve_policy(rospy.get_param("~policy", ""))
    try:
        agent = load_agent(policy)
    except CheckpointError as e:
        rospy.logfatal("%s", e)
        return 2
    if algorithm and agent.name.split("_")[0] != algorithm:  # sac_gru and sac_stack are SAC with memory
        rospy.logfatal("%s holds a %s policy, not %s", policy, agent.name, algorithm)
        return 2
    world = rospy.get_param("~world", "train")
    reward = Reward(rospy.get_param("~reward", "dense"), load_config())
    env = NavEnv(SimClient("/sim"), reward, MapperClient("/mapper") if reward.needs_gain else None,
                 max_steps=params.whole("max_steps", rospy.get_param("~max_steps", 500), minimum=1),
                 eval_episodes_file=world_files(world)[1], initial_action=RunDir.of_policy(policy).initial_action(),
                 state_source=RunDir.of_policy(policy).state_source())
    result = evaluate(env, agent)
    for e in result["episodes"]:
        print("episode %2d  %-9s  %3d steps  return %8.2f" % (e["index"], e["outcome"], e["steps"], e["return"]))
    print("%s on %s: success %.1f%%, collisions %.1f%%, mean return %.2f over %d episodes" % (
        policy, world, 100 * result["eval/success_rate"], 100 * result["eval/collision_rate"],
        result["eval/mean_return"], len(result["episodes"])))
    return 0
