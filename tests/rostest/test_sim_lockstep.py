#!/usr/bin/python3
"""Wiring of the lockstep simulator: step and reset services, refusals,
determinism through ROS, topics and tf published per step."""
import math
import time
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import Twist, Vector3
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan

from drl_nav.ros.sim_client import SimClient, SimRefused


class LockstepTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_sim_lockstep")
        cls.sim = SimClient("/sim")

    def test_0_step_before_reset_is_refused(self):
        with self.assertRaises(SimRefused) as ctx:
            self.sim.step(0.5, 0.0)
        self.assertIn("reset", str(ctx.exception))

    def test_reset_and_step(self):
        obs = self.sim.reset(start=(0.0, -8.0, 0.0), goal=(0.0, 8.0), seed=1)
        self.assertEqual(obs.step, 0)
        self.assertAlmostEqual(obs.pose.x, 0.0, places=3)
        self.assertAlmostEqual(obs.goal_distance, 16.0, delta=0.01)
        self.assertAlmostEqual(obs.heading_error, math.pi / 2, delta=0.01)
        t0 = obs.stamp.to_sec()
        for i in range(20):
            obs = self.sim.step(0.6, 0.0)
        self.assertEqual(obs.step, 20)
        self.assertEqual(len(obs.sectors), 21)
        self.assertAlmostEqual(obs.stamp.to_sec() - t0, 2.0, places=6)
        self.assertGreater(obs.pose.x, 0.8)
        self.assertAlmostEqual(obs.linear_velocity, 0.6, delta=0.03)
        self.assertFalse(obs.collision)

    def test_bad_commands_are_refused_and_the_node_survives(self):
        before = self.sim.reset(start=(0.0, -8.0, 0.0), goal=(0.0, 8.0))
        for bad in ((float("nan"), 0.0), (0.0, float("inf"))):
            with self.assertRaises(SimRefused) as ctx:
                self.sim.step(*bad)
            self.assertIn("not finite", str(ctx.exception))
        # Non-finite cmd_vel, which the lockstep node also listens to, is ignored and counted as well.
        pub = rospy.Publisher("/cmd_vel", Twist, queue_size=10)
        deadline = time.time() + 10
        while pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.05)
        for _ in range(3):
            pub.publish(Twist(linear=Vector3(float("nan"), 0, 0)))
        time.sleep(0.5)
        obs = self.sim.step(5.0, -5.0)
        # Every refusal is counted in the observation, not only the first, which alone is logged.
        self.assertEqual(obs.refused_steps - before.refused_steps, 2)
        self.assertEqual(obs.refused_cmd_vel - before.refused_cmd_vel, 3)
        self.assertTrue(obs.command_clamped)
        self.assertAlmostEqual(obs.command_linear, 1.0)
        self.assertAlmostEqual(obs.command_angular, -math.pi / 2, places=6)

    def test_reset_inside_an_obstacle_is_refused(self):
        before = self.sim.reset(start=(0.0, -8.0, 0.0), goal=(0.0, 8.0))
        with self.assertRaises(SimRefused) as ctx:
            self.sim.reset(start=(0.0, 10.1, 0.0), goal=(0.0, 0.0))
        self.assertIn("wall_north", str(ctx.exception))
        obs = self.sim.reset(start=(0.0, -8.0, 0.0), goal=(0.0, 8.0))  # still serving
        self.assertEqual(obs.refused_resets - before.refused_resets, 1)

    def test_the_state_source_is_chosen_at_reset(self):
        cloud = self.sim.reset(start=(0.0, -8.0, 1.5708), goal=(0.0, 8.0), seed=5, state_source="cloud")
        scan = self.sim.reset(start=(0.0, -8.0, 1.5708), goal=(0.0, 8.0), seed=5, state_source="scan")
        # The same boxes (seed 5), none below the scan plane: both see the same, within the sensor's noise.
        self.assertLess(max(abs(a - b) for a, b in zip(cloud.sectors, scan.sectors)), 0.1)
        with self.assertRaises(SimRefused) as ctx:
            self.sim.reset(start=(0.0, -8.0, 0.0), goal=(0.0, 8.0), state_source="lidar")
        self.assertIn("state_source 'lidar': expected scan or cloud", str(ctx.exception))
        self.assertEqual(self.sim.reset(start=(0.0, -8.0, 0.0), goal=(0.0, 8.0)).refused_resets,
                         scan.refused_resets + 1)

    def rollout(self, seed):
        rng = np.random.default_rng(4)
        obs = self.sim.reset(seed=seed)
        trace = [(obs.pose.x, obs.pose.y, obs.goal_x, obs.goal_y)]
        for _ in range(150):
            obs = self.sim.step(rng.uniform(0, 1), rng.uniform(-1.5, 1.5))
            trace.append((obs.pose.x, obs.pose.y, obs.pose.theta, obs.odom_pose.x) + tuple(obs.sectors))
            if obs.collision:
                obs = self.sim.reset()
                trace.append((obs.pose.x, obs.pose.y, obs.goal_x, obs.goal_y))
        return trace

    def test_same_seed_same_trajectory(self):
        a, b, c = self.rollout(7), self.rollout(7), self.rollout(8)
        self.assertEqual(a, b)  # bit for bit: float64 and float32 fields compared exactly
        self.assertNotEqual(a, c)

    def test_topics_and_tf_follow_each_step(self):
        scans, clocks = [], []
        s1 = rospy.Subscriber("/scan", LaserScan, scans.append)
        s2 = rospy.Subscriber("/clock", Clock, clocks.append)
        buf = tf2_ros.Buffer(cache_time=rospy.Duration(100))
        listener = tf2_ros.TransformListener(buf)
        # The sim publishes /tf only when it steps: a listener not yet connected would miss every transform.
        subscribers = (s1, s2, listener.tf_sub)
        deadline = rospy.get_time() + 20
        while any(s.get_num_connections() == 0 for s in subscribers) and rospy.get_time() < deadline:
            rospy.sleep(0.05)
        self.sim.reset(start=(0.0, -8.0, 0.0), goal=(0.0, 8.0))
        stamps = [self.sim.step(0.5, 0.2) for _ in range(10)]
        last_stamp = stamps[-1].stamp
        deadline = rospy.get_time() + 10
        while rospy.get_time() < deadline and not (scans and scans[-1].header.stamp == last_stamp
                                                   and clocks and clocks[-1].clock == last_stamp):
            rospy.sleep(0.05)
        s1.unregister()
        s2.unregister()
        scan_stamps = [m.header.stamp for m in scans[-10:]]
        self.assertEqual(scan_stamps, [o.stamp for o in stamps])
        self.assertEqual(len(scans[-1].ranges), 360)
        self.assertEqual(scans[-1].header.frame_id, "velodyne")
        self.assertIn(stamps[-1].stamp, [c.clock for c in clocks])
        last = stamps[-1]
        tf = buf.lookup_transform("odom", "base_link", last.stamp, rospy.Duration(5))
        self.assertAlmostEqual(tf.transform.translation.x, last.odom_pose.x, places=6)
        mount = buf.lookup_transform("base_link", "velodyne", rospy.Time(0), rospy.Duration(5))
        self.assertAlmostEqual(mount.transform.translation.z, 0.32, places=6)


if __name__ == "__main__":
    rostest.rosrun("drl_nav", "sim_lockstep", LockstepTest)
