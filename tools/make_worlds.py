#!/usr/bin/env python3
"""Writes the shipped worlds (train, train_clutter, train_doors, train_doors_near, validation, validation_open,
sparse, cluttered, validation_cluttered), the worlds with moving obstacles (train_dynamic, validation_dynamic,
validation_crowd, sparse_dynamic, crowd), those of narrow corridors and local minima (corridors, validation_corridors,
validation_traps, and train_structures and train_partitions to train in), those with obstacles below the scan
plane (train_low, validation_low, low_obstacles) and their fixed episodes.

The output is committed; run this only to change the worlds:
    /usr/bin/python3 tools/make_worlds.py worlds/

Every world is 20 x 20 m inside its walls. The 64 start/goal pairs of the
evaluation worlds are drawn with a fixed seed and kept only when a path exists
on the occupancy raster inflated by the robot radius, so all are reachable.
"""
import math
import os
import random
import sys
from collections import deque

import numpy as np

HALF = 10.0          # walls enclose [-10, 10]^2
WALL_T = 0.2         # wall thickness
WALL_H = 1.0
PARTITION_WALL = 20.0  # each wall of a sliding partition: its door may lie 9 m off the middle either way
ROBOT_RADIUS = 0.3   # same value as the simulator's robot/radius
EPISODE_CLEARANCE = 0.55  # starts and goals keep this much space to any obstacle
TRAIN_CLEARANCE = 0.6    # the randomizer keeps a re-placed box this far (beyond its circle and the robot) from them
RES = 0.05


class Shape:
    def __init__(self, name, kind, x, y, yaw, size, link_z=None):
        self.name, self.kind, self.x, self.y, self.yaw, self.size = name, kind, x, y, yaw, size
        self.link_z = link_z

    def distance(self, px, py):
        """Signed planar distance from points to the footprint (arrays)."""
        dx, dy = px - self.x, py - self.y
        if self.kind == "cylinder":
            return np.hypot(dx, dy) - self.size[0]
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        qx, qy = np.abs(lx) - self.size[0] / 2, np.abs(ly) - self.size[1] / 2
        outside = np.hypot(np.maximum(qx, 0), np.maximum(qy, 0))
        return np.where(outside > 0, outside, np.maximum(qx, qy))

    def radius(self):
        if self.kind == "cylinder":
            return self.size[0]
        return 0.5 * math.hypot(self.size[0], self.size[1])

    def sdf(self):
        h = self.size[2] if self.kind == "box" else self.size[1]
        if self.kind == "box":
            geom = "<box><size>%.3f %.3f %.3f</size></box>" % tuple(self.size)
        else:
            geom = "<cylinder><radius>%.3f</radius><length>%.3f</length></cylinder>" % tuple(self.size)
        # Model pose on the ground, link lifted by half its height: the loader must compose both, as Gazebo does.
        return f"""    <model name="{self.name}">
      <static>true</static>
      <pose>{self.x:.3f} {self.y:.3f} 0 0 0 {self.yaw:.4f}</pose>
      <link name="link">
        <pose>0 0 {h / 2:.3f} 0 0 0</pose>
        <collision name="collision"><geometry>{geom}</geometry></collision>
        <visual name="visual"><geometry>{geom}</geometry></visual>
      </link>
    </model>
"""

    def model_sdf(self, parts):
        """A static model of one link with several collisions (name, pose "x y z roll pitch yaw" in the link,
        geometry), each drawn as it collides."""
        body = "".join(f"""        <collision name="{n}"><pose>{pose}</pose><geometry>{g}</geometry></collision>
        <visual name="{n}"><pose>{pose}</pose><geometry>{g}</geometry></visual>
""" for n, pose, g in parts)
        return f"""    <model name="{self.name}">
      <static>true</static>
      <pose>{self.x:.3f} {self.y:.3f} 0 0 0 {self.yaw:.4f}</pose>
      <link name="link">
{body}      </link>
    </model>
"""


class Table(Shape):
    """A table whose top is at the robot's height: four legs, and a top from 0.335 to 0.375 m. The planar scan
    (0.32 m) passes under the top and sees only the legs; the chassis (its top plate 0.27 m up) drives under it,
    and the Velodyne on its mast (up to 0.356 m) hits its edge. Its footprint is the top's."""
    UNDERSIDE, THICKNESS, LEG_R, LEG_INSET = 0.335, 0.04, 0.025, 0.05

    def __init__(self, name, x, y, yaw, length, width):
        super().__init__(name, "box", x, y, yaw, (length, width, self.UNDERSIDE + self.THICKNESS))

    def sdf(self):
        length, width = self.size[0], self.size[1]
        top = "<box><size>%.3f %.3f %.3f</size></box>" % (length, width, self.THICKNESS)
        leg = "<cylinder><radius>%.3f</radius><length>%.3f</length></cylinder>" % (self.LEG_R, self.UNDERSIDE)
        parts = [("top", 0.0, 0.0, self.UNDERSIDE + self.THICKNESS / 2, top)]
        lx, ly = length / 2 - self.LEG_INSET, width / 2 - self.LEG_INSET
        parts += [("leg_%d" % i, sx * lx, sy * ly, self.UNDERSIDE / 2, leg)
                  for i, (sx, sy) in enumerate(((1, 1), (1, -1), (-1, 1), (-1, -1)))]
        return self.model_sdf([(n, f"{x:.3f} {y:.3f} {z:.4f} 0 0 0", g) for n, x, y, z, g in parts])


class Structure(Shape):
    """Walls that move as one model: a U-shaped trap, a dead-end pocket or a narrow corridor, for a training world
    that re-places them on every reset (the simulator moves a model's collisions rigidly). parts: (x, y, yaw,
    length) of each wall in the model's frame."""

    def __init__(self, name, x, y, yaw, parts):
        super().__init__(name, "box", x, y, yaw, (0.0, 0.0, WALL_H))
        c, s = math.cos(yaw), math.sin(yaw)
        self.parts = parts
        self.walls = [Shape("%s_%d" % (name, i), "box", x + c * px - s * py, y + s * px + c * py, yaw + pyaw,
                            (length, WALL_T, WALL_H)) for i, (px, py, pyaw, length) in enumerate(parts)]

    def distance(self, px, py):
        return np.minimum.reduce([w.distance(px, py) for w in self.walls])

    def radius(self):
        """The farthest wall corner from the model's origin, as the simulator measures a re-placed model's room."""
        return max(math.hypot(px + math.cos(pyaw) * u - math.sin(pyaw) * v, py + math.sin(pyaw) * u + math.cos(pyaw) * v)
                   for px, py, pyaw, length in self.parts for u in (-length / 2, length / 2)
                   for v in (-WALL_T / 2, WALL_T / 2))

    def sdf(self):
        return self.model_sdf([("wall_%d" % i, f"{px:.3f} {py:.3f} {WALL_H / 2:.3f} 0 0 {pyaw:.4f}",
                                "<box><size>%.3f %.3f %.3f</size></box>" % (length, WALL_T, WALL_H))
                               for i, (px, py, pyaw, length) in enumerate(self.parts)])


def partition(door, length=PARTITION_WALL):
    """Two walls in line with a door `door` wide between them at the model's origin: a partition from wall to wall
    that the simulator slides along itself, each wall so long that the door may lie anywhere in the world and the
    partition still meets the world's walls (the part beyond them is never seen)."""
    off = door / 2 + length / 2
    return [(-off, 0.0, 0.0, length), (off, 0.0, 0.0, length)]


def trap(width, depth):
    """A U open along +x: the back wall at x = -depth/2, the two sides `width` apart."""
    return [(-depth / 2, 0.0, math.pi / 2, width + WALL_T), (0.0, -width / 2, 0.0, depth),
            (0.0, width / 2, 0.0, depth)]


def corridor(gap, length):
    """Two walls `length` long, `gap` apart inside (wall face to wall face), open at both ends."""
    off = gap / 2 + WALL_T / 2
    return [(0.0, -off, 0.0, length), (0.0, off, 0.0, length)]


def pocket(gap, length):
    """A corridor closed at its -x end: a dead end as narrow as a door."""
    return corridor(gap, length) + [(-length / 2, 0.0, math.pi / 2, gap + 2 * WALL_T)]


def scatter_structures(rng, shapes, count, prefix, region, gap):
    """Adds `count` structures of the corridor worlds' kinds (thesis §1.4: narrow corridors and local minima), as
    corridor_world draws them: U-shaped traps 2.0-2.8 m wide and 1.8-2.4 m deep, dead-end pockets and corridors
    1.0-1.3 m wide, each at a random heading."""
    def make(i, x, y):
        kind = ("trap", "pocket", "corridor")[i % 3]
        if kind == "trap":
            parts = trap(rng.uniform(2.0, 2.8), rng.uniform(1.8, 2.4))
        elif kind == "pocket":
            parts = pocket(rng.uniform(1.0, 1.3), rng.uniform(2.5, 3.5))
        else:
            parts = corridor(rng.uniform(1.0, 1.3), rng.uniform(3.0, 4.5))
        return Structure(f"{prefix}_{kind}_{i}", x, y, rng.uniform(-math.pi, math.pi), parts)
    return place(rng, shapes, count, region, gap, make)


def walls():
    L = 2 * HALF + WALL_T
    o = HALF + WALL_T / 2
    return [Shape("wall_north", "box", 0, o, 0, (L, WALL_T, WALL_H)),
            Shape("wall_south", "box", 0, -o, 0, (L, WALL_T, WALL_H)),
            Shape("wall_east", "box", o, 0, math.pi / 2, (L, WALL_T, WALL_H)),
            Shape("wall_west", "box", -o, 0, math.pi / 2, (L, WALL_T, WALL_H))]


def wall(name, x0, y0, x1, y1, h=WALL_H):
    length = math.hypot(x1 - x0, y1 - y0)
    return Shape(name, "box", (x0 + x1) / 2, (y0 + y1) / 2, math.atan2(y1 - y0, x1 - x0), (length, WALL_T, h))


def clearance(shapes, x, y):
    return min(float(s.distance(np.array(x), np.array(y))) for s in shapes)


def place(rng, shapes, count, region, gap, make):
    """Adds `count` shapes made by make(index, x, y) at random points of `region`, at least `gap` apart
    (footprint to footprint)."""
    added, tries = 0, 0
    while added < count and tries < 20000:
        tries += 1
        x, y = rng.uniform(region[0], region[2]), rng.uniform(region[1], region[3])
        s = make(added, x, y)
        if clearance(shapes, x, y) - s.radius() < gap:
            continue
        shapes.append(s)
        added += 1
    return shapes


def scatter(rng, shapes, count, prefix, region, gap, size_range=(0.4, 1.0), cylinders=0.4):
    """Adds `count` boxes and cylinders."""
    def make(i, x, y):
        if rng.random() < cylinders:
            r = rng.uniform(size_range[0], size_range[1]) / 2
            return Shape(f"{prefix}_{i}", "cylinder", x, y, 0.0, (r, rng.uniform(0.5, 1.2)))
        return Shape(f"{prefix}_{i}", "box", x, y, rng.uniform(-math.pi, math.pi),
                     (rng.uniform(*size_range), rng.uniform(*size_range), rng.uniform(0.5, 1.2)))
    return place(rng, shapes, count, region, gap, make)


def scatter_low(rng, shapes, count, prefix, region, gap, steps=0.3):
    """Adds `count` obstacles below the scan plane (0.32 m): boxes 0.15-0.3 m high, and with probability `steps`
    a low step instead, a curb 1.5-3 m long and 0.12-0.2 m high. The chassis (its underside 0.07 m up) hits
    every one of them; the planar scan passes over them all."""
    def make(i, x, y):
        if rng.random() < steps:
            return Shape(f"{prefix}_{i}", "box", x, y, rng.uniform(-math.pi, math.pi),
                         (rng.uniform(1.5, 3.0), 0.3, rng.uniform(0.12, 0.2)))
        return Shape(f"{prefix}_{i}", "box", x, y, rng.uniform(-math.pi, math.pi),
                     (rng.uniform(0.3, 0.8), rng.uniform(0.3, 0.8), rng.uniform(0.15, 0.3)))
    return place(rng, shapes, count, region, gap, make)


def scatter_tables(rng, shapes, count, prefix, region, gap):
    """Adds `count` tables (Table), desks and dining tables with tops 1.2-2.0 x 0.7-1.1 m: between the legs of
    the long side lies a gap of 1.1-1.9 m, as wide as a door to the planar scan."""
    def make(i, x, y):
        return Table(f"{prefix}_{i}", x, y, rng.uniform(-math.pi, math.pi), rng.uniform(1.2, 2.0), rng.uniform(0.7, 1.1))
    return place(rng, shapes, count, region, gap, make)


def scatter_walls(rng, shapes, count, prefix, region, gap, length):
    """Adds `count` straight walls `length` long at random headings."""
    def make(i, x, y):
        return Shape(f"{prefix}_{i}", "box", x, y, rng.uniform(-math.pi, math.pi), (length, WALL_T, WALL_H))
    return place(rng, shapes, count, region, gap, make)


def free_raster(shapes, inflate, res=RES):
    n = int(round(2 * HALF / res))
    c = -HALF + res * (np.arange(n) + 0.5)
    X, Y = np.meshgrid(c, c, indexing="xy")
    d = np.full(X.shape, np.inf)
    for s in shapes:
        d = np.minimum(d, s.distance(X, Y))
    return d >= inflate


def cell(x, y):
    return int((y + HALF) / RES), int((x + HALF) / RES)


def reachable(free, a, b):
    start, goal = cell(*a), cell(*b)
    if not free[start] or not free[goal]:
        return False
    seen = np.zeros_like(free)
    seen[start] = True
    q = deque([start])
    while q:
        r, c = q.popleft()
        if (r, c) == goal:
            return True
        for dr, dc in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            nr, nc = r + dr, c + dc
            if 0 <= nr < free.shape[0] and 0 <= nc < free.shape[1] and free[nr, nc] and not seen[nr, nc]:
                seen[nr, nc] = True
                q.append((nr, nc))
    return False


def episodes(rng, shapes, count=64, min_dist=6.0, actors_at=()):
    """actors_at: (x, y) where actors stand at t = 0, which starts and goals keep EPISODE_CLEARANCE (beyond the
    actor's 0.25 m) from."""
    free = free_raster(shapes, ROBOT_RADIUS)
    out = []
    while len(out) < count:
        sx, sy = rng.uniform(-9.3, 9.3), rng.uniform(-9.3, 9.3)
        gx, gy = rng.uniform(-9.3, 9.3), rng.uniform(-9.3, 9.3)
        if math.hypot(gx - sx, gy - sy) < min_dist:
            continue
        if any(min(math.hypot(sx - ax, sy - ay), math.hypot(gx - ax, gy - ay)) < EPISODE_CLEARANCE + 0.25
               for ax, ay in actors_at):
            continue
        if clearance(shapes, sx, sy) < EPISODE_CLEARANCE or clearance(shapes, gx, gy) < EPISODE_CLEARANCE:
            continue
        if not reachable(free, (sx, sy), (gx, gy)):
            continue
        out.append(((sx, sy, rng.uniform(-math.pi, math.pi)), (gx, gy)))
    return out


def path_lengths(shapes, start, inflate=ROBOT_RADIUS, res=0.1):
    """Shortest 8-connected path length (m) from start to every cell of a raster at `res` (inf: unreachable)
    for a disc of radius `inflate`: how far an episode's robot must drive at least."""
    import heapq

    free = free_raster(shapes, inflate, res)
    n = free.shape[0]
    dist = np.full(free.shape, np.inf)
    r0, c0 = int((start[1] + HALF) / res), int((start[0] + HALF) / res)
    dist[r0, c0] = 0.0
    heap = [(0.0, r0, c0)]
    steps = [(dr, dc, res * math.hypot(dr, dc)) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if dr or dc]
    while heap:
        g, r, cc = heapq.heappop(heap)
        if g > dist[r, cc]:
            continue
        for dr, dc, w in steps:
            nr, nc = r + dr, cc + dc
            if 0 <= nr < n and 0 <= nc < n and free[nr, nc] and g + w < dist[nr, nc]:
                dist[nr, nc] = g + w
                heapq.heappush(heap, (g + w, nr, nc))
    return dist, res


def long_episodes(rng, shapes, count, max_path, min_dist=6.0):
    """Episodes as episodes() draws them, whose shortest path is also no longer than max_path (m): a robot at
    0.6 m/s covers 30 m in the 500-step limit."""
    out = []
    while len(out) < count:
        (start, goal), = episodes(rng, shapes, count=1, min_dist=min_dist)
        dist, res = path_lengths(shapes, start)
        length = dist[int((goal[1] + HALF) / res), int((goal[0] + HALF) / res)]
        if math.isfinite(length) and length <= max_path:
            out.append((start, goal))
    return out


def corridor_world(rng):
    """Narrow corridors and local minima (thesis §1.4's third condition): three partitions with one 1.0-1.3 m
    door each at alternating ends (a serpentine), and in each band one of a narrow corridor (two walls 1.0-1.3 m
    apart), a U-shaped trap open towards a random side, or a dead-end pocket, and a few boxes."""
    shapes = walls()
    for k, y in enumerate((-5.0, 0.0, 5.0)):
        w = rng.uniform(1.0, 1.3)
        side = 1 if k % 2 == 0 else -1
        x0 = side * rng.uniform(7.3, 8.3)  # the door's inner edge
        lo, hi = (x0, x0 + side * w) if side > 0 else (x0 + side * w, x0)
        shapes += [wall("partition_%d_a" % k, -10, y, lo, y), wall("partition_%d_b" % k, hi, y, 10, y)]
    for band, (ylo, yhi) in enumerate(((-10, -5), (-5, 0), (0, 5), (5, 10))):
        kind = rng.choice(["corridor", "trap", "pocket"])
        cx, cy = rng.uniform(-4.5, 4.5), (ylo + yhi) / 2
        name = "band%d_%s" % (band, kind)
        if kind == "corridor":
            gap, length = rng.uniform(1.0, 1.3), rng.uniform(5.0, 8.0)
            shapes += [wall(name + "_a", cx - length / 2, cy - gap / 2 - WALL_T / 2, cx + length / 2,
                            cy - gap / 2 - WALL_T / 2),
                       wall(name + "_b", cx - length / 2, cy + gap / 2 + WALL_T / 2, cx + length / 2,
                            cy + gap / 2 + WALL_T / 2)]
        elif kind == "trap":
            width, depth = rng.uniform(2.0, 2.8), rng.uniform(1.8, 2.4)
            opening = rng.choice([-1, 1])  # the U opens south (-1) or north (+1)
            back = cy - opening * depth / 2
            shapes += [wall(name + "_west", cx - width / 2, back, cx - width / 2, back + opening * depth),
                       wall(name + "_east", cx + width / 2, back, cx + width / 2, back + opening * depth),
                       wall(name + "_back", cx - width / 2 - WALL_T / 2, back, cx + width / 2 + WALL_T / 2, back)]
        else:
            gap, length = rng.uniform(1.0, 1.3), rng.uniform(2.5, 3.5)
            end = cx + length / 2
            shapes += [wall(name + "_a", cx - length / 2, cy - gap / 2, end, cy - gap / 2),
                       wall(name + "_b", cx - length / 2, cy + gap / 2, end, cy + gap / 2),
                       wall(name + "_end", end, cy - gap / 2 - WALL_T / 2, end, cy + gap / 2 + WALL_T / 2)]
        shapes = scatter(rng, shapes, 3, "box%d" % band, (-9, ylo + 0.8, 9, yhi - 0.8), gap=1.0,
                         size_range=(0.4, 0.8))
    return shapes


def randomizer(clearance, partitions=None):
    """The plugin that has the simulator re-place the random_box_* models on every reset, each keeping
    `clearance` (m) beyond its bounding circle and the robot's radius from the start and the goal.
    partitions: (slide, shift) (m) for the random_partition_* models, which the simulator slides along themselves
    and shifts across and turns together by a quarter turn (world.h)."""
    extra = "" if partitions is None else (
        "      <partition_prefix>random_partition</partition_prefix>\n"
        "      <partition_slide>%g</partition_slide>\n      <partition_shift>%g</partition_shift>\n" % partitions)
    what = "random_box_* models" if partitions is None else "random_box_* and random_partition_* models"
    return f"""    <!-- drl_nav re-places the {what} on every reset; Gazebo ignores this plugin. -->
    <plugin name="drl_nav_randomizer" filename="drl_nav_randomizer">
      <model_prefix>random_box</model_prefix>
      <region>-9.2 -9.2 9.2 9.2</region>
      <clearance>{clearance}</clearance>
{extra}    </plugin>
"""


def movers(count, behaviours, speed=(0.2, 1.2), size=(0.15, 0.3), shape="mixed", clearance=1.0,
           region=(-9.2, -9.2, 9.2, 9.2)):
    """The plugin that has the simulator draw `count` ("n" or "min max") moving obstacles at every reset, from the
    episode's seed (movers.h says what each element means)."""
    return f"""    <!-- drl_nav draws these moving obstacles anew at every reset; Gazebo ignores this plugin. -->
    <plugin name="drl_nav_movers" filename="drl_nav_movers">
      <count>{count}</count>
      <region>{region[0]} {region[1]} {region[2]} {region[3]}</region>
      <shape>{shape}</shape>
      <size>{size[0]} {size[1]}</size>
      <height>1.7</height>
      <speed>{speed[0]} {speed[1]}</speed>
      <behaviour>{behaviours}</behaviour>
      <clearance>{clearance}</clearance>
    </plugin>
"""


def actor(name, waypoints, radius=0.25):
    """A Gazebo actor (walk.dae, which Gazebo ships) looping along `waypoints` [(t, x, y, yaw)], with a cylinder
    collision the simulator moves with it."""
    points = "".join(f"""          <waypoint><time>{t:.2f}</time><pose>{x:.3f} {y:.3f} 0 0 0 {yaw:.4f}</pose></waypoint>
""" for t, x, y, yaw in waypoints)
    return f"""    <actor name="{name}">
      <skin><filename>walk.dae</filename></skin>
      <animation name="walking"><filename>walk.dae</filename><interpolate_x>true</interpolate_x></animation>
      <link name="link">
        <collision name="collision"><pose>0 0 0.85 0 0 0</pose>
          <geometry><cylinder><radius>{radius}</radius><length>1.7</length></cylinder></geometry></collision>
      </link>
      <script>
        <loop>true</loop>
        <delay_start>0</delay_start>
        <auto_start>true</auto_start>
        <trajectory id="0" type="walking">
{points}        </trajectory>
      </script>
    </actor>
"""


def walk(points, speed):
    """Waypoints [(t, x, y, yaw)] of a loop through `points` at `speed` m/s, turning on the spot at each."""
    out, t = [], 0.0
    loop = list(points) + [points[0]]
    for (x0, y0), (x1, y1) in zip(loop, loop[1:]):
        yaw = math.atan2(y1 - y0, x1 - x0)
        out.append((t, x0, y0, yaw))
        t += math.hypot(x1 - x0, y1 - y0) / speed
        out.append((t, x1, y1, yaw))
        t += 0.5
    return out


def write_world(path, name, shapes, comment, plugin=""):
    with open(path, "w") as f:
        f.write(f"""<?xml version="1.0"?>
<!-- {comment}
     Generated by tools/make_worlds.py; Gazebo loads it as it is. -->
<sdf version="1.6">
  <world name="{name}">
    <include><uri>model://ground_plane</uri></include>
    <include><uri>model://sun</uri></include>
{plugin}""")
        for s in shapes:
            f.write(s.sdf())
        f.write("  </world>\n</sdf>\n")


def write_training_world(out_dir, name, shapes, fixed, episode_seed, comment, plugin):
    """A training world and its 32 fixed evaluation episodes, drawn among its fixed obstacles `fixed`: the simulator
    places the movable models about them, seeded by the episode's index."""
    write_episodes(os.path.join(out_dir, name + ".episodes.yaml"),
                   episodes(random.Random(episode_seed), fixed, count=32, min_dist=3.0),
                   "32 fixed evaluation episodes of %s.sdf (movable models placed by the simulator with seed = "
                   "index)." % name)
    write_world(os.path.join(out_dir, name + ".sdf"), name, shapes, comment, plugin)


def write_validation_world(out_dir, name, shapes, episode_seed, comment):
    """A validation world and its 32 fixed episodes, all reachable."""
    write_world(os.path.join(out_dir, name + ".sdf"), name, shapes, comment)
    write_episodes(os.path.join(out_dir, name + ".episodes.yaml"),
                   episodes(random.Random(episode_seed), shapes, count=32),
                   "The 32 fixed episodes of %s.sdf, all reachable." % name)


def write_episodes(path, eps, comment):
    with open(path, "w") as f:
        f.write(f"# {comment}\n# start: [x, y, yaw] (m, m, rad); goal: [x, y] (m). Generated by tools/make_worlds.py.\n")
        for (sx, sy, syaw), (gx, gy) in eps:
            f.write(f"- {{start: [{sx:.3f}, {sy:.3f}, {syaw:.4f}], goal: [{gx:.3f}, {gy:.3f}]}}\n")


def main(out_dir):
    os.makedirs(out_dir, exist_ok=True)

    # sparse: a handful of isolated obstacles.
    rng = random.Random(11)
    sparse = scatter(rng, walls(), 8, "obstacle", (-8, -8, 8, 8), gap=2.5, size_range=(0.6, 1.4))
    write_world(os.path.join(out_dir, "sparse.sdf"), "sparse", sparse,
                "Unseen sparse evaluation world (thesis §4.2): 20 x 20 m, walled, 8 isolated obstacles.")
    write_episodes(os.path.join(out_dir, "sparse.episodes.yaml"), episodes(random.Random(21), sparse),
                   "The 64 fixed evaluation episodes of sparse.sdf, all reachable.")

    # cluttered: a partition with 1 m doors, a dead-end pocket, and many obstacles 1 m apart.
    cl = walls()
    cl += [wall("partition_a", -10, 2.5, -5.5, 2.5), wall("partition_b", -4.5, 2.5, 3.5, 2.5),
           wall("partition_c", 4.5, 2.5, 10, 2.5)]
    # Dead end: a U open to the south, 2 m wide and 3 m deep.
    cl += [wall("dead_end_west", 3.0, -7.5, 3.0, -4.5), wall("dead_end_east", 5.0, -7.5, 5.0, -4.5),
           wall("dead_end_back", 2.9, -4.5, 5.1, -4.5)]
    # A narrow slot between two long blocks.
    cl += [Shape("slot_west", "box", -6.0, -3.0, 0.0, (3.0, 0.6, 0.8)),
           Shape("slot_east", "box", -2.1, -3.0, 0.0, (3.0, 0.6, 0.8))]
    rng = random.Random(12)
    cl = scatter(rng, cl, 40, "clutter", (-9, -9, 9, 9), gap=1.0, size_range=(0.4, 0.9))
    write_world(os.path.join(out_dir, "cluttered.sdf"), "cluttered", cl,
                "Unseen cluttered evaluation world (thesis §4.3): 20 x 20 m, walled, a partition with 1 m doors,\n"
                "     a 0.9 m slot, a dead-end pocket and 40 obstacles 1 m apart.")
    write_episodes(os.path.join(out_dir, "cluttered.episodes.yaml"), episodes(random.Random(22), cl),
                   "The 64 fixed evaluation episodes of cluttered.sdf, all reachable.")

    # validation: picks each run's policy among its evaluation checkpoints, so that the two test worlds
    # never choose one. Neither of them: its own partition with two 1 m doors, a dead-end pocket and
    # 25 obstacles 1.2 m apart.
    va = walls()
    va += [wall("partition_a", -10, -1.5, -3.5, -1.5), wall("partition_b", -2.5, -1.5, 5.5, -1.5),
           wall("partition_c", 6.5, -1.5, 10, -1.5)]
    va += [wall("pocket_west", -6.0, 4.5, -6.0, 7.5), wall("pocket_east", -4.0, 4.5, -4.0, 7.5),
           wall("pocket_back", -6.1, 7.5, -3.9, 7.5)]
    rng = random.Random(14)
    va = scatter(rng, va, 25, "clutter", (-9, -9, 9, 9), gap=1.2, size_range=(0.4, 1.0))
    write_validation_world(out_dir, "validation", va, 24,
                           "Validation world: picks a run's policy among its evaluation checkpoints "
                           "(drl_nav.select), so\n     that the test worlds never do. 20 x 20 m, walled, a partition "
                           "with two 1 m doors, a dead-end\n     pocket and 25 obstacles 1.2 m apart.")

    # validation_open: the open-space driving that `sparse` asks of a policy and `validation` does not (a pick
    # there chose agents that collide in the open): its own 10 isolated obstacles, goals anywhere, near the
    # outer walls too. The pick pools both validation worlds' episodes.
    rng = random.Random(16)
    vo = scatter(rng, walls(), 10, "obstacle", (-8.5, -8.5, 8.5, 8.5), gap=2.5, size_range=(0.6, 1.4))
    write_validation_world(out_dir, "validation_open", vo, 26,
                           "Open validation world: with validation.sdf, picks a run's policy among its evaluation "
                           "checkpoints.\n     20 x 20 m, walled, 10 isolated obstacles: the open-space driving that "
                           "validation.sdf lacks.")

    # train: a few fixed structures; boxes named random_box_* are re-placed on every reset.
    tr = walls()
    tr += [wall("block_a", -6, 4, -2, 4), wall("block_b", 2, -4, 6, -4), wall("block_c", 4, 2, 4, 6),
           wall("block_d", -4, -6, -4, -2)]
    rng = random.Random(13)
    boxes = scatter(rng, list(tr), 12, "random_box", (-9, -9, 9, 9), gap=0.8, size_range=(0.5, 1.0), cylinders=0.0)
    plugin = randomizer(TRAIN_CLEARANCE)
    # Fixed evaluation episodes of the training world: reachable around the fixed walls; the
    # simulator places the boxes clear of start and goal, seeded by the episode's index.
    write_episodes(os.path.join(out_dir, "train.episodes.yaml"), episodes(random.Random(23), tr, count=32, min_dist=3.0),
                   "32 fixed evaluation episodes of train.sdf (boxes placed by the simulator with seed = index).")
    write_world(os.path.join(out_dir, "train.sdf"), "train", boxes,
                "Training world (thesis Fig. 4.1a): 20 x 20 m, walled, four fixed walls and 12 boxes\n"
                "     that the simulator re-places at random on every reset.", plugin)

    # train_clutter: the train world's fixed walls with the clutter of the test worlds re-placed on every
    # reset: 24 boxes and cylinders and six 3 m walls, so that a policy learns to go round walls and through
    # gaps, which the train world's 12 boxes rarely ask of it.
    rng = random.Random(15)
    clutter = scatter_walls(rng, list(tr), 6, "random_box_wall", (-8, -8, 8, 8), gap=1.0, length=3.0)
    clutter = scatter(rng, clutter, 24, "random_box", (-9, -9, 9, 9), gap=0.8, size_range=(0.4, 1.0), cylinders=0.3)
    write_training_world(out_dir, "train_clutter", clutter, tr, 25,
                         "Cluttered training world: train.sdf's walls and four blocks, and 24 boxes and cylinders and\n"
                         "     six 3 m walls that the simulator re-places at random on every reset.", plugin)

    # train_doors: train's walls and blocks and its 12 random boxes, split by a partition with two 1 m
    # doors, so that a policy learns to find a door and pass it. The partition runs north-south, across
    # the test worlds' east-west ones, at doors of its own.
    doors = list(tr) + [wall("partition_a", 0, -10, 0, -6.5), wall("partition_b", 0, -5.5, 0, 2.5),
                        wall("partition_c", 0, 3.5, 0, 10)]
    rng = random.Random(17)
    boxes = scatter(rng, list(doors), 12, "random_box", (-9, -9, 9, 9), gap=0.8, size_range=(0.5, 1.0), cylinders=0.0)
    # And train_doors_near: train_doors with its boxes allowed as near the starts and goals as the test worlds'
    # obstacles come (EPISODE_CLEARANCE). train_doors keeps them 0.6 m beyond their bounding circles, so a
    # box face never comes within 1.03 m of a goal (a corner 0.9 m), while half the goals of `cluttered` lie
    # within 0.8 m of an obstacle; the policies trained there stop short of goals like these, or brush the
    # obstacle. Here a face may come 0.58 m near, a corner 0.45 m.
    door_episodes = episodes(random.Random(27), doors, count=32, min_dist=3.0)
    for name, clearance, comment in (
            ("train_doors", TRAIN_CLEARANCE, "Training world with doors: train.sdf's walls and four blocks, a "
             "north-south partition with two\n     1 m doors, and 12 boxes that the simulator re-places at random on "
             "every reset."),
            ("train_doors_near", 0.15, "Training world with doors and near boxes: train_doors.sdf, its 12 boxes "
             "re-placed on every reset\n     as near the starts and goals as the test worlds' obstacles come.")):
        write_episodes(os.path.join(out_dir, f"{name}.episodes.yaml"), door_episodes,
                       f"32 fixed evaluation episodes of {name}.sdf (boxes placed by the simulator with seed = index).")
        write_world(os.path.join(out_dir, f"{name}.sdf"), name, boxes, comment, randomizer(clearance))

    dynamic_worlds(out_dir, doors, boxes, sparse)
    corridor_worlds(out_dir)
    low_worlds(out_dir, doors, boxes)
    structure_world(out_dir, tr)
    partition_world(out_dir, tr)
    cluttered_validation_world(out_dir)


def scatter_structure_kinds(rng, shapes):
    """train_structures' re-placed models among `shapes`: two each of U-shaped traps, dead-end pockets and
    1.0-1.3 m corridors, three 3 m walls and 12 boxes and cylinders."""
    shapes = scatter_structures(rng, shapes, 6, "random_box_structure", (-8, -8, 8, 8), gap=1.0)
    shapes = scatter_walls(rng, shapes, 3, "random_box_wall", (-8, -8, 8, 8), gap=1.0, length=3.0)
    return scatter(rng, shapes, 12, "random_box", (-9, -9, 9, 9), gap=0.8, size_range=(0.4, 1.0), cylinders=0.3)


def structure_world(out_dir, train_fixed):
    """train_structures: the local minima and narrow passages of the corridor worlds, for a policy to meet in
    training without any test layout: train.sdf's walls and four blocks, and re-placed on every reset two each of
    U-shaped traps, dead-end pockets and 1.0-1.3 m corridors, three 3 m walls and 12 boxes and cylinders, with
    train.sdf's clearance round the starts and goals."""
    shapes = scatter_structure_kinds(random.Random(61), list(train_fixed))
    write_training_world(out_dir, "train_structures", shapes, train_fixed, 62,
                         "Training world of local minima and narrow passages: train.sdf's walls and four blocks, and "
                         "two\n     U-shaped traps, two dead-end pockets, two 1.0-1.3 m corridors, three 3 m walls and "
                         "12 boxes\n     and cylinders that the simulator re-places at random on every reset.",
                         randomizer(TRAIN_CLEARANCE))


def partition_world(out_dir, train_fixed):
    """train_partitions: train_structures with two partitions from wall to wall, each with one 1.0-1.3 m door, that
    the simulator slides and turns on every reset: the corridor worlds' serpentine, whose door lies anywhere, so
    that a policy must search along a partition for its door instead of learning where a layout keeps it. The
    partitions lie 3.3 m either side of the middle, shifted by up to 1.7 m (never nearer each other than 3.2 m),
    each door up to 9 m from the middle along its partition."""
    rng = random.Random(71)
    parts = [Structure("random_partition_%d" % k, 0.0, y, 0.0, partition(rng.uniform(1.0, 1.3)))
             for k, y in enumerate((-3.3, 3.3))]
    shapes = scatter_structure_kinds(rng, list(train_fixed) + parts)
    write_training_world(out_dir, "train_partitions", shapes, train_fixed, 72,
                         "Training world of doors to search for: train_structures.sdf's kinds (train.sdf's walls and "
                         "four\n     blocks; two U-shaped traps, two dead-end pockets, two 1.0-1.3 m corridors, "
                         "three 3 m walls and 12\n     boxes and cylinders re-placed at random on every reset) and "
                         "two partitions from wall to wall,\n     each with one 1.0-1.3 m door, that the simulator "
                         "slides and turns on every reset.",
                         randomizer(TRAIN_CLEARANCE, partitions=(9.0, 1.7)))


def low_worlds(out_dir, doors, door_boxes):
    """Obstacles below the scan plane and table tops above it, which only the cloud state sees: a training world,
    a validation world and an unseen test world (64 episodes). The static test worlds stay as they are."""
    # train_low: train_doors_near with 8 more re-placed boxes and steps below the scan plane.
    rng = random.Random(51)
    low = scatter_low(rng, list(door_boxes), 8, "random_box_low", (-9, -9, 9, 9), gap=0.8)
    low = scatter_tables(rng, low, 4, "random_box_table", (-9, -9, 9, 9), gap=0.8)
    write_episodes(os.path.join(out_dir, "train_low.episodes.yaml"),
                   episodes(random.Random(52), doors, count=32, min_dist=3.0),
                   "32 fixed evaluation episodes of train_low.sdf (boxes placed by the simulator with seed = index).")
    write_world(os.path.join(out_dir, "train_low.sdf"), "train_low", low,
                "Training world with obstacles below and above the scan plane: train_doors_near.sdf, 8 more\n"
                "     re-placed boxes and steps 0.12-0.3 m high, which the planar scan passes over, and 4 re-placed\n"
                "     tables whose top (0.335-0.375 m) it passes under.", randomizer(0.15))
    for name, seed, count, comment in (
            ("low_obstacles", 53, 64, "Unseen test world with obstacles below and above the scan plane: 6 "
             "obstacles of the usual\n     height, 14 boxes and steps 0.12-0.3 m high and 6 tables whose top is at "
             "the robot's height."),
            ("validation_low", 54, 32, "Validation world with obstacles below the scan plane: the kind of "
             "low_obstacles, another layout.")):
        rng = random.Random(seed)
        shapes = scatter(rng, walls(), 6, "obstacle", (-8, -8, 8, 8), gap=2.0, size_range=(0.6, 1.2))
        shapes = scatter_low(rng, shapes, 14, "low", (-8.5, -8.5, 8.5, 8.5), gap=1.0)
        shapes = scatter_tables(rng, shapes, 6, "table", (-8.5, -8.5, 8.5, 8.5), gap=1.0)
        write_world(os.path.join(out_dir, name + ".sdf"), name, shapes, comment)
        write_episodes(os.path.join(out_dir, name + ".episodes.yaml"), episodes(random.Random(seed + 100), shapes,
                                                                              count=count),
                       "The %d fixed episodes of %s.sdf, all reachable." % (count, name))


def cluttered_validation_world(out_dir):
    """A validation world of `cluttered`'s kind, by its recipe (a partition from wall to wall with two 1 m doors, a
    dead-end pocket, a 0.9 m slot, 40 obstacles 1 m apart), another layout: the partition runs north-south. The
    pick's own `validation` is easier (25 obstacles 1.2 m apart, no slot) and chooses the checkpoint, so its score
    is no estimate for the cluttered kind; this one chooses nothing unless a rule says so."""
    vc = walls()
    vc += [wall("partition_a", 1.5, -10, 1.5, -6.5), wall("partition_b", 1.5, -5.5, 1.5, 3.0),
           wall("partition_c", 1.5, 4.0, 1.5, 10)]
    # Dead end: a U open to the east, 2 m wide and 3 m deep.
    vc += [wall("dead_end_south", -8.0, -6.0, -5.0, -6.0), wall("dead_end_north", -8.0, -4.0, -5.0, -4.0),
           wall("dead_end_back", -8.0, -6.1, -8.0, -3.9)]
    # A narrow slot between two long blocks, north-south.
    vc += [Shape("slot_south", "box", 6.0, 1.5, 0.0, (0.6, 3.0, 0.8)),
           Shape("slot_north", "box", 6.0, 5.4, 0.0, (0.6, 3.0, 0.8))]
    vc = scatter(random.Random(19), vc, 40, "clutter", (-9, -9, 9, 9), gap=1.0, size_range=(0.4, 0.9))
    write_validation_world(out_dir, "validation_cluttered", vc, 25,
                           "Validation world of `cluttered`'s kind, another layout: 20 x 20 m, walled, a north-south "
                           "partition\n     with two 1 m doors, a 0.9 m slot, a dead-end pocket and 40 obstacles 1 m "
                           "apart.")


def corridor_worlds(out_dir):
    """The third test condition (narrow corridors and local minima) and two validation worlds of its kind, each
    its own layout."""
    for name, seed, count, comment in (
            ("corridors", 41, 64, "Unseen test world of narrow corridors and local minima (thesis §1.4): three "
             "partitions with\n     1.0-1.3 m doors at alternating ends, and corridors, U-shaped traps and "
             "dead-end pockets."),
            ("validation_corridors", 42, 32, "Validation world of narrow corridors and local minima: the kind "
             "of `corridors`, another layout."),
            ("validation_traps", 43, 32, "Validation world of narrow corridors and local minima: the kind of "
             "`corridors`, a third layout.")):
        shapes = corridor_world(random.Random(seed))
        write_world(os.path.join(out_dir, name + ".sdf"), name, shapes, comment)
        write_episodes(os.path.join(out_dir, name + ".episodes.yaml"),
                       long_episodes(random.Random(seed + 100), shapes, count, max_path=30.0),
                       "The %d fixed episodes of %s.sdf, all reachable, none longer than 30 m by its shortest "
                       "path." % (count, name))


def dynamic_worlds(out_dir, doors, door_boxes, sparse):
    """The worlds with moving obstacles: one to train in, two to choose in, two to test in (64 episodes each,
    the movers of episode i drawn from seed i)."""
    # train_dynamic: train_doors_near (the shipped grid's training world: walls, blocks, a partition with two
    # doors, 12 boxes re-placed near starts and goals), 4 to 10 movers of every behaviour drawn at every reset,
    # and an actor walking a loop in the western half.
    loop = [(-8.0, -1.0), (-1.5, -1.0), (-1.5, -8.0), (-8.0, -8.0)]
    walker = actor("walker", walk(loop, 0.8))
    write_episodes(os.path.join(out_dir, "train_dynamic.episodes.yaml"),
                   episodes(random.Random(31), doors, count=32, min_dist=3.0, actors_at=loop[:1]),
                   "32 fixed evaluation episodes of train_dynamic.sdf (boxes and movers drawn with seed = index).")
    write_world(os.path.join(out_dir, "train_dynamic.sdf"), "train_dynamic", door_boxes,
                "Training world with moving obstacles: train_doors_near.sdf (walls, blocks, a partition with two\n"
                "     1 m doors, 12 boxes re-placed near starts and goals), 4 to 10 movers (bounce, patrol,\n"
                "     pedestrian; 0.2-1.2 m/s) drawn at every reset, and an actor walking a loop.",
                randomizer(0.15) + movers("4 10", "bounce patrol pedestrian") + walker)

    # validation_dynamic: its own 10 isolated obstacles and 6 to 10 movers of every behaviour.
    rng = random.Random(18)
    vd = scatter(rng, walls(), 10, "obstacle", (-8.5, -8.5, 8.5, 8.5), gap=2.5, size_range=(0.6, 1.4))
    write_world(os.path.join(out_dir, "validation_dynamic.sdf"), "validation_dynamic", vd,
                "Validation world with moving obstacles: choices among movers are made here (and in\n"
                "     validation_crowd), never in the test worlds. 10 isolated obstacles, 6 to 10 movers.",
                movers("6 10", "bounce patrol pedestrian"))
    write_episodes(os.path.join(out_dir, "validation_dynamic.episodes.yaml"),
                   episodes(random.Random(28), vd, count=32),
                   "The 32 fixed episodes of validation_dynamic.sdf (movers drawn with seed = index), all reachable.")

    # validation_crowd: an open hall with four pillars and 8 to 14 pedestrians.
    hall = walls() + [Shape("pillar_%d" % i, "box", x, y, 0.0, (0.8, 0.8, 2.5))
                      for i, (x, y) in enumerate([(-4.5, 4.0), (4.0, 4.5), (4.5, -4.0), (-4.0, -4.5)])]
    write_world(os.path.join(out_dir, "validation_crowd.sdf"), "validation_crowd", hall,
                "Validation hall with a crowd: four pillars and 8 to 14 pedestrian-like movers up to 1 m/s.",
                movers("8 14", "pedestrian", speed=(0.3, 1.0), size=(0.2, 0.3), shape="cylinder"))
    write_episodes(os.path.join(out_dir, "validation_crowd.episodes.yaml"),
                   episodes(random.Random(29), hall, count=32),
                   "The 32 fixed episodes of validation_crowd.sdf (movers drawn with seed = index), all reachable.")

    # sparse_dynamic (test): the sparse layout and its 64 episodes, with 8 movers of every behaviour.
    write_world(os.path.join(out_dir, "sparse_dynamic.sdf"), "sparse_dynamic", sparse,
                "Unseen test world with moving obstacles: sparse.sdf's layout and episodes, and 8 movers (bounce,\n"
                "     patrol, pedestrian; 0.2-1.2 m/s) drawn for episode i from seed i.",
                movers("8", "bounce patrol pedestrian"))
    write_episodes(os.path.join(out_dir, "sparse_dynamic.episodes.yaml"), episodes(random.Random(21), sparse),
                   "The 64 fixed evaluation episodes of sparse_dynamic.sdf: sparse.sdf's, all reachable.")

    # crowd (test): an open hall of its own (three pillars, a short wall) with 10 to 20 pedestrians up to 1 m/s
    # and two actors crossing it.
    crowd = walls() + [Shape("pillar_0", "cylinder", -3.0, 3.0, 0.0, (0.5, 2.5)),
                       Shape("pillar_1", "cylinder", 3.5, -2.5, 0.0, (0.5, 2.5)),
                       Shape("pillar_2", "cylinder", 5.0, 5.5, 0.0, (0.4, 2.5)),
                       wall("screen", -6.0, -4.0, -3.0, -4.0)]
    crossers = actor("crosser_0", walk([(-8.5, 7.5), (8.5, 7.5)], 1.0)) + \
        actor("crosser_1", walk([(0.5, -8.5), (0.5, 8.5)], 0.7))
    write_world(os.path.join(out_dir, "crowd.sdf"), "crowd", crowd,
                "Unseen test hall with a crowd: three pillars, a short wall, 10 to 20 pedestrian-like movers\n"
                "     up to 1 m/s drawn for episode i from seed i, and two actors crossing the hall.",
                movers("10 20", "pedestrian", speed=(0.3, 1.0), size=(0.2, 0.3), shape="cylinder") + crossers)
    write_episodes(os.path.join(out_dir, "crowd.episodes.yaml"), episodes(random.Random(30), crowd, actors_at=[(-8.5, 7.5), (0.5, -8.5)]),
                   "The 64 fixed evaluation episodes of crowd.sdf (movers drawn with seed = index), all reachable.")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "worlds"))
