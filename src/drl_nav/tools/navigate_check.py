"""The navigator against the free-running simulator standing in for a robot (its clock at a real-time factor, noisy
odometry, sensor noise), driven only through the move_base action: a world's fixed episodes, each placed by the
simulator's reset as in the lockstep evaluation and judged by the same rules (the goal within the reward's
goal radius by ground truth, a contact, or the 500-step limit at the control period), beside what the same
policy reached in its lockstep evaluation (its run's eval_<world>.json).

    rosrun drl_nav navigate_check --policy RUN --world sparse [--episodes 64] [--latency 0.05 0.1 --drop 0.05]
                                  [--blackout START LENGTH] [--mapper] [--rtf 1] [--out DIR]

With --latency/--drop/--blackout the scan reaches the navigator through drl_nav's scan relay; every command the
navigator sent while its scan was older than the safety layer's limit is counted (it must be zero), and so is
every contact that happened then."""
import argparse
import bisect
import math
import os
import sys
import threading
import time

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from std_msgs.msg import String

from drl_nav.common import files
from drl_nav.common.episodes import load_episodes
from drl_nav.common.paths import package_path, world_files
from drl_nav.common.rundir import RunDir
from drl_nav.msg import StepObservation
from drl_nav.planning.safety import load_navigate_config
from drl_nav.rl.rewards import load_config
from drl_nav.ros import launch as rosenv
from drl_nav.ros.sim_client import SimClient
from drl_nav.srv import ResetMapper

EVAL_SEED = 10 ** 6  # NavEnv's: episode i's boxes are placed by this seed + i, as in the lockstep evaluation


def in_start_frame(start, x, y):
    """(x, y) of the world frame seen from the episode's start pose: the odometry's frame, and the mapper's once
    its first scan after the reset defines the map there."""
    sx, sy, syaw = start
    c, s = math.cos(syaw), math.sin(syaw)
    return c * (x - sx) + s * (y - sy), -s * (x - sx) + c * (y - sy)


class Watch:
    """What the simulator and the navigator say during an episode: the truth the episode is judged by, the
    navigator's commands with its scan's age, and how far the odometry and the mapper's pose are from the truth."""

    def __init__(self, stale_after):
        self.stale_after = stale_after
        self.lock = threading.Lock()
        self.now = 0.0  # the simulator's clock, as its observations tell it
        self.begin(float("inf"))
        rospy.Subscriber("/sim/observation", StepObservation, self.on_observation, queue_size=50)
        rospy.Subscriber("/navigator/status", String, self.on_status, queue_size=50)
        rospy.Subscriber("/scan_relayed", rospy.AnyMsg, self.on_relayed, queue_size=5)
        rospy.Subscriber("/mapper/pose", PoseStamped, self.on_mapper_pose, queue_size=50)
        self.stale_drives = self.commands = self.stale_stops = self.relayed = 0

    def begin(self, t0, start=(0.0, 0.0, 0.0)):
        with self.lock:
            self.t0, self.goal_at, self.collision_at, self.collision_stale = t0, None, None, False
            self.scan_age, self.closest, self.distance = 0.0, float("inf"), float("inf")
            self.start, self.truth_t, self.truth_xy = start, [], []
            self.odom_error = self.mapper_error = self.mapper_error_end = 0.0

    def on_observation(self, o):
        t = o.stamp.to_sec()
        with self.lock:
            self.now = max(self.now, t)
            if t <= self.t0 or self.goal_at is not None or self.collision_at is not None:
                return
            x, y = in_start_frame(self.start, o.pose.x, o.pose.y)
            self.truth_t.append(t), self.truth_xy.append((x, y))
            self.odom_error = max(self.odom_error, math.hypot(o.odom_pose.x - x, o.odom_pose.y - y))
            self.distance, self.closest = o.goal_distance, min(self.closest, o.goal_distance)
            if o.goal_distance < self.goal_radius:
                self.goal_at = t
            elif o.collision:
                self.collision_at = t
                self.collision_stale = self.scan_age > self.stale_after

    def on_relayed(self, _):
        self.relayed += 1

    def on_mapper_pose(self, msg):
        """The mapper's pose against the truth of the observation nearest its scan's stamp (the scan and the
        observation are not stamped alike; 50 ms of driving is 3 cm)."""
        t = msg.header.stamp.to_sec()
        with self.lock:
            k = bisect.bisect_left(self.truth_t, t)
            near = [j for j in (k - 1, k) if 0 <= j < len(self.truth_t) and abs(self.truth_t[j] - t) <= 0.05]
            if not near:
                return
            j = min(near, key=lambda j: abs(self.truth_t[j] - t))
            x, y = self.truth_xy[j]
            self.mapper_error_end = math.hypot(msg.pose.position.x - x, msg.pose.position.y - y)
            self.mapper_error = max(self.mapper_error, self.mapper_error_end)

    def on_status(self, msg):
        t, reason, v, w, age = msg.data.split()
        age = float("inf") if age == "scan_age=none" else float(age.split("=")[1])
        v, w = float(v.split("=")[1]), float(w.split("=")[1])
        with self.lock:
            self.scan_age = age
            self.commands += 1
            self.stale_stops += reason == "stale_scan"
            if age > self.stale_after and (v != 0 or w != 0):
                self.stale_drives += 1


def run_episode(i, start, goal, sim, mapper, client, watch, limit, rtf):
    gx, gy = goal
    client.cancel_all_goals()
    obs = sim.reset(start=start, goal=goal, seed=EVAL_SEED + i)
    if mapper is not None:
        mapper()
    t_reset = obs.stamp.to_sec()
    # The odometry restarts at the start pose: the goal in odom is the goal seen from there. Half a second of sim
    # time lets tf, the scan and the odometry of the new pose reach the navigator first.
    while watch.now < t_reset + 0.5:
        time.sleep(0.01)
    target = MoveBaseGoal()
    target.target_pose.header.frame_id = "odom"
    target.target_pose.header.stamp = rospy.Time(0)
    target.target_pose.pose.position.x, target.target_pose.pose.position.y = in_start_frame(start, gx, gy)
    target.target_pose.pose.orientation.w = 1.0
    watch.begin(watch.now, start)
    client.send_goal(target)
    deadline = time.monotonic() + 3 * limit / rtf + 30  # wall: a stalled simulator must not hang the check
    while True:
        state = client.get_state()
        with watch.lock:
            over = watch.now - watch.t0 >= limit
            ended = watch.goal_at is not None or watch.collision_at is not None
        if ended or over or state not in (GoalStatus.PENDING, GoalStatus.ACTIVE) or time.monotonic() > deadline:
            break
        time.sleep(0.02)
    if client.get_state() in (GoalStatus.PENDING, GoalStatus.ACTIVE):
        client.cancel_goal()
    time.sleep(0.2 / rtf)
    with watch.lock:
        if watch.goal_at is not None:
            outcome, t_end = "goal", watch.goal_at
        elif watch.collision_at is not None:
            outcome, t_end = "collision", watch.collision_at
        else:
            outcome, t_end = "timeout", watch.now
        stale, closest, final = watch.collision_stale, watch.closest, watch.distance
        errors = {"odom_error_max": round(watch.odom_error, 3)}
        if mapper is not None:
            errors.update(mapper_error_max=round(watch.mapper_error, 3),
                          mapper_error_end=round(watch.mapper_error_end, 3))
    return dict({"index": i, "outcome": outcome, "time": round(t_end - watch.t0, 2),
                 "navigator": client.get_goal_status_text(), "collision_on_stale_scan": stale,
                 "closest": round(closest, 3), "final_distance": round(final, 3)}, **errors)


def lockstep_outcomes(policy, world):
    summary = RunDir.of_policy(policy).evaluation_summary(world)
    if summary is None:
        return None
    return {e["index"]: e["outcome"] for e in summary["bags"][0]["episodes"]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--policy", default=package_path("results", "grids", "thesis_method", "sac_dense_s0"))
    ap.add_argument("--world", default="sparse")
    ap.add_argument("--first", type=int, default=0)
    ap.add_argument("--episodes", type=int, default=64)
    ap.add_argument("--rtf", type=float, default=1.0, help="the simulator's real-time factor")
    ap.add_argument("--latency", type=float, nargs=2, metavar=("MIN", "MAX"), help="s of scan latency")
    ap.add_argument("--drop", type=float, default=0.0, help="the share of scans dropped")
    ap.add_argument("--blackout", type=float, nargs=2, action="append", default=[], metavar=("START", "LENGTH"),
                    help="s of sim time from the first scan of each episode's relay (which starts just before "
                         "the episode's reset; the goal follows 0.5 s later) during which no scan arrives "
                         "(repeatable)")
    ap.add_argument("--mapper", action="store_true", help="run the mapper: goals in map, path guidance")
    ap.add_argument("--input", choices=("scan", "cloud"), default=None,
                    help="what the navigator reads (default: the source of the run's state)")
    ap.add_argument("--max-steps", type=int, default=500)
    ap.add_argument("--out", default="", help="a folder for navigate_check.json")
    ap.add_argument("--log", default="/tmp/navigate_check.log")
    args = ap.parse_args(argv)
    args.policy = os.path.abspath(args.policy)  # roslaunch starts its nodes in ~/.ros
    _, episodes_file = world_files(args.world)
    episodes = load_episodes(episodes_file)[args.first:args.first + args.episodes]
    config = load_navigate_config(package_path("config", "navigate.yaml"))
    relayed = bool(args.latency or args.drop or args.blackout)
    with rosenv.ros_master():
        launch = rosenv.start_node(["roslaunch", "drl_nav", "navigate.launch", "sim:=true", "world:=" + args.world,
                                    "policy:=" + args.policy, "real_time_factor:=%g" % args.rtf,
                                    "mapper:=%s" % str(args.mapper).lower()] +
                                   (["scan:=/scan_relayed"] if relayed else []) +
                                   (["input:=" + args.input] if args.input else []), args.log)
        relay = None
        try:
            rospy.init_node("navigate_check", disable_signals=True)
            rosenv.wait_for_service("/sim/reset", launch, timeout=60)
            sim = SimClient("/sim", use_socket=False)
            mapper = None
            if args.mapper:
                rosenv.wait_for_service("/mapper/reset", launch, timeout=60)
                mapper = rospy.ServiceProxy("/mapper/reset", ResetMapper)
            client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
            if not client.wait_for_server(rospy.Duration(60)):
                raise RuntimeError("no move_base action server within 60 s; see %s" % args.log)
            watch = Watch(config.safety.stale_after)
            watch.goal_radius = load_config()["goal_radius"]
            results = []
            limit = args.max_steps * 0.1
            for k, (start, goal) in enumerate(episodes):
                i = args.first + k
                if relayed:
                    relay = restart_relay(relay, args, i, watch)
                r = run_episode(i, start, goal, sim, mapper, client, watch, limit, args.rtf)
                results.append(r)
                print("episode %d: %s in %.1f s, %.2f m from the goal at the end, %.2f at the closest (navigator: "
                      "%s); odometry up to %.2f m off%s" % (
                          i, r["outcome"], r["time"], r["final_distance"], r["closest"], r["navigator"],
                          r["odom_error_max"], "" if mapper is None else ", the mapper's pose up to %.2f m (%.2f at "
                          "the end)" % (r["mapper_error_max"], r["mapper_error_end"])), flush=True)
        finally:
            rosenv.stop(relay)
            rosenv.stop(launch, grace=15)
    return report(args, results, watch, lockstep_outcomes(args.policy, args.world))


def restart_relay(relay, args, i, watch):
    """The relay for episode i, its draws seeded by the episode, its blackouts counted from its first message;
    returned once a scan has come through it (a node that is still starting would read as a blackout)."""
    rosenv.stop(relay)
    blackout = "[%s]" % ", ".join("[%g, %g]" % (s, n) for s, n in args.blackout)
    lo, hi = args.latency or (0.0, 0.0)
    before = watch.relayed
    relay = rosenv.start_node(["rosrun", "drl_nav", "scan_relay", "in:=/scan", "out:=/scan_relayed",
                               "_latency_min:=%g" % lo, "_latency_max:=%g" % hi, "_drop:=%g" % args.drop,
                               "_time_scale:=%g" % args.rtf, "_seed:=%d" % i, "_blackout:=" + blackout])
    deadline = time.monotonic() + 120
    while watch.relayed == before:
        if relay.poll() is not None or time.monotonic() > deadline:
            raise RuntimeError("the scan relay did not relay a scan (exit code %s)" % relay.poll())
        time.sleep(0.05)
    return relay


def report(args, results, watch, lockstep):
    goals = sum(r["outcome"] == "goal" for r in results)
    out = {"policy": args.policy, "world": args.world, "episodes": len(results), "goal": goals,
           "collision": sum(r["outcome"] == "collision" for r in results),
           "timeout": sum(r["outcome"] == "timeout" for r in results),
           "stale_drives": watch.stale_drives, "commands": watch.commands, "stale_stops": watch.stale_stops,
           "collisions_on_stale_scan": sum(r["collision_on_stale_scan"] for r in results),
           "latency": args.latency, "drop": args.drop, "blackout": args.blackout, "rtf": args.rtf,
           "input": args.input or RunDir.of_policy(args.policy).state_source(),
           "odom_error_max": max((r["odom_error_max"] for r in results), default=None),
           "mapper_error_max": max((r["mapper_error_max"] for r in results if "mapper_error_max" in r), default=None),
           "episodes_detail": results}
    if lockstep is not None:
        same = [lockstep.get(r["index"]) for r in results]
        out["lockstep_goal"] = sum(o == "goal" for o in same)
        out["ratio"] = goals / out["lockstep_goal"] if out["lockstep_goal"] else None
    print("navigate_check: %d/%d goals free-running%s; %d collisions (%d on a stale scan); %d of %d commands "
          "sent on a stale scan" % (goals, len(results), "" if lockstep is None else
                                    " against %d in lockstep" % out["lockstep_goal"], out["collision"],
                                    out["collisions_on_stale_scan"], watch.stale_drives, watch.commands))
    if args.out:
        os.makedirs(args.out, exist_ok=True)
        files.write_json(os.path.join(args.out, "navigate_check.json"), out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
