"""The velocity-aware baseline's parts without ROS: the tracker finds a mover in scans cast by hand, from a robot
that moves too, and leaves walls, static boxes and the edges that a nearer obstacle hides alone; DWA given the
movers keeps clear of a crossing mover that the plain DWA, seeing only its cells in the map, drives into."""
import math

import numpy as np
import pytest

from drl_nav.planning.baseline import ClassicalPlanner
from drl_nav.planning.params import PlannerParams
from drl_nav.planning.tracker import MoverTracker, segments

RES = 0.05
RANGE_MAX = 10.0
ANGLES = np.linspace(-math.pi / 2, math.pi / 2, 360)  # the simulator's front 180 degrees


def cast(sensor, circles=(), lines=()):
    """A planar scan from sensor (x, y, yaw) against circles (x, y, radius) and segments ((x0, y0), (x1, y1))."""
    x, y, yaw = sensor
    d = np.stack([np.cos(ANGLES + yaw), np.sin(ANGLES + yaw)], axis=1)
    r = np.full(len(ANGLES), np.inf)
    for cx, cy, radius in circles:
        c = np.array([cx - x, cy - y])
        b = d @ c
        disc = b * b - (c @ c - radius * radius)
        t = b - np.sqrt(np.where(disc >= 0, disc, np.nan))
        r = np.where((disc >= 0) & (t > 0) & (t < r), t, r)
    for (x0, y0), (x1, y1) in lines:
        e = np.array([x1 - x0, y1 - y0])
        w = np.array([x0 - x, y0 - y])
        den = d[:, 0] * -e[1] + d[:, 1] * e[0]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (w[0] * -e[1] + w[1] * e[0]) / den
            s = (d[:, 0] * w[1] - d[:, 1] * w[0]) / den
        r = np.where((np.abs(den) > 1e-12) & (t > 0) & (s >= 0) & (s <= 1) & (t < r), t, r)
    return np.where(r < RANGE_MAX, r, np.inf)


def feed(tracker, sensor, stamp, **world):
    return tracker.update(stamp, cast(sensor, **world), ANGLES[0], ANGLES[1] - ANGLES[0], RANGE_MAX, sensor)


WALL = (((-5.0, 4.0), (12.0, 4.0)),)


def test_segments_split_at_range_jumps_and_at_missing_returns():
    r = np.array([2.0, 2.01, 2.02, 5.0, 5.0, np.inf, 3.0, 3.0])
    assert segments(r, ANGLES[:8] * 0 + np.linspace(0, 0.01, 8), RANGE_MAX, 0.25) == [(0, 3), (3, 5), (6, 8)]


def test_a_crossing_mover_is_tracked_from_a_moving_robot_and_static_things_are_not():
    tracker = MoverTracker(PlannerParams())
    movers = None
    for k in range(15):
        t = 0.1 * k
        robot = (0.5 * t, 0.0, 0.05 * t)  # driving and turning: the scan's motion is not the mover's
        mover = (4.0, -1.5 + 0.8 * t, 0.25)
        movers = feed(tracker, robot, t, circles=[mover, (2.5, 1.5, 0.3)], lines=WALL)
    assert movers.shape == (1, 5)
    x, y, vx, vy, radius = movers[0]
    assert abs(x - 4.0) < 0.2 and abs(y - (-1.5 + 0.8 * 1.4)) < 0.2
    assert abs(vx) < 0.15 and abs(vy - 0.8) < 0.15
    assert 0.2 <= radius <= 0.5


def test_an_edge_hidden_behind_a_nearer_box_is_not_a_mover():
    # Driving along a wall behind a box, the wall's visible end slides along it with the robot.
    tracker = MoverTracker(PlannerParams())
    short_walls = (((2.0, 3.0), (2.8, 3.0)), ((-5.0, 4.0), (12.0, 4.0)))
    for k in range(30):
        t = 0.1 * k
        movers = feed(tracker, (0.6 * t, 0.0, 0.0), t, circles=[(2.5, 2.0, 0.3), (3.5, 1.2, 0.2)], lines=short_walls)
        assert len(movers) == 0, (k, movers)


def test_a_track_lost_for_longer_than_forget_scans_is_dropped():
    p = PlannerParams()
    tracker = MoverTracker(p)
    for k in range(6):
        feed(tracker, (0.0, 0.0, 0.0), 0.1 * k, circles=[(3.0, -1.0 + 0.1 * k, 0.25)], lines=WALL)
    assert len(tracker.movers(0.5)) == 1
    for k in range(6, 6 + p.track_forget + 1):
        assert len(feed(tracker, (0.0, 0.0, 0.0), 0.1 * k, lines=WALL)) == 0
    # Gone, not only unreported: a mover that comes back there starts a new track, confirmed anew.
    assert not [t for t in tracker.tracks if math.hypot(t.x - 3.0, t.y + 0.5) < 1.0]


def walls():
    occ = np.zeros((200, 200), np.int8)
    occ[:2, :] = occ[-2:, :] = occ[:, :2] = occ[:, -2:] = 100
    return occ


def crossing(tracked, y0, speed=0.9, radius=0.3, steps=200):
    """The robot from (1.5, 5) to (8.5, 5) in an empty 10 m room while a mover crosses its way at x = 5, going up
    from y0: the map marks the mover's cells where it is, as the mapper would; the tracked planner also gets its
    velocity. Returns whether the goal was reached and the least gap between the chassis's circles and the mover."""
    p = PlannerParams()
    planner = ClassicalPlanner(p)
    pose, goal, mover = np.array([1.5, 5.0, 0.0]), (8.5, 5.0), np.array([5.0, y0])
    planner.reset(goal)
    rows, cols = np.mgrid[0:200, 0:200]
    cx, cy = (cols + 0.5) * RES, (rows + 0.5) * RES
    v = w = 0.0
    least = math.inf
    for _ in range(steps):
        occ = walls()
        occ[np.hypot(cx - mover[0], cy - mover[1]) <= radius] = 100
        movers = np.array([[mover[0], mover[1], 0.0, speed, radius + p.track_margin]]) if tracked else None
        v, w = planner.command(tuple(pose), v, w, occ, RES, (0.0, 0.0), movers=movers)
        for _ in range(10):
            pose += [0.01 * v * math.cos(pose[2]), 0.01 * v * math.sin(pose[2]), 0.01 * w]
            mover[1] += 0.01 * speed
            least = min(least, min(math.hypot(pose[0] + d * math.cos(pose[2]) - mover[0],
                                              pose[1] + d * math.sin(pose[2]) - mover[1]) - radius
                                   for d in p.footprint_offsets))
        if math.hypot(pose[0] - goal[0], pose[1] - goal[1]) < 0.3:
            return True, least
    return False, least


def test_dwa_given_the_movers_keeps_clear_of_a_crossing_mover_that_the_plain_dwa_meets():
    footprint = PlannerParams().footprint_radius
    plain = [crossing(False, y0) for y0 in (1.0, 1.5, 2.0)]
    tracked = [crossing(True, y0) for y0 in (1.0, 1.5, 2.0)]
    assert any(least < footprint for _, least in plain), plain  # the plain planner does meet it
    for reached, least in tracked:
        assert reached and least > footprint, tracked


def test_tracker_parameters_are_checked_by_name():
    assert "track_alpha" in PlannerParams(track_alpha=1.5).validate()
    assert "track_gate" in PlannerParams(track_gate=0.0).validate()
    with pytest.raises(ValueError, match="track_confirm"):
        PlannerParams.from_dict({"track_confirm": 2.5}, "baseline.yaml")
