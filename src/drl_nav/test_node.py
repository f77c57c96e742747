"""Evaluates a trained policy on a world's fixed episodes through the lockstep
simulator (the thesis code's test_velodyne_<algorithm>.py): deterministic
actions, one line per episode and the totals."""
import rospy

from drl_nav.train_node import package_path


def main(algorithm=None):
    rospy.init_node("policy_test", disable_signals=True)
    from drl_nav.agents import CheckpointError, load_agent
    from drl_nav.env import NavEnv
    from drl_nav.mapper_client import MapperClient
    from drl_nav.rewards import Reward, load_config
    from drl_nav.sim_client import SimClient
    from drl_nav.training import evaluate, run_initial_action

    from drl_nav.evaluate_node import resolve_policy, world_files

    policy = resolve_policy(rospy.get_param("~policy", ""))
    try:
        agent = load_agent(policy)
    except CheckpointError as e:
        rospy.logfatal("%s", e)
        return 2
    if algorithm and agent.name != algorithm:
        rospy.logfatal("%s holds a %s policy, not %s", policy, agent.name, algorithm)
        return 2
    world = rospy.get_param("~world", "train")
    reward = Reward(rospy.get_param("~reward", "dense"), load_config(package_path("config", "rewards.yaml")))
    env = NavEnv(SimClient("/sim"), reward, MapperClient("/mapper") if reward.needs_gain else None,
                 max_steps=rospy.get_param("~max_steps", 500),
                 eval_episodes_file=world_files(world)[1], initial_action=run_initial_action(policy))
    result = evaluate(env, agent)
    for e in result["episodes"]:
        print("episode %2d  %-9s  %3d steps  return %8.2f" % (e["index"], e["outcome"], e["steps"], e["return"]))
    print("%s on %s: success %.1f%%, collisions %.1f%%, mean return %.2f over %d episodes" % (
        policy, world, 100 * result["eval/success_rate"], 100 * result["eval/collision_rate"],
        result["eval/mean_return"], len(result["episodes"])))
    return 0
