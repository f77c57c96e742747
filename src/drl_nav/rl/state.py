"""The policies' state (thesis §3.1) from any range sensor: the simulator computes its 21 sectors itself
(Lidar::sectorMinima); a robot's LaserScan or PointCloud2 comes with another angular range, resolution and mount,
and is brought onto the same sectors here, so that a policy sees on the robot what it saw in training.

A sector is the azimuth interval the simulator's scan samples of that sector cover in base_link: the 360 samples
across the front 180 degrees split into 21 groups as numpy.array_split splits them, each group reaching half a
sample's step beyond its first and last sample. A sector holds the nearest return that falls in it, measured
horizontally from base_link (where the simulator's sensor stands); a sector with no return, or one the sensor
does not cover at all, reads the lidar's range, as a no-return does in the simulator."""
import math

import numpy as np

SECTORS, LIDAR_RANGE, DISTANCE_SCALE = 21, 10.0, 10.0
# The simulator's scan (config/sim.yaml: lidar/samples, lidar/horizontal_fov) that the sectors are defined on.
SCAN_SAMPLES, SCAN_FOV = 360, math.pi


def heading_eq3(delta):
    """Thesis eq. 3: the heading error brought into [-pi, pi] and divided by pi."""
    if delta > math.pi:
        delta -= 2 * math.pi
    elif delta < -math.pi:
        delta += 2 * math.pi
    return delta / math.pi


def build_state(sectors, goal_distance, heading_error, prev_action):
    """The 25 numbers the networks take: sectors / lidar range, goal distance / 10 m (at most 3), eq. 3's
    heading, the previous action in [-1, 1]^2."""
    return np.concatenate([np.minimum(np.asarray(sectors, np.float32), LIDAR_RANGE) / LIDAR_RANGE,
                           [min(goal_distance / DISTANCE_SCALE, 3.0), heading_eq3(heading_error)],
                           np.asarray(prev_action, np.float32)]).astype(np.float32)


def sector_edges(sectors=SECTORS, samples=SCAN_SAMPLES, fov=SCAN_FOV):
    """The sectors+1 azimuth boundaries (rad, base_link, increasing) of the simulator's sectors."""
    azimuth = -0.5 * fov + fov * np.arange(samples) / (samples - 1)
    half = 0.5 * fov / (samples - 1)
    groups = np.array_split(np.arange(samples), sectors)
    return np.array([azimuth[g[0]] - half for g in groups] + [azimuth[groups[-1][-1]] + half])


class SectorRule:
    """Sector minima of returns given as base_link azimuths and horizontal distances."""

    def __init__(self, sectors=SECTORS, max_range=LIDAR_RANGE):
        self.edges = sector_edges(sectors)
        self.sectors, self.max_range = sectors, float(max_range)

    def index(self, azimuth):
        """The sector of each azimuth, -1 for one outside the front 180 degrees."""
        i = np.searchsorted(self.edges, np.asarray(azimuth, np.float64), side="right") - 1
        return np.where((i >= 0) & (i < self.sectors), i, -1)

    def minima(self, azimuth, distance):
        """Per sector the nearest finite distance that falls in it, the lidar's range where none does."""
        azimuth, distance = np.asarray(azimuth, np.float64), np.asarray(distance, np.float64)
        i = self.index(azimuth)
        keep = (i >= 0) & np.isfinite(distance)
        out = np.full(self.sectors, self.max_range)
        np.minimum.at(out, i[keep], distance[keep])
        return np.minimum(out, self.max_range).astype(np.float32)

    def uncovered(self, azimuth):
        """The sectors no beam direction falls in: they always read the lidar's range."""
        return sorted(set(range(self.sectors)) - set(self.index(azimuth).tolist()))


def to_base(points, rotation, translation):
    """Points (n, 3) of a sensor frame in base_link, given the sensor's pose there (3x3 rotation, translation)."""
    return np.asarray(points, np.float64) @ np.asarray(rotation, np.float64).T + np.asarray(translation, np.float64)


def scan_points(ranges, angle_min, angle_increment, range_min, range_max):
    """A LaserScan's returns as sensor-frame points (n, 3), and the count of readings that were not numbers.
    REP 117: +inf and readings past range_max are no return (dropped); -inf and readings below range_min are
    something too close to measure, kept at range_min, since the safety layer must see them."""
    r = np.asarray(ranges, np.float64)
    a = angle_min + angle_increment * np.arange(r.size)
    nan = int(np.isnan(r).sum())
    r = np.where(r < range_min, range_min, r)
    keep = np.isfinite(r) & (r <= range_max)
    r, a = r[keep], a[keep]
    return np.stack([r * np.cos(a), r * np.sin(a), np.zeros_like(r)], axis=1), nan


def beam_azimuths(angle_min, angle_increment, count, rotation):
    """base_link azimuths of a scan's beam directions: which sectors the sensor covers at all."""
    a = angle_min + angle_increment * np.arange(count)
    d = np.stack([np.cos(a), np.sin(a), np.zeros_like(a)], axis=1) @ np.asarray(rotation, np.float64).T
    return np.arctan2(d[:, 1], d[:, 0])


def ground_plane(points_base, base_height=0.0, reach=6.0, tilt=0.45, tolerance=0.03, tries=40):
    """(a, b, c) of the ground z = a x + b y + c in base_link, found among the cloud's own returns.

    base_link's z is no measure of height once the robot pitches: braking tips the chassis forward by a degree or
    two, and the ground 6 m ahead then lies 0.2 m "above" a level base_link, a wall of phantom obstacles across
    every sector (tf's odom -> base_link is planar; the simulator's own state, which knows the true pose, does not
    see them). The ground is the plane that most of the near, low returns lie on: RANSAC over the returns within
    `reach` m that a tilt of up to `tilt` rad could put on the floor, refined by least squares on its inliers;
    the level floor (0, 0, -base_height) where too few returns are low."""
    level = np.array([0.0, 0.0, -base_height])
    d = np.hypot(points_base[:, 0], points_base[:, 1])
    low = points_base[(d < reach) & (np.abs(points_base[:, 2] + base_height) < 0.05 + d * math.tan(tilt))]
    if len(low) < 30:
        return level
    rng = np.random.default_rng(0)  # fixed: the same cloud gives the same state
    design = np.c_[low[:, 0], low[:, 1], np.ones(len(low))]
    best, best_count = level, int((np.abs(design @ level - low[:, 2]) < tolerance).sum())
    for _ in range(tries):
        pick = rng.choice(len(low), 3, replace=False)
        try:
            plane = np.linalg.solve(design[pick], low[pick, 2])
        except np.linalg.LinAlgError:  # three points in a line
            continue
        if abs(plane[0]) > math.tan(tilt) or abs(plane[1]) > math.tan(tilt):
            continue
        count = int((np.abs(design @ plane - low[:, 2]) < tolerance).sum())
        if count > best_count:
            best, best_count = plane, count
    inliers = np.abs(design @ best - low[:, 2]) < tolerance
    if inliers.sum() >= 3:
        best = np.linalg.lstsq(design[inliers], low[inliers, 2], rcond=None)[0]
    return best


def band(points_base, floor, top, base_height=0.0, ground=None):
    """The points whose height above the ground lies in [floor, top]: the cloud state's rule, the
    DRL-robot-navigation code's nearest point above a floor threshold, capped at the robot's height, which it
    drives under. ground: (a, b, c) of the ground plane in base_link (ground_plane()); None: level, base_height
    below base_link."""
    a, b, c = (0.0, 0.0, -base_height) if ground is None else ground
    z = points_base[:, 2] - (a * points_base[:, 0] + b * points_base[:, 1] + c)
    return points_base[(z >= floor) & (z <= top)]


def planar(points_base):
    """(azimuth, horizontal distance) of base_link points."""
    return np.arctan2(points_base[:, 1], points_base[:, 0]), np.hypot(points_base[:, 0], points_base[:, 1])
