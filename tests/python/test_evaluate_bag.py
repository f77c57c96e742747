"""evaluate_bag on bags written here: known trajectories, an episode cut
mid-way, a truncated bag, a bag without events, no overwriting."""
import json
import subprocess

import pytest
import rosbag
import rospy
from geometry_msgs.msg import Pose2D, Vector3
from nav_msgs.msg import Odometry

from drl_nav.msg import EpisodeEvent, MovingObstacle, MovingObstacles

DT = 0.1


def event(index, kind, t, outcome="", steps=0, reward=0.0, own=None):
    """own: the policy's own training reward (sparse) at an end; None, as a bag from before it was recorded."""
    e = EpisodeEvent(index=index, event=kind, world="sparse", policy="policies/x/best.pt", outcome=outcome,
                     steps=steps, reward=reward, term_names=["terminal"], term_values=[reward],
                     own_reward_name="sparse" if own is not None else "", own_reward=own or 0.0)
    e.stamp = rospy.Time.from_sec(t)
    return e


def odom(t, x, y, v, w):
    m = Odometry()
    m.header.stamp = rospy.Time.from_sec(t)
    m.pose.pose.position.x, m.pose.pose.position.y = x, y
    m.pose.pose.orientation.w = 1.0
    m.twist.twist.linear.x, m.twist.twist.angular.z = v, w
    return m


def movers_at(t, xy):
    """/obstacles with one standing cylinder of radius 0.2 at xy."""
    m = MovingObstacles(obstacles=[MovingObstacle(name="mover_0", shape="cylinder", behaviour="bounce",
                                                  size=Vector3(0.2, 0.2, 1.7), pose=Pose2D(xy[0], xy[1], 0.0))])
    m.header.stamp = rospy.Time.from_sec(t)
    return m


def write_bag(path, cut_third=False, complete=False, movers=False, own=False):
    """movers: a world with one mover standing 0.9 m beside the first episode's path, which the second
    episode's collision is with."""
    with rosbag.Bag(str(path), "w") as bag:
        # Episode 0: 5 s straight at 0.8 m/s; a goal.
        bag.write("/evaluation/events", event(0, "start", 1.0), rospy.Time.from_sec(1.0))
        for k in range(51):
            t = 1.0 + k * DT
            bag.write("/ground_truth/odom", odom(t, 0.8 * k * DT, 0.0, 0.8, 0.0), rospy.Time.from_sec(t))
            if movers:
                bag.write("/obstacles", movers_at(t, (2.0, 0.9)), rospy.Time.from_sec(t))
        bag.write("/evaluation/events", event(0, "end", 6.0, "goal", 50, 250.0, 230.0 if own else None),
                  rospy.Time.from_sec(6.0))
        # Episode 1: a cubic speed ramp v = J t^2 / 2 with J = 2 until a collision.
        bag.write("/evaluation/events", event(1, "start", 10.0), rospy.Time.from_sec(10.0))
        for k in range(21):
            t, s = 10.0 + k * DT, k * DT
            bag.write("/ground_truth/odom", odom(t, s ** 3 / 3, 0.0, s ** 2, 0.0), rospy.Time.from_sec(t))
            if movers:
                bag.write("/obstacles", movers_at(t, (3.2, 0.0)), rospy.Time.from_sec(t))
        end = event(1, "end", 12.0, "collision", 20, -100.0, -90.0 if own else None)
        end.collision_with, end.collision_moving = ("mover_0::link::collision", True) if movers else ("wall", False)
        bag.write("/evaluation/events", end, rospy.Time.from_sec(12.0))
        if complete:  # the evaluator's last word after the last episode's end
            bag.write("/evaluation/events", event(2, "complete", 13.0), rospy.Time.from_sec(13.0))
            return
        # Episode 2 starts and the recording stops.
        bag.write("/evaluation/events", event(2, "start", 20.0), rospy.Time.from_sec(20.0))


def run(*args):
    p = subprocess.run(["rosrun", "drl_nav", "evaluate_bag"] + [str(a) for a in args], capture_output=True,
                       text=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


def test_the_movers_are_scored_from_the_bag(tmp_path):
    write_bag(tmp_path / "movers.bag", complete=True, movers=True)
    code, out, err = run(tmp_path / "movers.bag", "--out", tmp_path / "report")
    assert code == 0, err
    s = json.load(open(tmp_path / "report" / "summary.json"))["bags"][0]
    e0, e1 = s["episodes"]
    # Passing 0.9 m from a mover of 0.2 m: a gap of 0.4 m from the robot's 0.3 m disc at the closest; within
    # 0.5 m of it while |x - 2| < 0.436, the samples at x = 1.6 ... 2.4: 11 of them, 1.1 s.
    assert e0["min_mover_distance"] == pytest.approx(0.4) and e0["time_near_mover"] == pytest.approx(1.1)
    assert (e0["collision_moving"], e1["collision_moving"], e1["collision_with"]) == \
        (False, True, "mover_0::link::collision")
    t = s["totals"]
    assert (t["collision_moving"], t["collision_static"]) == (1, 0)
    assert t["min_mover_distance"] == pytest.approx(min(0.4, e1["min_mover_distance"]))
    assert "| Collisions: moving / static |" in out and "| 1 / 0 |" in out
    # A world without movers: none of it, and the table as before.
    write_bag(tmp_path / "static.bag", complete=True)
    code, out, err = run(tmp_path / "static.bag", "--out", tmp_path / "static")
    s = json.load(open(tmp_path / "static" / "summary.json"))["bags"][0]
    assert s["episodes"][0]["min_mover_distance"] is None and "collision_moving" not in s["totals"]
    assert "Collisions: moving" not in out


def test_scores_known_trajectories(tmp_path):
    write_bag(tmp_path / "eval.bag")
    code, out, err = run(tmp_path / "eval.bag", "--out", tmp_path / "report")
    assert code == 0, err
    assert "episode 2 has a start but no end" in err
    s = json.load(open(tmp_path / "report" / "summary.json"))["bags"][0]
    e0, e1 = s["episodes"]
    assert (e0["index"], e0["outcome"], e0["steps"]) == (0, "goal", 50)
    assert e0["path_length"] == pytest.approx(4.0) and e0["time"] == pytest.approx(5.0)
    assert e0["linear_jerk"] == pytest.approx(0.0, abs=1e-6) and e0["t_start"] == 1.0 and e0["t_end"] == 6.0
    assert e1["outcome"] == "collision" and e1["linear_jerk"] == pytest.approx(2.0, rel=1e-6)
    assert s["totals"]["goal"] == 1 and s["totals"]["episodes"] == 2 and s["totals"]["success_rate"] == 0.5
    # Cut short: the table says so, beside the episodes that ended.
    assert "| x (incomplete: cut short) | 1/2 | 50.00 |" in out and s["complete"] is False
    assert "no 'evaluation complete' event: the evaluation was cut short, and only the 2 episodes" in err
    assert (tmp_path / "report" / "episodes.csv").read_text().count("\n") == 3
    write_bag(tmp_path / "whole.bag", complete=True)
    code, out, err = run(tmp_path / "whole.bag", "--out", tmp_path / "whole")
    assert code == 0 and "| x | 1/2 | 50.00 |" in out and "cut short" not in err + out


def test_bad_bags_are_reported_and_the_rest_scored(tmp_path):
    write_bag(tmp_path / "good.bag")
    with rosbag.Bag(str(tmp_path / "noevents.bag"), "w") as bag:
        bag.write("/ground_truth/odom", odom(1.0, 0, 0, 0, 0), rospy.Time.from_sec(1.0))
    data = open(tmp_path / "good.bag", "rb").read()
    (tmp_path / "truncated.bag").write_bytes(data[: len(data) // 2])
    (tmp_path / "garbage.bag").write_bytes(b"not a bag at all")
    code, out, err = run(tmp_path / "good.bag", tmp_path / "noevents.bag", tmp_path / "truncated.bag",
                         tmp_path / "garbage.bag", "--out", tmp_path / "r")
    assert code == 1  # some bags failed; the good one is scored
    assert "noevents.bag: no episode events" in err
    assert "garbage.bag" in err and "truncated.bag" in err
    assert "rosbag reindex %s" % (tmp_path / "truncated.bag") in err
    bags = [b["bag"] for b in json.load(open(tmp_path / "r" / "summary.json"))["bags"]]
    assert str(tmp_path / "good.bag") in bags


def test_an_existing_summary_is_not_overwritten(tmp_path):
    write_bag(tmp_path / "eval.bag")
    (tmp_path / "r").mkdir()
    (tmp_path / "r" / "summary.json").write_text("{}")
    code, _, err = run(tmp_path / "eval.bag", "--out", tmp_path / "r")
    assert code == 2 and "exists" in err
    assert (tmp_path / "r" / "summary.json").read_text() == "{}"
    (tmp_path / "plain").write_text("a file")
    code, _, err = run(tmp_path / "eval.bag", "--out", tmp_path / "plain")
    assert code == 2 and "--out %s: a file, not a folder" % (tmp_path / "plain") in err and "Traceback" not in err


def test_the_policys_own_training_reward_is_scored_beside_the_yardstick(tmp_path):
    write_bag(tmp_path / "own.bag", complete=True, own=True)
    code, out, err = run(tmp_path / "own.bag", "--out", tmp_path / "own")
    assert code == 0, err
    s = json.load(open(tmp_path / "own" / "summary.json"))["bags"][0]
    assert [e["own_reward"] for e in s["episodes"]] == [230.0, -90.0]
    assert s["totals"]["mean_own_reward"] == 70.0 and s["totals"]["own_reward_name"] == "sparse"
    assert s["totals"]["mean_reward"] == 75.0
    assert "| 75.0 | 70.0 (sparse) |" in out
    # A bag from before the evaluator summed it: none, and the table says so.
    write_bag(tmp_path / "old.bag", complete=True)
    code, out, err = run(tmp_path / "old.bag", "--out", tmp_path / "old")
    s = json.load(open(tmp_path / "old" / "summary.json"))["bags"][0]
    assert s["episodes"][0]["own_reward"] is None and "mean_own_reward" not in s["totals"]
    assert "| 75.0 | — |" in out
