"""The main job (make demo): evaluates the shipped SAC-dense policy on the 64
fixed episodes of the unseen sparse world through evaluate.launch, records the
bag, and scores it from the bag alone: prints the metrics table and writes
summary.json, episodes.csv, table.md, the figures and an rviz screenshot.

    rosrun drl_nav demo [--out DIR] [--world sparse] [--episodes 64] [--policy astar_dwa] [--state-source cloud]
"""
import argparse
import os
import subprocess
import sys

from drl_nav.ros import launch as rosenv


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(os.getcwd(), "out", "demo"))
    ap.add_argument("--world", default="sparse")
    ap.add_argument("--episodes", type=int, default=64)
    ap.add_argument("--policy", default="", help="run directory, checkpoint, astar_dwa (classical baseline) or "
                                                 "astar_dwa_tracked (its velocity-aware variant); default: "
                                                 "evaluate.launch's, the shipped SAC-dense policy")
    ap.add_argument("--state-source", default="", choices=["", "scan", "cloud"],
                    help="the state's sectors and /scan from the planar scan or the projected cloud; default: as "
                         "the policy was trained (the baseline: scan)")
    args = ap.parse_args()
    # roslaunch runs the recorder in ROS_HOME: a relative bag path would land there.
    args.out = os.path.abspath(args.out)
    os.makedirs(args.out, exist_ok=True)
    bag = os.path.join(args.out, "evaluation_%s.bag" % args.world)
    if os.path.exists(bag):
        os.remove(bag)  # a run that fails must not score the last one's bag
    port = rosenv.free_port()
    log = os.path.join(args.out, "evaluate_launch.log")
    print("evaluating %s on %d episodes of %s (log: %s) ..." % (
        args.policy or "the shipped SAC-dense policy", args.episodes, args.world, log), flush=True)
    launch_args = ["world:=" + args.world, "episodes:=%d" % args.episodes, "bag:=" + bag]
    if args.policy:
        launch_args.append("policy:=" + args.policy)
    if args.state_source:
        launch_args.append("state_source:=" + args.state_source)
    with open(log, "w") as out:
        subprocess.run(["roslaunch", "-p", str(port), "drl_nav", "evaluate.launch"] + launch_args,
                       env=rosenv.loopback_env(port), stdout=out, stderr=subprocess.STDOUT, check=False)
    if not os.path.exists(bag):
        print("no bag was written; see %s" % log, file=sys.stderr)
        return 1
    report = os.path.join(args.out, "report")
    code = subprocess.call(["rosrun", "drl_nav", "evaluate_bag", bag, "--out", report, "--force"])
    shot = os.path.join(report, "rviz.png")
    code |= subprocess.call(["rosrun", "drl_nav", "screenshot", bag, "--out", shot], stdout=subprocess.DEVNULL)
    print("bag: %s\nreport and figures: %s\nrviz screenshot: %s" % (bag, report, shot))
    return code

