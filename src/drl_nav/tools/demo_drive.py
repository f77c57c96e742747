"""Starts `roslaunch drl_nav sim.launch world:=cluttered` and `mapping.launch`
headless on a private loopback master, drives a scripted path through a door
of the cluttered world, and prints what it saw: topic rates, distance driven,
odometry drift against the mapper's SLAM estimate, map size, contacts.

    rosrun drl_nav demo_drive [--world cluttered] [--log-dir DIR]
"""
import argparse
import math
import os
import subprocess
import time

import rospy
from geometry_msgs.msg import Twist
from nav_msgs.msg import OccupancyGrid, Odometry

from drl_nav.common.geometry import quaternion_to_yaw, wrap
from drl_nav.msg import MapGain, StepObservation
from drl_nav.ros import launch as rosenv
from drl_nav.ros.sim_client import SimClient
from drl_nav.srv import ResetMapper

# Waypoints in the cluttered world, each leg >= 0.5 m from obstacles (the same
# legs as the mapper's evaluation drive): east along y = 1.7, north through the
# 1 m door at x = -5, then east between the partition and the boxes.
START = (-7.0, 1.7, 0.0)
WAYPOINTS = [(-5.0, 1.7), (-5.0, 3.15), (1.0, 3.15)]
TOPICS = ["/velodyne_points", "/scan", "/odom", "/ground_truth/odom", "/clock", "/tf", "/joint_states", "/map"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--world", default="cluttered")
    ap.add_argument("--log-dir", default="/tmp")
    ap.add_argument("--timeout", type=float, default=60.0, help="wall seconds for the whole drive")
    args = ap.parse_args()

    port = rosenv.free_port()
    env = rosenv.loopback_env(port)
    log = open(os.path.join(args.log_dir, "demo_roslaunch.log"), "w")
    launch = subprocess.Popen(["roslaunch", "-p", str(port), "drl_nav", "sim.launch", "world:=" + args.world],
                              env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    os.environ.update({k: env[k] for k in ("ROS_MASTER_URI", "ROS_HOSTNAME")})
    mapping = None
    try:
        rosenv.wait_for_service("/sim/reset", launch, timeout=60)
        mapping = subprocess.Popen(["roslaunch", "drl_nav", "mapping.launch"], env=env, stdout=log,
                                   stderr=subprocess.STDOUT, start_new_session=True)
        rosenv.wait_for_service("/mapper/reset", mapping, timeout=60)
        return drive(launch, args)
    finally:
        rosenv.stop(mapping, grace=10)
        rosenv.stop(launch, grace=10)


def drive(launch, args):
    rospy.init_node("demo_drive", disable_signals=True)
    arrivals = {t: [] for t in TOPICS}
    truth, odom, contacts = [], [], []
    grids, gains = [], []
    typed = {"/ground_truth/odom": (Odometry, truth), "/odom": (Odometry, odom), "/map": (OccupancyGrid, grids)}

    def counter(topic, keep=None):
        def on(msg):
            arrivals[topic].append(rospy.get_time())  # sim time: /use_sim_time is set by sim.launch
            if keep is not None:
                keep.append(msg)
        return on

    subs = [rospy.Subscriber(t, typed.get(t, (rospy.AnyMsg, None))[0], counter(t, typed.get(t, (None, None))[1]))
            for t in TOPICS]
    subs.append(rospy.Subscriber("/sim/observation", StepObservation,
                                 lambda o: contacts.append((o.stamp.to_sec(), o.collision_with)) if o.collision else None))
    subs.append(rospy.Subscriber("/mapper/gain", MapGain, gains.append))
    cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=1)

    # Free-running simulators serve reset too: place the robot at the scripted start,
    # and start a new map there (the training environment does the same per episode).
    SimClient("/sim").reset(start=START, goal=WAYPOINTS[-1])
    rospy.ServiceProxy("/mapper/reset", ResetMapper)()
    time.sleep(0.3)
    truth.clear()
    odom.clear()
    gains.clear()
    wall0, target = time.time(), 0
    while target < len(WAYPOINTS) and time.time() - wall0 < args.timeout and launch.poll() is None:
        time.sleep(0.05)
        if not truth:
            continue
        p = truth[-1].pose.pose
        yaw = quaternion_to_yaw(p.orientation.z, p.orientation.w, p.orientation.x, p.orientation.y)
        gx, gy = WAYPOINTS[target]
        dist = math.hypot(gx - p.position.x, gy - p.position.y)
        if dist < 0.25:
            target += 1
            continue
        err = wrap(math.atan2(gy - p.position.y, gx - p.position.x) - yaw)
        t = Twist()
        t.linear.x = 0.6 * max(0.0, math.cos(err)) ** 2
        t.angular.z = max(-1.5, min(1.5, 2.0 * err))
        cmd.publish(t)
    cmd.publish(Twist())
    time.sleep(0.3)
    if launch.poll() is not None:
        print("the simulator exited with code %s; see %s/demo_roslaunch.log" % (launch.returncode, args.log_dir))
        return 1

    path = sum(math.hypot(b.pose.pose.position.x - a.pose.pose.position.x,
                          b.pose.pose.position.y - a.pose.pose.position.y) for a, b in zip(truth, truth[1:]))
    end = truth[-1].pose.pose.position
    sim_s = (truth[-1].header.stamp - truth[0].header.stamp).to_sec()
    # Odometry starts at the reset pose: map it into the world frame to compare.
    o = odom[-1].pose.pose.position
    c, s = math.cos(START[2]), math.sin(START[2])
    ox, oy = START[0] + c * o.x - s * o.y, START[1] + s * o.x + c * o.y

    print("drl_nav simulator demo: world %s, scripted drive through %d waypoints" % (args.world, len(WAYPOINTS)))
    print("  %-22s %8s" % ("topic", "rate Hz"))
    for t in TOPICS:
        a = arrivals[t]
        rate = (len(a) - 1) / (a[-1] - a[0]) if len(a) > 2 and a[-1] > a[0] else 0.0
        print("  %-22s %8.1f" % (t, rate))
    print("  waypoints reached      %d of %d in %.1f s of sim time (%.1f s wall)" %
          (target, len(WAYPOINTS), sim_s, time.time() - wall0))
    print("  distance driven        %.2f m (ground truth)" % path)
    print("  final position         (%.2f, %.2f) m; wheel odometry says (%.2f, %.2f): drift %.3f m" %
          (end.x, end.y, ox, oy, math.hypot(ox - end.x, oy - end.y)))
    if gains:
        g = gains[-1]
        # The map frame is the odometry frame at the start: compare with ground truth there.
        tx, ty = end.x - START[0], end.y - START[1]
        c, s = math.cos(-START[2]), math.sin(-START[2])
        tx, ty = c * tx - s * ty, s * tx + c * ty
        print("  mapper (SLAM) estimate (%.2f, %.2f) m in the map frame: error %.3f m; %d known cells, %.2f ms per scan" %
              (g.pose.x, g.pose.y, math.hypot(g.pose.x - tx, g.pose.y - ty), g.known,
               sum(m.update_ms for m in gains) / len(gains)))
    print("  contacts               %s" % (", ".join("%s at %.1f s" % (n, t) for t, n in contacts[:5]) if contacts else "none"))
    for s_ in subs:
        s_.unregister()
    rospy.signal_shutdown("demo done")
    return 0 if target == len(WAYPOINTS) else 1

