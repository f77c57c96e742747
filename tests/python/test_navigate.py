"""navigate.launch: the state from a robot's scan or cloud as the simulator makes it, the safety layer, the goal's
end, and the navigator driving the free-running simulator through the move_base action (rosrun drl_nav
navigate_check), with a sensor link that is late, lossy and goes dark."""
import json
import math
import os
import subprocess

import numpy as np
import pytest
import rospy
import tf2_ros
from sensor_msgs.msg import LaserScan, PointCloud2, PointField

from drl_nav.planning.safety import GoalConfig, GoalMonitor, SafetyConfig, SafetyLayer, load_navigate_config
from drl_nav.rl import state as rules
from drl_nav.ros.sensors import SectorInput, cloud_xyz

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
POLICY = os.path.join(ROOT, "results", "grids", "thesis_method", "sac_dense_s0")


def sim_azimuths():
    return -0.5 * math.pi + math.pi * np.arange(rules.SCAN_SAMPLES) / (rules.SCAN_SAMPLES - 1)


def test_the_simulators_scan_gives_the_simulators_sectors():
    """Lidar::sectorMinima: 21 consecutive groups of the 360 samples split as numpy.array_split splits them."""
    ranges = np.random.default_rng(0).uniform(0.2, 12.0, rules.SCAN_SAMPLES)
    ranges[[5, 100, 359]] = np.inf
    expected = [min(g.min(), 10.0) for g in np.array_split(np.minimum(ranges, 10.0), rules.SECTORS)]
    got = rules.SectorRule().minima(sim_azimuths(), ranges)
    assert got.tolist() == pytest.approx(expected)


def test_any_scan_is_resampled_and_what_it_does_not_cover_reads_max_range():
    rule = rules.SectorRule()
    edges = rules.sector_edges()
    # A 270-degree scan at 0.25 degrees: each sector takes the nearest of the beams inside its interval.
    angles = np.deg2rad(np.arange(-135, 135, 0.25))
    ranges = 2.0 + np.abs(angles)
    got = rule.minima(angles, ranges)
    for i in range(rules.SECTORS):
        inside = (angles >= edges[i]) & (angles < edges[i + 1])
        assert got[i] == pytest.approx(ranges[inside].min())
    # A 90-degree scan leaves the sectors beyond +-45 degrees uncovered: they read the lidar's range.
    narrow = np.deg2rad(np.arange(-45, 45.01, 1.0))
    got = rule.minima(narrow, np.full(narrow.size, 1.5))
    uncovered = rule.uncovered(narrow)
    assert uncovered and 10 not in uncovered
    assert all(got[i] == 10.0 for i in uncovered) and got[10] == pytest.approx(1.5)


def test_a_sensor_mounted_off_centre_and_backwards_is_measured_from_base_link():
    # A scanner 0.2 m ahead of the axle, turned to look backwards: its beam at 180 degrees sees a wall 1 m ahead
    # of it, 1.2 m ahead of base_link.
    rotation = np.array([[-1.0, 0, 0], [0, -1.0, 0], [0, 0, 1.0]])
    pts, nan = rules.scan_points([1.0, np.nan, np.inf], math.pi, 0.1, 0.1, 30.0)
    assert nan == 1 and len(pts) == 1  # +inf is no return, NaN is dropped and counted
    az, d = rules.planar(rules.to_base(pts, rotation, [0.2, 0, 0.3]))
    assert az[0] == pytest.approx(0.0, abs=1e-9) and d[0] == pytest.approx(1.2)


def cloud(points, fields="xyz", frame="velodyne"):
    msg = PointCloud2()
    msg.header.frame_id, msg.header.stamp = frame, rospy.Time(5)
    msg.height, msg.width = 1, len(points)
    msg.fields = [PointField(name=n, offset=4 * k, datatype=PointField.FLOAT32, count=1) for k, n in enumerate(fields)]
    msg.point_step, msg.row_step = 4 * len(fields), 4 * len(fields) * len(points)
    msg.data = np.asarray(points, "<f4").tobytes()
    return msg


class NoTf:
    def lookup_transform(self, *args):
        raise tf2_ros.LookupException("frame does not exist")


def test_a_cloud_is_projected_between_floor_and_top_and_bad_clouds_are_counted_not_used():
    sensors = SectorInput("cloud", "base_link", NoTf(), floor=0.12, top=0.5)
    # In base_link itself: the floor return (z 0.01) and the table top above the robot (z 0.8) are not obstacles;
    # the 0.2 m box 2 m ahead is.
    sensors.on_cloud(cloud([[3.0, 0, 0.01], [2.0, 0.0, 0.2], [1.0, 0, 0.8]], frame="base_link"))
    assert sensors.sectors()[10] == pytest.approx(2.0) and sensors.stamp == rospy.Time(5)
    assert sensors.counts == {"ring": 1}  # no ring field: every point is used, warned once
    sensors.on_cloud(cloud([[np.nan, 0, 0.2], [1.5, 0, 0.3]], frame="base_link"))
    assert sensors.sectors()[10] == pytest.approx(1.5) and sensors.counts["nan"] == 1
    before = sensors.points.copy()
    sensors.on_cloud(cloud([], frame="base_link"))                  # empty: skipped
    sensors.on_cloud(cloud([[1, 0]], fields="xy", frame="base_link"))  # no z: skipped
    sensors.on_cloud(cloud([[0.5, 0, 0.3]], frame="elsewhere"))     # a frame tf does not know: skipped
    assert (sensors.counts["empty"], sensors.counts["fields"], sensors.counts["frame:elsewhere"]) == (1, 1, 1)
    assert np.array_equal(sensors.points, before)
    with pytest.raises(ValueError, match="no FLOAT32 field z"):
        cloud_xyz(cloud([[1, 0]], fields="xy"))


def test_a_scan_with_nans_keeps_its_numbers():
    sensors = SectorInput("scan", "base_link", NoTf())
    scan = LaserScan(angle_min=-0.1, angle_increment=0.1, range_min=0.1, range_max=30.0, ranges=[2.0, np.nan, 3.0])
    scan.header.frame_id, scan.header.stamp = "base_link", rospy.Time(2)
    sensors.on_scan(scan)
    # The NaN straight ahead is dropped: that sector reads the lidar's range; its neighbours keep their returns.
    assert sensors.counts == {"nan": 1} and sensors.sectors()[9:12].tolist() == pytest.approx([2.0, 10.0, 3.0])


def test_the_safety_layer_stops_on_stale_input_and_before_an_obstacle_and_limits_acceleration():
    c = SafetyConfig()
    s = SafetyLayer(c)
    wall = np.array([[c.front + 0.15, y] for y in np.linspace(-0.5, 0.5, 11)])  # 15 cm ahead of the chassis
    assert s.filter(1.0, 0.5, 0.1, 0.05, 0.05, np.zeros((0, 2))) == pytest.approx((0.25, 0.5))  # ramped up
    assert s.filter(1.0, 0.5, 0.1, 0.35, 0.05, np.zeros((0, 2))) == (0.0, 0.0) and s.reason == "stale_scan"
    assert s.filter(1.0, 0.0, 0.1, 0.05, None, np.zeros((0, 2))) == (0.0, 0.0) and s.reason == "stale_odom"
    v, w = s.filter(0.2, 0.6, 0.1, 0.05, 0.05, wall)
    assert (v, s.reason) == (0.0, "obstacle") and w == pytest.approx(0.6)  # it may turn away, not drive on
    beside = np.array([[0.3, 0.6], [0.3, -0.6]])  # 0.6 m to each side: a 1.2 m passage is passable
    for _ in range(10):
        v, w = s.filter(0.8, 0.0, 0.1, 0.05, 0.05, beside)
    assert (v, s.reason) == (pytest.approx(0.8), "")
    assert s.filter(0.0, 0.0, 0.1, 0.05, 0.05, beside)[0] == pytest.approx(0.4)  # braking at linear_decel
    with pytest.raises(ValueError, match="not finite"):
        s.filter(float("nan"), 0.0, 0.1, 0.05, 0.05, beside)


def test_a_goal_ends_reached_or_with_its_reason():
    m = GoalMonitor(GoalConfig(time_limit=100, progress_window=20, progress_distance=0.5, blocked_limit=5,
                               sensor_limit=3), goal_radius=0.3)
    m.begin(0.0, 10.0)
    assert m.verdict(1.0, 9.0, "") == ""
    assert m.verdict(2.0, 0.29, "") == "reached"
    m.begin(0.0, 10.0)
    assert m.verdict(19.0, 9.8, "") == "" and m.verdict(20.5, 9.8, "").startswith("no progress")
    m.begin(0.0, 10.0)
    assert m.verdict(1.0, 9.0, "obstacle") == "" and m.verdict(6.5, 9.0, "obstacle").startswith("collision risk")
    m.begin(0.0, 10.0)
    assert m.verdict(1.0, 9.0, "stale_scan") == "" and m.verdict(4.5, 9.0, "stale_scan").startswith("no sensor")
    m.begin(0.0, 10.0)
    assert m.verdict(101.0, 1.0, "").startswith("timeout")


def test_the_shipped_config_holds_the_defaults():
    import dataclasses
    from drl_nav.planning.safety import NavigateConfig
    shipped = dataclasses.asdict(load_navigate_config(os.path.join(ROOT, "config", "navigate.yaml")))
    defaults = dataclasses.asdict(NavigateConfig())
    assert shipped.keys() == defaults.keys()
    for section in ("safety", "goal"):
        assert shipped[section] == pytest.approx(defaults[section], rel=1e-7)


def navigate_check(tmp_path, *args):
    out = tmp_path / "check"
    p = subprocess.run(["rosrun", "drl_nav", "navigate_check", "--policy", POLICY, "--rtf", "2", "--mapper",
                        "--out", str(out), "--log", str(tmp_path / "launch.log")] + list(args),
                       capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stdout + p.stderr + open(tmp_path / "launch.log").read()[-3000:]
    return json.load(open(out / "navigate_check.json")), p.stdout


def test_the_navigator_drives_the_free_running_simulator_as_well_as_the_lockstep_evaluation(tmp_path):
    """Eight sparse episodes through the action server, at twice real time, goals in the mapper's frame; the
    full 64 at real time are the README's figure (navigate_check --episodes 64 --rtf 1 --mapper)."""
    result, out = navigate_check(tmp_path, "--episodes", "8")
    assert result["episodes"] == 8 and result["commands"] > 500
    # At least 95 % of what the policy reaches in lockstep on the same episodes, rounded down: one of eight may go.
    assert result["goal"] >= math.floor(0.95 * result["lockstep_goal"]) > 0, out
    assert result["stale_drives"] == 0
    # The goal is given in the mapper's frame: its pose is what the navigator steers by. The odometry alone drifts
    # by a metre or more on some of these episodes (wheel noise, and slip on the policy's jerky commands);
    # scan matching holds the pose.
    assert result["mapper_error_max"] < 0.5, out


def test_a_late_lossy_scan_that_goes_dark_never_drives_the_robot_blind(tmp_path):
    """50-100 ms of scan latency, 5 % of scans dropped, and a 1.5 s blackout 3 s into every episode: the robot
    stops while its scan is older than the safety layer's limit, and no contact happens then."""
    result, out = navigate_check(tmp_path, "--first", "2", "--episodes", "4", "--latency", "0.05", "0.1",
                                 "--drop", "0.05", "--blackout", "3", "1.5")
    assert result["stale_stops"] >= 4 * 10, out  # each blackout holds the robot for about 12 periods
    assert result["stale_drives"] == 0 and result["collisions_on_stale_scan"] == 0, out
    assert result["goal"] >= 2, out


def test_the_navigator_drives_on_the_projected_cloud(tmp_path):
    """input:=cloud: the state from /velodyne_points between the floor and the robot's height, as the cloud state
    is made in training; the scan-trained policy sees the same walls and boxes there. Four episodes that it reaches
    in lockstep, one of which may go: on a machine the CPU of which is taken (a grid beside the tests), the
    mapper's pose, in which the goal is given, has been seen 1.2 m off at an episode's end, and the navigator
    stopped there, "reached"."""
    result, out = navigate_check(tmp_path, "--first", "11", "--episodes", "4", "--input", "cloud")
    assert result["input"] == "cloud" and result["commands"] > 100
    assert result["lockstep_goal"] == 4, out
    assert result["goal"] >= 3 and result["collision"] == 0, out


def test_heights_are_measured_from_the_ground_the_cloud_sees_when_the_robot_pitches():
    """Braking tips the simulated P3-DX forward by up to 24 degrees, and tf's odom -> base_link stays level: the
    floor ahead would read as a wall. The band is measured from the ground plane fitted to the cloud's own low
    returns."""
    rng = np.random.default_rng(1)
    floor = np.c_[rng.uniform(0.5, 6, 3000), rng.uniform(-3, 3, 3000), np.zeros(3000)]
    box = np.c_[np.full(200, 3.0), rng.uniform(-0.2, 0.2, 200), rng.uniform(0.0, 0.25, 200)]  # a 0.25 m box 3 m ahead
    world = np.r_[floor, box]
    for pitch in (0.0, math.radians(8), math.radians(20)):
        # The points as a base_link tipped forward by `pitch` (about its y axis) sees them.
        c, s = math.cos(pitch), math.sin(pitch)
        seen = world @ np.array([[c, 0, -s], [0, 1, 0], [s, 0, c]]).T
        kept = rules.band(seen, 0.12, 0.5, ground=rules.ground_plane(seen))
        assert 50 < len(kept) <= 200, pitch  # the box's upper half, and none of the floor
        assert np.all(np.abs(kept[:, 0] * c + kept[:, 2] * s - 3.0) < 0.05)  # back in the level frame: the box
    level_only = rules.band(world @ np.array([[c, 0, -s], [0, 1, 0], [s, 0, c]]).T, 0.12, 0.5)
    assert len(level_only) > 300  # without the plane: stretches of the floor are taken for obstacles
