#!/usr/bin/python3
"""The simulator node in a world with moving obstacles (crowd: pedestrians and two actors): /obstacles and its
markers follow each step, the cloud sees the movers, and the same seed and actions give the same movers and robot
bit for bit whether anything subscribes or not."""
import time
import unittest

import numpy as np
import rospy
import rostest
from sensor_msgs.msg import PointCloud2
from visualization_msgs.msg import MarkerArray

from drl_nav.msg import MovingObstacles
from drl_nav.ros.sim_client import SimClient


def wait_connected(subscribers, timeout=20):
    deadline = time.time() + timeout
    while any(s.get_num_connections() == 0 for s in subscribers) and time.time() < deadline:
        time.sleep(0.05)


class MoversTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_sim_movers")
        cls.sim = SimClient("/sim")

    def rollout(self, seed, listen):
        got = []
        subs = [rospy.Subscriber("/obstacles", MovingObstacles, got.append, queue_size=1000),
                rospy.Subscriber("/obstacles/markers", MarkerArray, lambda m: None, queue_size=10),
                rospy.Subscriber("/velodyne_points", PointCloud2, lambda m: None, queue_size=10)] if listen else []
        wait_connected(subs)
        rng = np.random.default_rng(5)
        obs = self.sim.reset(start=(-8.0, -8.0, 0.8), goal=(8.0, 8.0), seed=seed)
        trace = [(obs.pose.x, obs.pose.y, obs.mover_distance)]
        for _ in range(120):
            obs = self.sim.step(rng.uniform(0, 1), rng.uniform(-1.0, 1.0))
            trace.append((obs.pose.x, obs.pose.y, obs.pose.theta, obs.mover_distance, obs.collision_moving)
                         + tuple(obs.sectors))
            if obs.collision:
                break
        deadline = time.time() + 20
        while listen and time.time() < deadline and (not got or got[-1].header.stamp != obs.stamp):
            time.sleep(0.05)  # the last messages are still on their way: unsubscribed, they would never come
        for s in subs:
            s.unregister()
        return trace, got, obs

    def test_same_seed_same_movers_with_or_without_subscribers(self):
        quiet, _, _ = self.rollout(3, listen=False)
        heard, got, last = self.rollout(3, listen=True)
        other, _, _ = self.rollout(4, listen=False)
        self.assertEqual(quiet, heard)  # bit for bit
        self.assertNotEqual(quiet, other)
        msg = got[-1]
        self.assertEqual(msg.header.stamp, last.stamp)
        self.assertEqual(msg.header.frame_id, "world")
        names = [o.name for o in msg.obstacles]
        self.assertIn("crosser_0", names)
        self.assertIn("crosser_1", names)
        pedestrians = [o for o in msg.obstacles if o.behaviour == "pedestrian"]
        self.assertTrue(10 <= len(pedestrians) <= 20, len(pedestrians))
        for o in pedestrians:
            self.assertEqual(o.shape, "cylinder")
            self.assertTrue(0.2 <= o.size.x <= 0.3)
            self.assertLessEqual(np.hypot(o.velocity.x, o.velocity.y), 1.0 + 1e-9)
        # The observation's gap is the one to the nearest mover of the message.
        nearest = min(np.hypot(o.pose.x - last.pose.x, o.pose.y - last.pose.y) - o.size.x for o in msg.obstacles)
        self.assertAlmostEqual(last.mover_distance, nearest - 0.3, places=5)

    def test_movers_move_and_the_markers_draw_them(self):
        arrays = []
        sub = rospy.Subscriber("/obstacles/markers", MarkerArray, arrays.append, queue_size=100)
        poses = []
        psub = rospy.Subscriber("/obstacles", MovingObstacles, poses.append, queue_size=100)
        wait_connected([sub, psub])
        self.sim.reset(start=(-8.0, -8.0, 0.8), goal=(8.0, 8.0), seed=11)
        for _ in range(30):
            last = self.sim.step(0.0, 0.0)
        deadline = time.time() + 20
        while time.time() < deadline and (len(poses) < 31 or poses[-1].header.stamp != last.stamp):
            time.sleep(0.05)
        sub.unregister()
        psub.unregister()
        first = {o.name: (o.pose.x, o.pose.y) for o in poses[0].obstacles}
        moved = [o.name for o in poses[-1].obstacles
                 if np.hypot(o.pose.x - first[o.name][0], o.pose.y - first[o.name][1]) > 0.5]
        self.assertGreater(len(moved), len(first) // 2)  # 3 s at 0.3-1 m/s: most of them got somewhere
        markers = arrays[-1].markers
        self.assertEqual(markers[0].action, 3)  # DELETEALL first: last period's movers go
        self.assertEqual(len(markers) - 1, len(poses[-1].obstacles))


if __name__ == "__main__":
    rostest.rosrun("drl_nav", "sim_movers", MoversTest)
