"""The evaluator node of evaluate.launch: the deterministic policy on a world's
fixed episodes through the lockstep simulator, with episode events and the
applied commands published so that the recorded bag alone can be scored."""
import os
import time

import rospy
from geometry_msgs.msg import Pose2D, Twist

from drl_nav.msg import EpisodeEvent
from drl_nav.train_node import package_path


def resolve_policy(policy):
    if os.path.isdir(policy):
        for name in ("best.pt", "checkpoint.pt"):
            if os.path.exists(os.path.join(policy, name)):
                return os.path.join(policy, name)
    return policy


def world_files(world):
    if world.endswith(".sdf") or "/" in world:
        return world, os.path.splitext(world)[0] + ".episodes.yaml"
    return package_path("worlds", world + ".sdf"), package_path("worlds", world + ".episodes.yaml")


def main():
    rospy.init_node("evaluator", disable_signals=True)
    from drl_nav.agents import CheckpointError, load_agent
    from drl_nav.bag_eval import EVENTS_TOPIC
    from drl_nav.env import ACT_DIM, OBS_DIM, NavEnv, load_episodes
    from drl_nav.mapper_client import MapperClient, wait_connected
    from drl_nav.rewards import Reward, load_config
    from drl_nav.sim_client import SimClient

    policy = resolve_policy(rospy.get_param("~policy", package_path("policies", "sac_dense_s0")))
    world = rospy.get_param("~world", "sparse")
    try:
        agent = load_agent(policy)
        if (agent.obs_dim, agent.act_dim) != (OBS_DIM, ACT_DIM):
            raise CheckpointError("%s: a policy for %d observations and %d actions; the robot has %d and %d" % (
                policy, agent.obs_dim, agent.act_dim, OBS_DIM, ACT_DIM))
        _, episodes_file = world_files(world)
        available = len(load_episodes(episodes_file))
    except (CheckpointError, OSError, ValueError) as e:
        rospy.logfatal("evaluator: %s", e)
        return 2
    count = min(int(rospy.get_param("~episodes", 64)), available)
    reward = Reward(rospy.get_param("~reward", "dense"), load_config(package_path("config", "rewards.yaml")))
    events = rospy.Publisher(EVENTS_TOPIC, EpisodeEvent, queue_size=1000)
    cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=1000)
    env = NavEnv(SimClient("/sim"), reward, MapperClient("/mapper"), max_steps=rospy.get_param("~max_steps", 300),
                 eval_episodes_file=episodes_file)
    recorder = rospy.get_param("~recorder", "")
    if recorder:  # everything published before the recorder listens would be missing from the bag
        wait_connected(recorder, [EVENTS_TOPIC, "/ground_truth/odom", "/cmd_vel", "/scan"], time.monotonic() + 60)
    starts = load_episodes(episodes_file)
    outcomes = []
    for i in range(count):
        obs = env.reset_eval(i)
        o = env.last_obs
        (sx, sy, syaw), (gx, gy) = starts[i]
        events.publish(EpisodeEvent(stamp=o.stamp, index=i, event="start", world=world, policy=policy,
                                    start=Pose2D(sx, sy, syaw), goal_x=gx, goal_y=gy))
        done, total, steps, sums, info = False, 0.0, 0, {}, {}
        while not done:
            obs, r, terminated, truncated, info = env.step(agent.act(obs, deterministic=True))
            o = env.last_obs
            t = Twist()
            t.linear.x, t.angular.z = o.command_linear, o.command_angular
            cmd.publish(t)
            total, steps, done = total + r, steps + 1, terminated or truncated
            for k, v in info["terms"].items():
                sums[k] = sums.get(k, 0.0) + v
        events.publish(EpisodeEvent(stamp=o.stamp, index=i, event="end", world=world, policy=policy,
                                    start=Pose2D(sx, sy, syaw), goal_x=gx, goal_y=gy, outcome=info["outcome"],
                                    steps=steps, reward=total, term_names=list(sums),
                                    term_values=list(sums.values())))
        outcomes.append(info["outcome"])
        rospy.loginfo("episode %d: %s in %d steps, reward %.1f", i, info["outcome"], steps, total)
    time.sleep(1.0)  # let the recorder write the last messages before roslaunch stops it
    rospy.loginfo("evaluator: %d/%d goals on %s with %s", outcomes.count("goal"), count, world, policy)
    return 0
