"""Goals behind a wall: the episodes whose straight line from start to goal crosses one, and the successes on
them beside the others'; and goals beyond partitions: the successes by how many partitions (walls across the world,
with doors) lie between start and goal."""
import math

from drl_nav.analysis.collect import rows_for
from drl_nav.analysis.figures import world_footprints, world_obstacles
from drl_nav.common.episodes import load_episodes
from drl_nav.common.names import BASELINE_LABELS, LABEL_ORDER


def _segment_crosses_box(p0, p1, box):
    """Liang-Barsky clipping of the segment p0-p1 against a box footprint (kind, x, y, yaw, (sx, sy))."""
    _, bx, by, yaw, (sx, sy) = box
    c, s = math.cos(yaw), math.sin(yaw)

    def local(p):
        dx, dy = p[0] - bx, p[1] - by
        return c * dx + s * dy, -s * dx + c * dy

    (u0, v0), (u1, v1) = local(p0), local(p1)
    t0, t1 = 0.0, 1.0
    for start, delta, half in ((u0, u1 - u0, sx / 2), (v0, v1 - v0, sy / 2)):
        for q, r in ((-delta, start + half), (delta, half - start)):
            if q == 0:
                if r < 0:
                    return False
                continue
            t = r / q
            if q < 0:
                t0 = max(t0, t)
            else:
                t1 = min(t1, t)
            if t0 > t1:
                return False
    return True


def goals_behind_walls(world_sdf, episodes_file, min_wall=3.5):
    """(indices of the episodes whose straight line from start to goal crosses a wall, episode count).
    A wall is a box at least min_wall long (in our worlds the outer walls and the partitions' segments; the
    pocket's walls and the obstacles are shorter): steering at such a goal runs into it."""
    walls = [b for b in world_footprints(world_sdf) if b[0] == "box" and max(b[4]) >= min_wall]
    episodes = load_episodes(episodes_file)
    blocked = {i for i, (start, goal) in enumerate(episodes)
               if any(_segment_crosses_box(start[:2], goal, w) for w in walls)}
    return blocked, len(episodes)


def behind_walls_table(cells, blocked):
    """Successes split by whether the goal is behind a wall; blocked: {world: (indices, episodes)}, worlds
    without such episodes left out. None when no world has any."""
    worlds = [w for w in blocked if blocked[w][0]]
    if not worlds:
        return None
    # Episodes behind a wall and the others, per world.
    sizes = {w: (len(blocked[w][0]), blocked[w][1] - len(blocked[w][0])) for w in worlds}
    lines = ["| Algorithm |" + "".join(" %s: goal behind a wall (of %d) | %s: the others (of %d) |"
                                       % (w.capitalize(), sizes[w][0], w.capitalize(), sizes[w][1])
                                       for w in worlds),
             "|---|" + "---|---|" * len(worlds)]
    lower = {w: 0 for w in worlds}  # learned combinations with a smaller share of the goals behind walls
    learned = {w: 0 for w in worlds}
    for lab in dict.fromkeys(r["label"] for w in worlds for r in rows_for(cells, w)):
        parts = []
        for w in worlds:
            runs = cells.get((lab, w), {})
            seeds = [runs[s]["goal_episodes"] for s in sorted(runs) if "goal_episodes" in runs[s]]
            if not seeds or len(seeds) < len(runs):
                parts += ["—", "—"]
                continue
            means = []
            for behind in (True, False):
                counts = [sum((i in blocked[w][0]) == behind for i in goals) for goals in seeds]
                means.append(sum(counts) / len(counts))
                parts.append("%.1f (%s)" % (means[-1], ", ".join(str(c) for c in counts)))
            if lab not in BASELINE_LABELS:
                learned[w] += 1
                lower[w] += means[0] / sizes[w][0] < means[1] / max(sizes[w][1], 1)
        lines.append("| %s | %s |" % (lab, " | ".join(parts)))
    lines.append("")
    for w in worlds:
        lines.append("%s: %d of %d learned combinations reach a smaller share of the goals behind a wall than of "
                     "the others." % (w.capitalize(), lower[w], learned[w]))
    return "\n".join(lines)


PARTITION = "partition"  # how tools/make_worlds.py names a partition's walls: partition_<segment> or _<k>_<segment>


def partition_lines(world_sdf, prefix=PARTITION):
    """{partition: (x, y, dx, dy)}, a point on its line and the line's direction, for each partition of the world:
    the boxes named <prefix>[_<k>]_<segment> are the segments of one wall across the world, with its doors
    between them, and share its line."""
    lines = {}
    for o in world_obstacles(world_sdf)[0]:
        model = o["name"].split("::")[0]
        group = model.rsplit("_", 1)[0]
        if o["kind"] != "box" or not model.startswith(prefix + "_") or group in lines:
            continue
        sx, sy = o["size"]
        yaw = o["yaw"] if sx >= sy else o["yaw"] + math.pi / 2  # along the segment's long side
        lines[group] = (o["x"], o["y"], math.cos(yaw), math.sin(yaw))
    return lines


def partitions_between(world_sdf, episodes_file, prefix=PARTITION):
    """How many partitions lie between each episode's start and its goal (their lines separate the two): the doors
    a path must find, however it runs. None when the world has no partition."""
    lines = partition_lines(world_sdf, prefix)
    if not lines:
        return None

    def side(p, line):
        x, y, dx, dy = line
        return dx * (p[1] - y) - dy * (p[0] - x) > 0.0

    return [sum(side(start[:2], ln) != side(goal, ln) for ln in lines.values())
            for start, goal in load_episodes(episodes_file)]


def beyond_partitions_table(groups, crossed):
    """Successes by the number of partitions between start and goal, mean over seeds (per seed in brackets).
    groups: [(suffix, cells)], this grid's first ("" as suffix), then each grid set beside it; crossed: {world:
    partitions_between}, worlds without a partition left out. None when no world has one or none was evaluated
    with its goals named."""
    worlds = [w for w, c in crossed.items() if c and max(c) > 0]
    columns = [(w, k, sum(n == k for n in crossed[w])) for w in worlds for k in sorted(set(crossed[w]))]
    lines = ["| Algorithm |" + "".join(" %s: %d (of %d) |" % (w.capitalize(), k, size) for w, k, size in columns),
             "|---|" + "---|" * len(columns)]
    filled = False
    for suffix, cells in groups:
        for lab in LABEL_ORDER:
            parts, any_world = [], False
            for w, k, _ in columns:
                runs = cells.get((lab, w), {})
                seeds = [runs[s]["goal_episodes"] for s in sorted(runs) if "goal_episodes" in runs[s]]
                if not seeds or len(seeds) < len(runs):
                    parts.append("—")
                    continue
                any_world = True
                counts = [sum(crossed[w][i] == k for i in goals) for goals in seeds]
                parts.append("%.1f (%s)" % (sum(counts) / len(counts), ", ".join(str(c) for c in counts)))
            if any_world:
                filled = True
                lines.append("| %s%s | %s |" % (lab, suffix, " | ".join(parts)))
    return "\n".join(lines) if worlds and filled else None
