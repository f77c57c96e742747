"""Movers tracked in the planar scan, for the velocity-aware baseline (evaluate.launch policy:=astar_dwa_tracked):
what a classical stack adds to DWA among people (a leg or object tracker feeding predicted positions to the local
planner, as spencer_people_tracking or the social layers of costmap_2d do).

Each scan is cut into segments where consecutive returns jump apart; a segment no wider than a mover, not cut
short by the field of view and not partly hidden behind a nearer return, is an object candidate. Candidates are
matched to the tracks of earlier scans by nearest predicted position, and each track's velocity is filtered
(an alpha-beta filter). A track that has been seen `confirm` times and moves faster than `min_speed` is a mover,
predicted at constant velocity. The policies have none of this: no memory of earlier scans, no motion model.

No ROS: a scan comes in as its ranges and angles with the sensor's pose in the map frame, so the tracker is
tested on scans made by hand."""
import math
from dataclasses import dataclass

import numpy as np


@dataclass
class Track:
    x: float
    y: float
    vx: float
    vy: float
    radius: float
    stamp: float
    hits: int = 1
    missed: int = 0

    def predict(self, stamp):
        dt = stamp - self.stamp
        return self.x + self.vx * dt, self.y + self.vy * dt

    @property
    def speed(self):
        return math.hypot(self.vx, self.vy)


def segments(ranges, angles, range_max, gap):
    """Index ranges [i, j) of runs of consecutive finite returns (below range_max) whose neighbours lie closer than
    `gap` (m) to each other."""
    r = np.asarray(ranges, dtype=float)
    valid = np.isfinite(r) & (r < range_max) & (r > 0)
    xy = np.stack([r * np.cos(angles), r * np.sin(angles)], axis=1)
    out, start = [], None
    for i in range(len(r)):
        if not valid[i]:
            if start is not None:
                out.append((start, i))
            start = None
            continue
        if start is not None and np.hypot(*(xy[i] - xy[i - 1])) > gap:
            out.append((start, i))
            start = None
        if start is None:
            start = i
    if start is not None:
        out.append((start, len(r)))
    return out


class MoverTracker:
    """Scans in, movers out: (x, y, vx, vy, radius) in the map frame, predicted to the latest scan's stamp."""

    def __init__(self, params):
        self.p = params
        self.reset()

    def reset(self):
        self.tracks = []

    def candidates(self, ranges, angle_min, angle_increment, range_max, sensor_pose):
        """(x, y, radius) in the map frame of each segment that may be a whole mover."""
        p = self.p
        r = np.asarray(ranges, dtype=float)
        angles = angle_min + angle_increment * np.arange(len(r))
        sx, sy, syaw = sensor_pose
        out = []
        for i, j in segments(r, angles, range_max, p.track_gap):
            # Cut short by the edge of the field of view, or hidden in part behind a nearer return: its visible
            # part slides along it as the robot moves, which would read as motion.
            if i == 0 or j == len(r):
                continue
            if (math.isfinite(r[i - 1]) and r[i - 1] < r[i]) or (math.isfinite(r[j]) and r[j] < r[j - 1]):
                continue
            a, rr = angles[i:j] + syaw, r[i:j]
            px, py = sx + rr * np.cos(a), sy + rr * np.sin(a)
            width = math.hypot(px[-1] - px[0], py[-1] - py[0])
            if width > p.track_max_width:
                continue
            radius = max(0.5 * width, p.track_min_radius)
            cx, cy = float(px.mean()), float(py.mean())
            # The returns lie on the side facing the sensor: the centre is about half a radius behind them.
            d = math.hypot(cx - sx, cy - sy) or 1.0
            out.append((cx + 0.5 * radius * (cx - sx) / d, cy + 0.5 * radius * (cy - sy) / d, radius))
        return out

    def update(self, stamp, ranges, angle_min, angle_increment, range_max, sensor_pose):
        """Takes one scan (stamp in s, the sensor's pose (x, y, yaw) in the map frame); returns the movers as an
        (n, 5) array of x, y, vx, vy, radius."""
        p = self.p
        found = self.candidates(ranges, angle_min, angle_increment, range_max, sensor_pose)
        predicted = [t.predict(stamp) for t in self.tracks]
        pairs = sorted((math.hypot(c[0] - q[0], c[1] - q[1]), ti, ci)
                       for ti, q in enumerate(predicted) for ci, c in enumerate(found))
        used_t, used_c = set(), set()
        for dist, ti, ci in pairs:  # greedy nearest neighbour within the gate
            if dist > p.track_gate or ti in used_t or ci in used_c:
                continue
            used_t.add(ti)
            used_c.add(ci)
            self._correct(self.tracks[ti], predicted[ti], found[ci], stamp)
        for ti, t in enumerate(self.tracks):
            if ti not in used_t:
                t.missed += 1
        self.tracks = [t for t in self.tracks if t.missed <= p.track_forget]
        for ci, c in enumerate(found):
            if ci not in used_c:
                self.tracks.append(Track(c[0], c[1], 0.0, 0.0, c[2], stamp))
        return self.movers(stamp)

    def _correct(self, t, predicted, c, stamp):
        p, dt = self.p, stamp - t.stamp
        if dt <= 0:
            return
        rx, ry = c[0] - predicted[0], c[1] - predicted[1]
        t.x, t.y = predicted[0] + p.track_alpha * rx, predicted[1] + p.track_alpha * ry
        t.vx, t.vy = t.vx + p.track_beta * rx / dt, t.vy + p.track_beta * ry / dt
        if t.speed > p.track_max_speed:  # a wrong match, not a mover: start its velocity afresh
            t.vx = t.vy = 0.0
            t.hits = 0
        t.radius = max(t.radius, c[2]) if t.hits < p.track_confirm else 0.8 * t.radius + 0.2 * c[2]
        t.stamp, t.hits, t.missed = stamp, t.hits + 1, 0

    def movers(self, stamp):
        p = self.p
        rows = []
        for t in self.tracks:
            if t.hits >= p.track_confirm and t.speed >= p.track_min_speed and t.missed == 0:
                x, y = t.predict(stamp)
                rows.append((x, y, t.vx, t.vy, t.radius + p.track_margin))
        return np.array(rows, dtype=float).reshape(-1, 5)
