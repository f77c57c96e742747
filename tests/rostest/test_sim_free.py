#!/usr/bin/python3
"""Wiring of the free-running simulator: topic rates at real time, the cloud's
fields, cmd_vel driving the robot, NaN commands ignored, the tf tree."""
import struct
import time
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan, PointCloud2


class Rate:
    def __init__(self, topic, cls):
        self.stamps, self.last = [], None
        self.sub = rospy.Subscriber(topic, cls, self.on, queue_size=50)

    def on(self, msg):
        self.stamps.append(time.monotonic())
        self.last = msg

    def hz(self):
        if len(self.stamps) < 2:
            return 0.0
        return (len(self.stamps) - 1) / (self.stamps[-1] - self.stamps[0])


class FreeRunningTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_sim_free")

    def test_rates_and_messages(self):
        cloud, scan, clock = Rate("/velodyne_points", PointCloud2), Rate("/scan", LaserScan), Rate("/clock", Clock)
        time.sleep(4.0)
        self.assertAlmostEqual(cloud.hz(), 10.0, delta=1.5)
        self.assertAlmostEqual(scan.hz(), 10.0, delta=1.5)
        self.assertAlmostEqual(clock.hz(), 10.0, delta=1.5)
        pc = cloud.last
        self.assertEqual([f.name for f in pc.fields], ["x", "y", "z", "intensity", "ring"])
        self.assertGreater(pc.width, 1000)
        rings = {struct.unpack_from("<H", pc.data, i * pc.point_step + 16)[0] for i in range(pc.width)}
        self.assertEqual(rings, set(range(16)))
        # Sim time runs at the real-time factor of 1.
        dt_sim = (clock.last.clock - rospy.Time(0)).to_sec()
        self.assertGreater(dt_sim, 3.0)

    def test_cmd_vel_drives_and_nan_is_ignored(self):
        truth = Rate("/ground_truth/odom", Odometry)
        pub = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
        deadline = time.monotonic() + 5
        while (pub.get_num_connections() == 0 or truth.last is None) and time.monotonic() < deadline:
            time.sleep(0.05)
        x0 = truth.last.pose.pose.position
        cmd = Twist()
        cmd.angular.z = 0.5
        bad = Twist()
        bad.linear.x = float("nan")
        for i in range(20):
            pub.publish(bad if i % 5 == 0 else cmd)
            time.sleep(0.1)
        pub.publish(Twist())
        time.sleep(0.3)
        yaw_rate = truth.last.twist.twist.angular.z
        self.assertAlmostEqual(yaw_rate, 0.0, delta=0.05)  # stopped again
        x1 = truth.last.pose.pose.position
        self.assertLess(abs(x1.x - x0.x) + abs(x1.y - x0.y), 0.2)  # turned on the spot
        odom = rospy.wait_for_message("/odom", Odometry, timeout=5)
        self.assertGreater(abs(odom.pose.pose.orientation.z), 0.2)  # about 0.9 rad turned

    def test_tf_tree(self):
        buf = tf2_ros.Buffer()
        tf2_ros.TransformListener(buf)
        buf.lookup_transform("odom", "velodyne", rospy.Time(0), rospy.Duration(5))
        buf.lookup_transform("base_link", "velodyne", rospy.Time(0), rospy.Duration(5))


if __name__ == "__main__":
    rostest.rosrun("drl_nav", "sim_free", FreeRunningTest)
