"""The evaluator node of evaluate.launch: the deterministic policy (or the
classical baseline, policy:=astar_dwa) on a world's fixed episodes through the
lockstep simulator, with episode events and the applied commands published so
that the recorded bag alone can be scored."""
import math
import time

import rospy
from geometry_msgs.msg import Pose2D, Twist
from sensor_msgs.msg import LaserScan

from drl_nav.agents import CheckpointError, load_agent
from drl_nav.common import files, threads
from drl_nav.common.episodes import load_episodes
from drl_nav.common.names import BASELINES, EVENTS_TOPIC, TRACKED_BASELINE
from drl_nav.common.paths import package_path, require_episodes
from drl_nav.common.rundir import RunDir
from drl_nav.msg import EpisodeEvent
from drl_nav.planning.baseline import ClassicalPlanner, goal_in_map
from drl_nav.planning.params import load_planner_params
from drl_nav.planning.tracker import MoverTracker
from drl_nav.rl.actions import from_velocity
from drl_nav.rl.config import STATE_SOURCES
from drl_nav.rl.env import ACT_DIM, OBS_DIM, STATE_NAMES, NavEnv
from drl_nav.rl.rewards import Reward, RewardError, load_config, run_reward
from drl_nav.ros import params
from drl_nav.ros.guide import check_guidance, make_guide
from drl_nav.ros.mapper_client import MapperClient, MapReader, wait_connected
from drl_nav.ros.recorder import BagExists, BagRecorder
from drl_nav.ros.sim_client import SimClient
from drl_nav.ros.stamped import Stamped


class PolicyDriver:
    """A trained agent, acting deterministically on the state vector."""

    def __init__(self, agent):
        self.agent = agent

    def begin(self, env):
        self.agent.reset()  # a policy with memory starts each episode afresh

    def action(self, env, state):
        return self.agent.act(state, deterministic=True)


class PlannerDriver:
    """The classical baseline on the mapper's grid and pose estimate; tracked: with the movers tracked in the scan
    (the velocity-aware variant), whose scans it waits for by the step's stamp."""

    def __init__(self, params, tracked=False):
        self.map = MapReader()
        self.planner = ClassicalPlanner(params)
        self.tracker = MoverTracker(params) if tracked else None
        if tracked:
            self.scans = Stamped("/scan", LaserScan, "scan", keep=64)
            self.scans.wait_connected(time.monotonic() + 30)
            self.mount_x = float(rospy.get_param("/sim/lidar/mount_x", 0.0))

    def begin(self, env):
        o, pose = env.last_obs, env.last_gain.pose
        self.planner.reset(goal_in_map((pose.x, pose.y, pose.theta), o.goal_distance, o.heading_error))
        if self.tracker:
            self.tracker.reset()

    def action(self, env, state):
        pose, o = env.last_gain.pose, env.last_obs
        movers = None
        if self.tracker:
            scan = self.scans.get(o.stamp)
            sensor = (pose.x + self.mount_x * math.cos(pose.theta), pose.y + self.mount_x * math.sin(pose.theta),
                      pose.theta)
            movers = self.tracker.update(o.stamp.to_sec(), scan.ranges, scan.angle_min, scan.angle_increment,
                                         scan.range_max, sensor)
        v, w = self.planner.command((pose.x, pose.y, pose.theta), o.command_linear, o.command_angular,
                                    *self.map.grid(), movers=movers)
        return from_velocity(v, w)


class StateTrace:
    """evaluate.launch states:=<csv>: what the policy saw and did at every step (the state as the network gets
    it, the action in [-1, 1] and the command it became), to tell why an episode failed; written whole at the
    end, atomically."""

    def __init__(self, path, state_names):
        self.path, self.fields = path, ["episode", "step"] + state_names + ["action_linear", "action_angular",
                                                                            "command_linear", "command_angular"]
        self.rows = []

    def add(self, episode, step, state, action, obs):
        numbers = list(state) + list(action) + [obs.command_linear, obs.command_angular]
        self.rows.append(dict(zip(self.fields, [episode, step] + ["%.6g" % v for v in numbers])))

    def write(self):
        files.write_csv(self.path, self.fields, self.rows)


# What the bag holds: the events and ground truth it is scored from, and what rviz and a reader want beside them.
BAG_TOPICS = [EVENTS_TOPIC, "/ground_truth/odom", "/obstacles", "/obstacles/markers", "/odom", "/cmd_vel", "/scan",
              "/map", "/tf", "/tf_static", "/clock"]


def main():
    rospy.init_node("evaluator", disable_signals=True)
    rospy.loginfo("evaluator: threads: %s", threads.described())
    if not rospy.has_param("~policy"):
        rospy.logfatal("evaluator: ~policy is not set (a run directory, a checkpoint, %s); "
                       "evaluate.launch sets it", " or ".join(BASELINES))
        return 2
    policy = rospy.get_param("~policy")
    world = rospy.get_param("~world", "sparse")
    baseline_config = rospy.get_param("~baseline_config", package_path("config", "baseline.yaml"))
    try:
        if policy in BASELINES:
            planner_params = load_planner_params(baseline_config)
        else:
            policy = RunDir.resolve_policy(policy)
            agent = load_agent(policy)
            if (agent.obs_dim, agent.act_dim) != (OBS_DIM, ACT_DIM):
                raise CheckpointError("%s: a policy for %d observations and %d actions; the robot has %d and %d" % (
                    policy, agent.obs_dim, agent.act_dim, OBS_DIM, ACT_DIM))
        # "": as the run was trained. The baseline plans by itself and sees the goal as it is.
        guidance = check_guidance(rospy.get_param("~guidance", "") or
                                  (RunDir.of_policy(policy).guidance() if policy not in BASELINES else "direct"))
        if policy in BASELINES and guidance != "direct":
            raise ValueError("guidance:=%s: the classical baseline plans by itself (guidance:=direct)" % guidance)
        episodes_file = require_episodes(world)
        available = len(load_episodes(episodes_file))
        guide = make_guide(guidance, baseline_config)  # waits for the mapper's grid: after the checks above
    except (CheckpointError, OSError, ValueError) as e:
        rospy.logfatal("evaluator: %s", e)
        return 2
    try:
        first = params.whole("first", rospy.get_param("~first", 0))
        wanted = params.whole("episodes", rospy.get_param("~episodes", 64), minimum=1)
        max_steps = params.whole("max_steps", rospy.get_param("~max_steps", 500), minimum=1)
    except ValueError as e:
        rospy.logfatal("evaluator: %s", e)
        return 2
    if first >= available:
        rospy.logfatal("evaluator: first:=%d, but %s has episodes 0 to %d", first, episodes_file, available - 1)
        return 2
    count = min(wanted, available - first)
    reward = Reward(rospy.get_param("~reward", "dense"), load_config())
    # Beside the yardstick, the reward the policy was trained with, by its own coefficients: what its learning
    # maximised, which the yardstick does not score for a sparse or a SLAM run.
    try:
        own = run_reward(RunDir.of_policy(policy).config()) if policy not in BASELINES else None
    except RewardError as e:
        rospy.logfatal("evaluator: %s: %s", policy, e)
        return 2
    events = rospy.Publisher(EVENTS_TOPIC, EpisodeEvent, queue_size=1000)
    cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=1000)
    # The baseline's planner does not read the state's previous action. ~state_source: as the run was trained
    # (the baseline: scan), or scan | cloud, which is also what the mapper's grid and so the baseline's costmap see.
    state_source = rospy.get_param("~state_source", "") or (
        RunDir.of_policy(policy).state_source() if policy not in BASELINES else "scan")
    if state_source not in STATE_SOURCES:
        rospy.logfatal("evaluator: state_source:=%s: expected %s", state_source, " or ".join(STATE_SOURCES))
        return 2
    env = NavEnv(SimClient("/sim"), reward, MapperClient("/mapper"), max_steps=max_steps,
                 eval_episodes_file=episodes_file, guide=guide,
                 initial_action=RunDir.of_policy(policy).initial_action() if policy not in BASELINES else "zero",
                 state_source=state_source, extra_rewards={"own": own} if own else None)
    driver = PlannerDriver(planner_params, tracked=policy == TRACKED_BASELINE) if policy in BASELINES \
        else PolicyDriver(agent)
    perturbed = params.perturbation(rospy.get_param("/sim/perturb", {}))
    rospy.loginfo("evaluator: %s on %s, guidance %s, state from the %s%s", policy, world, guidance, state_source,
                  ", " + perturbed if perturbed else "")
    bag = rospy.get_param("~bag", "")
    try:
        recorder = BagRecorder(params.path("bag", bag), BAG_TOPICS) if bag else None
    except (BagExists, ValueError, OSError) as e:
        rospy.logfatal("evaluator: %s", e)
        return 2
    complete = False
    try:
        if recorder:  # everything published before the recorder listens would be missing from the bag
            wait_connected(recorder.node, [EVENTS_TOPIC, "/ground_truth/odom", "/cmd_vel", "/scan"],
                           time.monotonic() + 60)
        outcomes = run_episodes(env, driver, events, cmd, world, policy, episodes_file, first, count)
        time.sleep(1.0)  # let the recorder write the last messages before it is stopped
        complete = True
    finally:
        if recorder:
            placed = recorder.finish(complete)
            if not complete:
                rospy.logwarn("evaluator: stopped before the end; what was recorded is in %s", placed)
    rospy.loginfo("evaluator: %d/%d goals on %s with %s; bag %s", outcomes.count("goal"), count, world, policy,
                  recorder.target if recorder else "not recorded")
    return 0


def run_episodes(env, driver, events, cmd, world, policy, episodes_file, first, count):
    """The fixed episodes first .. first + count - 1, each framed by its start and end events and closed by the
    'complete' event; every applied command on /cmd_vel; every step's state in ~states' CSV when asked."""
    starts = load_episodes(episodes_file)
    states_path = rospy.get_param("~states", "")
    trace = StateTrace(states_path, STATE_NAMES) if states_path else None
    outcomes = []
    for i in range(first, first + count):
        obs = env.reset_eval(i)
        driver.begin(env)
        o = env.last_obs
        (sx, sy, syaw), (gx, gy) = starts[i]
        events.publish(EpisodeEvent(stamp=o.stamp, index=i, event="start", world=world, policy=policy,
                                    start=Pose2D(sx, sy, syaw), goal_x=gx, goal_y=gy))
        done, total, own, steps, sums, info = False, 0.0, 0.0, 0, {}, {}
        while not done:
            action = driver.action(env, obs)
            state = obs
            obs, r, terminated, truncated, info = env.step(action)
            o = env.last_obs
            if trace:
                trace.add(i, steps, state, action, o)
            t = Twist()
            t.linear.x, t.angular.z = o.command_linear, o.command_angular
            cmd.publish(t)
            total, steps, done = total + r, steps + 1, terminated or truncated
            own += info["extra_rewards"].get("own", 0.0)
            for k, v in info["terms"].items():
                sums[k] = sums.get(k, 0.0) + v
        events.publish(EpisodeEvent(stamp=o.stamp, index=i, event="end", world=world, policy=policy,
                                    start=Pose2D(sx, sy, syaw), goal_x=gx, goal_y=gy, outcome=info["outcome"],
                                    collision_with=info["collision_with"] if info["outcome"] == "collision" else "",
                                    collision_moving=info["outcome"] == "collision" and info["collision_moving"],
                                    steps=steps, reward=total, term_names=list(sums),
                                    term_values=list(sums.values()),
                                    own_reward_name=env.extra_rewards["own"].name if "own" in env.extra_rewards
                                    else "", own_reward=own))
        outcomes.append(info["outcome"])
        rospy.loginfo("episode %d: %s in %d steps, reward %.1f", i, info["outcome"], steps, total)
    if trace:
        trace.write()
        rospy.loginfo("evaluator: every step's state and action in %s", states_path)
    events.publish(EpisodeEvent(stamp=env.last_obs.stamp, index=len(outcomes), event="complete", world=world,
                                policy=policy))
    return outcomes
