"""What the collisions hit, by height: in a world with obstacles below the planar scan (low boxes, steps) or above
it (table tops), how many collisions end on each kind, so that a report says where reading the cloud pays."""
from drl_nav.analysis.figures import world_obstacles
from drl_nav.common.names import LABEL_ORDER

# m: the planar scan's height above the ground (config/sim.yaml lidar/mount_z): what the scan state, the shipped
# policies and the scan's costmap see in.
SCAN_PLANE = 0.32
BELOW, ABOVE, ACROSS = "below the scan plane", "above the scan plane", "across the scan plane"


def obstacle_heights(world_sdf, scan=SCAN_PLANE):
    """{collision name ("model::link::collision"): BELOW, ABOVE or ACROSS} for the world's obstacles, by their
    extent above the ground as the simulator reads them."""
    kinds = {}
    for o in world_obstacles(world_sdf)[0]:
        zmin, zmax = o["z"]
        kinds[o["name"]] = BELOW if zmax < scan else (ABOVE if zmin > scan else ACROSS)
    return kinds


def collision_heights_table(groups, kinds, episodes):
    """Collisions per kind of obstacle, mean over seeds (per seed in brackets), for the worlds of `kinds` ({world:
    obstacle_heights}) that have an obstacle below or above the scan plane. groups: [(suffix, cells)], this grid's
    cells first ("" as suffix), then each grid set beside it. None when no such world was evaluated with the
    collisions named (evaluations from before evaluate_bag kept them)."""
    worlds = [w for w, k in kinds.items() if set(k.values()) - {ACROSS}]
    lines = ["| Algorithm |" + "".join(" %s: %s |" % (w.capitalize(), kind) for w in worlds
                                       for kind in (BELOW, ABOVE, ACROSS)),
             "|---|" + "---|---|---|" * len(worlds)]
    filled = False
    for suffix, cells in groups:
        for lab in LABEL_ORDER:
            parts, any_world = [], False
            for w in worlds:
                runs = cells.get((lab, w), {})
                seeds = [runs[s]["collisions_with"] for s in sorted(runs) if "collisions_with" in runs[s]]
                if not seeds or len(seeds) < len(runs):
                    parts += ["—"] * 3
                    continue
                any_world = True
                # A mover or anything the file does not hold stands in the scan plane: the movers are all tall.
                for kind in (BELOW, ABOVE, ACROSS):
                    counts = [sum(kinds[w].get(name, ACROSS) == kind for name in names) for names in seeds]
                    parts.append("%.1f (%s)" % (sum(counts) / len(counts), ", ".join(str(c) for c in counts)))
            if any_world:
                filled = True
                lines.append("| %s%s | %s |" % (lab, suffix, " | ".join(parts)))
    if not worlds or not filled:
        return None
    return "\n".join(lines) + "\n\nCollisions of %s episodes." % episodes
