#!/usr/bin/python3
"""The mapper node against the lockstep simulator: a gain for exactly each
step's scan, the same gains for the same seed, the map and map -> odom tf,
saving, resetting, and bad scans kept out of the map."""
import math
import os
import shutil
import subprocess
import tempfile
import time
import unittest

import rospy
import rostest
import tf2_ros
from nav_msgs.msg import OccupancyGrid
from nav_msgs.srv import GetMap
from sensor_msgs.msg import LaserScan

from drl_nav.ros.mapper_client import MapperClient
from drl_nav.msg import MapGain
from drl_nav.ros.sim_client import SimClient
from drl_nav.srv import SaveMap

START = (-7.0, 1.7, 0.0)  # open ground in the cluttered world, facing east along y = 1.7
GOAL = (4.0, 1.7)


def command(i):
    return (0.5, 0.0) if i < 40 else (0.3, 0.6 if i < 55 else -0.6)


class MapperLockstepTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_mapper_lockstep")
        cls.sim = SimClient("/sim")
        cls.mapper = MapperClient("/mapper")
        cls.tf = tf2_ros.Buffer(cache_time=rospy.Duration(1000))
        cls.listener = tf2_ros.TransformListener(cls.tf)

    def episode(self, steps=70, seed=3):
        self.assertGreaterEqual(self.mapper.reset(), 0.0)
        obs = self.sim.reset(start=START, goal=GOAL, seed=seed)
        first = self.mapper.gain(obs.stamp)
        gains, observations = [first.gain], [obs]
        for i in range(steps):
            obs = self.sim.step(*command(i))
            g = self.mapper.gain(obs.stamp)  # exactly this step's scan; no sleep
            gains.append(g.gain)
            observations.append(obs)
        return gains, observations, g

    def test_gain_per_step_and_determinism(self):
        gains, obs, last = self.episode()
        self.assertEqual(gains[0], self.mapper.gain(obs[0].stamp).known)  # a fresh map: all of it is gain
        self.assertEqual(sum(gains), last.known)
        self.assertGreater(sum(1 for g in gains[1:] if g > 0), 20)
        again, _, _ = self.episode()
        self.assertEqual(gains, again)
        # The estimate in the map frame (the episode start) against ground truth.
        truth = obs[-1].pose
        dx, dy = truth.x - START[0], truth.y - START[1]
        c, s = math.cos(-START[2]), math.sin(-START[2])
        tx, ty = c * dx - s * dy, s * dx + c * dy
        self.assertLess(math.hypot(last.pose.x - tx, last.pose.y - ty), 0.05)
        # map -> odom is published for the scan's stamp.
        t = self.tf.lookup_transform("map", "odom", obs[-1].stamp, rospy.Duration(5))
        self.assertTrue(math.isfinite(t.transform.translation.x))

    def test_map_topic_save_and_reset(self):
        _, obs, last = self.episode(steps=20)
        grid = rospy.wait_for_message("/map", OccupancyGrid, timeout=10)
        published = []
        watch = rospy.Subscriber("/map", OccupancyGrid, published.append)
        time.sleep(0.5)  # the latched /map arrives first
        before = len(published)
        served = rospy.ServiceProxy("/dynamic_map", GetMap)().map  # gmapping's service
        self.assertEqual(sum(1 for v in served.data if v != -1), last.known)
        self.assertEqual(served.header.stamp, obs[-1].stamp)  # the grid as of the last scan
        time.sleep(0.5)
        self.assertEqual(len(published), before)  # answering publishes nothing
        watch.unregister()
        self.assertEqual(grid.header.frame_id, "map")
        self.assertAlmostEqual(grid.info.resolution, 0.05, places=6)
        self.assertLessEqual(set(grid.data), {-1, 0, 100})
        save = rospy.ServiceProxy("/mapper/save_map", SaveMap)
        save_octo = rospy.ServiceProxy("/mapper/save_octomap", SaveMap)
        out = rospy.get_param("/mapper/save_dir_resolved")  # the launch gives it a folder of this test's own
        try:
            res = save("map", False)
            self.assertTrue(res.success, res.message)
            with open(os.path.join(out, "map.pgm"), "rb") as f:
                self.assertEqual(f.read(2), b"P5")
            self.assertIn("image: map.pgm", open(os.path.join(out, "map.yaml")).read())
            again = save("map", False)  # an existing map is not replaced unless asked
            self.assertFalse(again.success)
            self.assertIn("map.pgm exists (pass overwrite: true", again.message)
            self.assertTrue(save(os.path.join(out, "map"), True).success)
            # Nothing outside the folder, however it is named.
            victim = tempfile.NamedTemporaryFile(delete=False)
            victim.write(b"precious")
            victim.close()
            for path in (victim.name, "../outside", "/nonexistent/dir/map"):
                bad = save_octo(path, True)
                self.assertFalse(bad.success)
                self.assertIn("lies outside save_dir", bad.message)
            self.assertEqual(open(victim.name, "rb").read(), b"precious")
            os.remove(victim.name)
            res = save_octo("cluttered.bt", False)
            self.assertTrue(res.success, res.message)
            self.assertGreater(os.path.getsize(os.path.join(out, "cluttered.bt")), 1000)
            if shutil.which("convert_octree"):  # Debian's octomap-tools read it
                subprocess.run(["convert_octree", os.path.join(out, "cluttered.bt"), os.path.join(out, "c.ot")],
                               check=True, capture_output=True, timeout=60)
        finally:
            shutil.rmtree(out, ignore_errors=True)

    def test_bad_scan_is_counted_and_not_written(self):
        _, obs, last = self.episode(steps=5)
        pub = rospy.Publisher("/scan", LaserScan, queue_size=1)
        deadline = time.monotonic() + 10  # wall time: sim time stands still in lockstep
        while pub.get_num_connections() < 1 and time.monotonic() < deadline:
            time.sleep(0.05)
        seen = []
        sub = rospy.Subscriber("/mapper/gain", MapGain, seen.append)
        while sub.get_num_connections() < 1 and time.monotonic() < deadline:
            time.sleep(0.05)
        # A scan in a frame without tf: dropped by the filter, warned once, nothing mapped.
        lost = LaserScan()
        lost.header.stamp = obs[-1].stamp
        lost.header.frame_id = "nowhere"
        lost.angle_min, lost.angle_increment = -math.pi / 2, math.pi / 359
        lost.range_min, lost.range_max = 0.1, 10.0
        lost.ranges = [1.0] * 360
        pub.publish(lost)
        bad = LaserScan()
        bad.header.stamp = obs[-1].stamp  # the last step's tf places it
        bad.header.frame_id = "velodyne"
        bad.angle_min, bad.angle_increment = -math.pi / 2, math.pi / 359
        bad.range_min, bad.range_max = 0.1, 10.0
        bad.ranges = [float("nan")] * 180 + [-float("inf")] * 90 + [55.0] * 90
        pub.publish(bad)
        deadline = time.monotonic() + 10
        while not any(m.invalid_readings for m in seen) and time.monotonic() < deadline:
            time.sleep(0.05)
        sub.unregister()
        g = [m for m in seen if m.invalid_readings][0]
        self.assertEqual(len(seen), 1)  # the scan without tf produced no gain
        self.assertEqual(g.invalid_readings, 360)
        self.assertEqual(g.gain, 0)
        self.assertEqual(g.known, last.known)


if __name__ == "__main__":
    rostest.rosrun("drl_nav", "mapper_lockstep", MapperLockstepTest)
