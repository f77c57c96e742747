"""Scores evaluation bags: per episode and in total, from the bag alone (its
episode events and ground-truth odometry), as `rosrun drl_nav evaluate_bag`."""
import csv
import math
import os

import numpy as np

from drl_nav.analysis.metrics import episode_metrics
from drl_nav.common import files
from drl_nav.common.names import EVENTS_TOPIC
TRUTH_TOPIC = "/ground_truth/odom"
METRICS = ("steps", "path_length", "time", "linear_jerk", "angular_jerk", "reward")


class BagError(RuntimeError):
    pass


def read_bag(path):
    """Events and ground-truth samples; a bag cut short yields what it holds, with a warning."""
    import rosbag  # it loads rospy, which the report and the comparison that import this module never need

    events, truth, warnings = [], [], []
    try:
        bag = rosbag.Bag(path)
    except rosbag.ROSBagUnindexedException as e:
        raise BagError("%s: cannot be opened as a bag (%s): a recording cut short leaves its index unwritten; "
                       "`rosbag reindex %s` recovers what it holds (it keeps the original as .orig.bag)"
                       % (path, e, path)) from e
    except Exception as e:  # rosbag raises its own kinds for truncated or foreign files
        raise BagError("%s: cannot be opened as a bag (%s)" % (path, e)) from e
    try:
        for topic, msg, _ in bag.read_messages(topics=[EVENTS_TOPIC, TRUTH_TOPIC]):
            if topic == EVENTS_TOPIC:
                events.append(msg)
            else:
                truth.append((msg.header.stamp.to_sec(), msg.pose.pose.position.x, msg.pose.pose.position.y,
                              msg.twist.twist.linear.x, msg.twist.twist.angular.z))
    except Exception as e:
        warnings.append("%s: reading stopped early (%s): later episodes are missing" % (path, e))
    finally:
        bag.close()
    if not events:
        raise BagError("%s: no episode events on %s: not an evaluation bag" % (path, EVENTS_TOPIC))
    return events, truth, warnings


def score_bag(path, dt=0.1):
    events, truth, warnings = read_bag(path)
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
        episodes.append(dict(m, index=int(index), t_start=t0, t_end=t1, outcome=end.outcome, steps=int(end.steps),
                             reward=float(end.reward), terms=dict(zip(end.term_names, end.term_values)),
                             world=start.world, policy=start.policy, start_yaw=start.start.theta))
        trajectories.append((a[:, 1:3], end.outcome, (start.start.x, start.start.y), (start.goal_x, start.goal_y)))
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
    lines = ["| Algorithm | Successful Episode | Success Rate (%) | Steps | Path length (m) | Time (s) | "
             "Linear jerk (m/s³) | Angular jerk (rad/s³) | Cumulative reward |",
             "|---|---|---|---|---|---|---|---|---|"]
    for s in summaries:
        t = s["totals"]
        lines.append("| %s | %d/%d | %.2f | %.1f | %.2f | %.1f | %.2f | %.2f | %.1f |" % (
            label(s) + ("" if s.get("complete", True) else " (incomplete: cut short)"), t["goal"], t["episodes"], 100 * t["success_rate"], t["mean_steps"], t["mean_path_length"],
            t["mean_time"], t["mean_linear_jerk"], t["mean_angular_jerk"], t["mean_reward"]))
    table = "\n".join(lines) + "\n"
    files.write_text(os.path.join(out_dir, "table.md"), table)
    return table
