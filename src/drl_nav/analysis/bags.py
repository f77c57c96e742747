"""Scores evaluation bags: per episode and in total, from the bag alone (its
episode events, ground-truth odometry and, in a world with moving obstacles,
their poses), as `rosrun drl_nav evaluate_bag`."""
import csv
import math
import os
from collections import namedtuple

import numpy as np

from drl_nav.analysis.metrics import episode_metrics
from drl_nav.common import files
from drl_nav.common.names import EVENTS_TOPIC
TRUTH_TOPIC = "/ground_truth/odom"
OBSTACLES_TOPIC = "/obstacles"
METRICS = ("steps", "path_length", "time", "linear_jerk", "angular_jerk", "reward")
# Among moving obstacles: the gap from the robot (a disc of the simulator's robot/radius, as StepObservation's
# mover_distance) to the nearest mover's footprint, its minimum over the episode, and the time spent nearer
# than NEAR_MOVER.
MOVER_METRICS = ("min_mover_distance", "time_near_mover")
ROBOT_RADIUS = 0.3
NEAR_MOVER = 0.5
# One episode's path, how it ended, its start and goal, and each mover's path meanwhile ({name: N x 2}).
Trajectory = namedtuple("Trajectory", "path outcome start goal movers")


class BagError(RuntimeError):
    pass


def read_bag(path):
    """Events, ground-truth samples and mover poses; a bag cut short yields what it holds, with a warning."""
    import rosbag  # it loads rospy, which the report and the comparison that import this module never need

    events, truth, obstacles, warnings = [], [], {}, []
    try:
        bag = rosbag.Bag(path)
    except rosbag.ROSBagUnindexedException as e:
        raise BagError("%s: cannot be opened as a bag (%s): a recording cut short leaves its index unwritten; "
                       "`rosbag reindex %s` recovers what it holds (it keeps the original as .orig.bag)"
                       % (path, e, path)) from e
    except Exception as e:  # rosbag raises its own kinds for truncated or foreign files
        raise BagError("%s: cannot be opened as a bag (%s)" % (path, e)) from e
    try:
        for topic, msg, _ in bag.read_messages(topics=[EVENTS_TOPIC, TRUTH_TOPIC, OBSTACLES_TOPIC]):
            if topic == EVENTS_TOPIC:
                events.append(msg)
            elif topic == TRUTH_TOPIC:
                truth.append((msg.header.stamp.to_sec(), msg.pose.pose.position.x, msg.pose.pose.position.y,
                              msg.twist.twist.linear.x, msg.twist.twist.angular.z))
            else:
                obstacles[msg.header.stamp.to_nsec()] = [
                    (o.name, o.shape, o.pose.x, o.pose.y, o.pose.theta, o.size.x, o.size.y) for o in msg.obstacles]
    except Exception as e:
        warnings.append("%s: reading stopped early (%s): later episodes are missing" % (path, e))
    finally:
        bag.close()
    if not events:
        raise BagError("%s: no episode events on %s: not an evaluation bag" % (path, EVENTS_TOPIC))
    return events, truth, obstacles, warnings


def mover_gap(x, y, movers):
    """Gap from a robot at (x, y) to the nearest of `movers` ((name, shape, x, y, yaw, size_x, size_y) each)."""
    best = math.inf
    for _, shape, mx, my, yaw, sx, sy in movers:
        dx, dy = x - mx, y - my
        if shape == "cylinder":
            d = math.hypot(dx, dy) - sx
        else:
            c, s = math.cos(yaw), math.sin(yaw)
            qx, qy = abs(c * dx + s * dy) - sx / 2, abs(-s * dx + c * dy) - sy / 2
            outside = math.hypot(max(qx, 0.0), max(qy, 0.0))
            d = outside if outside > 0 else max(qx, qy)
        best = min(best, d)
    return best - ROBOT_RADIUS


def mover_metrics(rows, obstacles, dt):
    """The episode's closest approach to a mover and its time near one, from the samples `rows` (stamp, x, y, ...)
    and the mover poses of the same stamps; None for both in a world without movers. Also each mover's path."""
    gaps, tracks = [], {}
    for stamp, x, y, *_ in rows:
        movers = obstacles.get(int(round(stamp * 1e9)))
        if movers is None:
            continue
        gaps.append(mover_gap(x, y, movers))
        for name, _, mx, my, *_ in movers:
            tracks.setdefault(name, []).append((mx, my))
    if not gaps:
        return {"min_mover_distance": None, "time_near_mover": None}, {}
    return ({"min_mover_distance": float(min(gaps)), "time_near_mover": dt * sum(g < NEAR_MOVER for g in gaps)},
            {name: np.array(xy) for name, xy in tracks.items()})


def score_bag(path, dt=0.1):
    events, truth, obstacles, warnings = read_bag(path)
    truth.sort()
    stamps = np.array([s[0] for s in truth])
    starts = {e.index: e for e in events if e.event == "start"}
    ends = {e.index: e for e in events if e.event == "end"}
    episodes, trajectories = [], []
    for index in sorted(starts):
        start = starts[index]
        if index not in ends:
            warnings.append("%s: episode %d has a start but no end: cut mid-way, not scored" % (path, index))
            continue
        end = ends[index]
        t0, t1 = start.stamp.to_sec(), end.stamp.to_sec()
        lo, hi = np.searchsorted(stamps, t0 - 1e-6), np.searchsorted(stamps, t1 + 1e-6)
        rows = truth[lo:hi]
        if len(rows) < 2:
            warnings.append("%s: episode %d has no ground truth between %.1f and %.1f s: not scored" % (
                path, index, t0, t1))
            continue
        a = np.array(rows)
        m = episode_metrics(a[:, 0], a[:, 1], a[:, 2], a[:, 3], a[:, 4], dt)
        near, tracks = mover_metrics(rows, obstacles, dt)
        # A bag of an evaluator from before movers existed has no collision_moving: every collision is static.
        moving = end.outcome == "collision" and bool(getattr(end, "collision_moving", False))
        # The policy's own training reward: in bags of evaluators since it existed, and for a learned policy.
        own = getattr(end, "own_reward_name", "")
        episodes.append(dict(m, index=int(index), t_start=t0, t_end=t1, outcome=end.outcome, steps=int(end.steps),
                             reward=float(end.reward), terms=dict(zip(end.term_names, end.term_values)),
                             own_reward_name=own, own_reward=float(end.own_reward) if own else None,
                             world=start.world, policy=start.policy, start_yaw=start.start.theta,
                             collision_with=getattr(end, "collision_with", ""), collision_moving=moving, **near))
        trajectories.append(Trajectory(a[:, 1:3], end.outcome, (start.start.x, start.start.y),
                                       (start.goal_x, start.goal_y), tracks))
    done = [e for e in events if e.event == "complete"]
    complete = bool(done) and done[-1].index == len(starts) == len(episodes)
    if not complete:
        warnings.append("%s: no 'evaluation complete' event%s: the evaluation was cut short, and only the %d "
                        "episodes that ended are scored" % (path, "" if not done else " for all its episodes",
                                                            len(episodes)))
    summary = {"bag": path, "episodes": episodes, "totals": totals(episodes), "warnings": warnings,
               "complete": complete}
    return summary, trajectories


def totals(episodes):
    n = len(episodes)
    out = {"episodes": n}
    for outcome in ("goal", "collision", "timeout"):
        out[outcome] = sum(e["outcome"] == outcome for e in episodes)
    out["success_rate"] = out["goal"] / n if n else math.nan
    for k in METRICS:
        vals = [e[k] for e in episodes]
        out["mean_" + k] = float(np.mean(vals)) if vals else math.nan
        good = [e[k] for e in episodes if e["outcome"] == "goal"]
        out["mean_" + k + "_success"] = float(np.mean(good)) if good else math.nan
    owns = [e for e in episodes if e.get("own_reward") is not None]
    if owns and len(owns) == n:
        out["own_reward_name"] = owns[0]["own_reward_name"]
        out["mean_own_reward"] = float(np.mean([e["own_reward"] for e in owns]))
    # Among movers: collisions with them and with the static world apart, the closest approach (the mean of the
    # episodes' minima, and the smallest), and the mean time within NEAR_MOVER of one.
    among = [e for e in episodes if e.get("min_mover_distance") is not None]
    if among:
        out["collision_moving"] = sum(e["outcome"] == "collision" and e["collision_moving"] for e in episodes)
        out["collision_static"] = out["collision"] - out["collision_moving"]
        out["mean_min_mover_distance"] = float(np.mean([e["min_mover_distance"] for e in among]))
        out["min_mover_distance"] = float(min(e["min_mover_distance"] for e in among))
        out["mean_time_near_mover"] = float(np.mean([e["time_near_mover"] for e in among]))
    return out


def label(summary):
    eps = summary["episodes"]
    if eps and eps[0]["policy"]:
        parts = os.path.normpath(eps[0]["policy"]).split(os.sep)
        return parts[-2] if len(parts) > 1 and parts[-1].endswith(".pt") else parts[-1]
    return os.path.splitext(os.path.basename(summary["bag"]))[0]


def write_reports(summaries, out_dir, force=False):
    os.makedirs(out_dir, exist_ok=True)
    target = os.path.join(out_dir, "summary.json")
    if os.path.exists(target) and not force:
        raise BagError("%s exists: choose another --out or pass --force" % target)
    files.write_json(target, {"bags": summaries})
    with files.atomic_open(os.path.join(out_dir, "episodes.csv"), newline="") as f:
        w = csv.writer(f)
        w.writerow(["bag", "index", "outcome", "t_start", "t_end"] + list(METRICS))
        for s in summaries:
            for e in s["episodes"]:
                w.writerow([s["bag"], e["index"], e["outcome"], e["t_start"], e["t_end"]] + [e[k] for k in METRICS])
    movers = any("mean_min_mover_distance" in s["totals"] for s in summaries)
    lines = ["| Algorithm | Successful Episode | Success Rate (%) | Steps | Path length (m) | Time (s) | "
             "Linear jerk (m/s³) | Angular jerk (rad/s³) | Cumulative reward | Own training reward |" +
             (" Collisions: moving / static | Closest to a mover (m): mean / min | Time within %.1f m of one (s) |"
              % NEAR_MOVER if movers else ""),
             "|---|---|---|---|---|---|---|---|---|---|" + ("---|---|---|" if movers else "")]
    for s in summaries:
        t = s["totals"]
        row = "| %s | %d/%d | %.2f | %.1f | %.2f | %.1f | %.2f | %.2f | %.1f |" % (
            label(s) + ("" if s.get("complete", True) else " (incomplete: cut short)"), t["goal"], t["episodes"],
            100 * t["success_rate"], t["mean_steps"], t["mean_path_length"], t["mean_time"], t["mean_linear_jerk"],
            t["mean_angular_jerk"], t["mean_reward"])
        row += (" %.1f (%s) |" % (t["mean_own_reward"], t["own_reward_name"]) if "mean_own_reward" in t else " — |")
        if movers:
            row += (" %d / %d | %.2f / %.2f | %.1f |" % (t["collision_moving"], t["collision_static"],
                                                          t["mean_min_mover_distance"], t["min_mover_distance"],
                                                          t["mean_time_near_mover"])
                    if "mean_min_mover_distance" in t else " — | — | — |")
        lines.append(row)
    table = "\n".join(lines) + "\n"
    files.write_text(os.path.join(out_dir, "table.md"), table)
    return table
