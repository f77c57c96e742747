"""PNG figures in the spirit of thesis Figs. 4.2–4.8, from evaluate_bag's summaries:
per-episode steps, path length and time; linear and angular jerk; cumulative
reward; and a top view of every trajectory over the world."""
import copy
import functools
import json
import os
import subprocess

import numpy as np
from matplotlib.collections import PolyCollection
from matplotlib.patches import Circle, Rectangle
from matplotlib.transforms import Affine2D

from drl_nav.analysis.bags import label
from drl_nav.common import files
from drl_nav.common.paths import executable
from drl_nav.common.plotting import pyplot


def world_obstacles(sdf_path):
    """The world's obstacles in the plane as the simulator reads them (rosrun drl_nav world_footprint: includes,
    nested models, meshes and all), and their bounds [xmin, ymin, xmax, ymax]; an OSError naming the world when
    it cannot be read."""
    st = os.stat(sdf_path)
    return copy.deepcopy(_read_world(os.path.realpath(sdf_path), st.st_mtime_ns, st.st_size))


# A report asks for each test world several times (walls, heights, the top views), and each read starts the tool
# and parses every mesh; keyed on the file's time and size so that a world rewritten in the same process is read
# again. The callers get copies, so none can change what another is given.
@functools.lru_cache(maxsize=32)
def _read_world(sdf_path, mtime_ns, size):
    p = subprocess.run([executable("world_footprint"), sdf_path], capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        raise OSError("%s: %s" % (sdf_path, p.stderr.strip()))
    out = json.loads(p.stdout)
    return out["obstacles"], out["bounds"]


def world_footprints(sdf_path):
    """(kind, x, y, yaw, size) of every obstacle: a box's (sx, sy), a cylinder's or a sphere's (radius,), a mesh's
    triangles projected onto the floor, [[x1, y1, x2, y2, x3, y3], ...] (x, y and yaw 0)."""
    return footprints(world_obstacles(sdf_path)[0])


def footprints(obstacles):
    return [(o["kind"], 0.0, 0.0, 0.0, o["triangles"]) if o["kind"] == "mesh" else
            (o["kind"], o["x"], o["y"], o["yaw"], tuple(o["size"])) for o in obstacles]


def view_limits(bounds, trajectories, margin=0.5):
    """The top view's extent: the obstacles' bounds and every path, with a margin."""
    xs = [p for t in trajectories for p in t.path[:, 0]] + [bounds[0], bounds[2]]
    ys = [p for t in trajectories for p in t.path[:, 1]] + [bounds[1], bounds[3]]
    xs, ys = [v for v in xs if np.isfinite(v)], [v for v in ys if np.isfinite(v)]
    return {"xlim": (min(xs) - margin, max(xs) + margin), "ylim": (min(ys) - margin, max(ys) + margin)}


def write_figures(summaries, out_dir, trajectories=None, world_sdf=None):
    plt = pyplot()

    written = []

    def save(fig, name):
        path = os.path.join(out_dir, name)
        fig.tight_layout()
        with files.atomic_path(path, suffix=".png") as tmp:
            fig.savefig(tmp, dpi=90)
        plt.close(fig)
        written.append(path)

    def per_episode(metrics, titles, name):
        fig, axes = plt.subplots(1, len(metrics), figsize=(5 * len(metrics), 3.6))
        for ax, key, title in zip(np.atleast_1d(axes), metrics, titles):
            for s in summaries:
                eps = s["episodes"]
                ax.plot([e["index"] for e in eps], [e[key] for e in eps], ".-", label=label(s), lw=0.8)
            ax.set(title=title, xlabel="episode")
        np.atleast_1d(axes)[0].legend(fontsize=7)
        save(fig, name)

    per_episode(["steps", "path_length", "time"], ["steps", "path length (m)", "time (s)"], "steps_path_time.png")
    per_episode(["linear_jerk", "angular_jerk"], ["mean |linear jerk| (m/s³)", "mean |angular jerk| (rad/s³)"],
                "jerk.png")
    fig, ax = plt.subplots(figsize=(6, 3.6))
    names = [label(s) for s in summaries]
    x = np.arange(len(names))
    own = [s["totals"].get("mean_own_reward", np.nan) for s in summaries]
    if np.all(np.isnan(own)):
        ax.bar(x, [s["totals"]["mean_reward"] for s in summaries])
    else:  # beside the yardstick, each policy's own training reward
        ax.bar(x - 0.2, [s["totals"]["mean_reward"] for s in summaries], 0.4, label="the evaluator's reward")
        ax.bar(x + 0.2, own, 0.4, label="its own training reward")
        ax.legend(fontsize=7)
    ax.set_xticks(x)
    ax.set_xticklabels(names)
    ax.set(title="average cumulative reward over the episodes")
    plt.setp(ax.get_xticklabels(), rotation=20, ha="right")
    save(fig, "reward.png")

    if trajectories and world_sdf and os.path.exists(world_sdf):
        fig, ax = plt.subplots(figsize=(7, 7))
        obstacles, bounds = world_obstacles(world_sdf)  # one run of the tool for the shapes and the view
        for kind, x, y, yaw, size in footprints(obstacles):
            if kind == "box":
                r = Rectangle((-size[0] / 2, -size[1] / 2), size[0], size[1], color="0.25")
                r.set_transform(Affine2D().rotate(yaw).translate(x, y) + ax.transData)
                ax.add_patch(r)
            elif kind == "mesh":
                ax.add_collection(PolyCollection([np.reshape(t, (3, 2)) for t in size], color="0.25", lw=0.2))
            else:
                ax.add_patch(Circle((x, y), size[0], color="0.25"))
        colours = {"goal": "tab:green", "collision": "tab:red", "timeout": "tab:orange"}
        movers = any(t.movers for t in trajectories)
        for t in trajectories:  # the movers' paths first, faint, under the robot's
            for path in t.movers.values():
                ax.plot(path[:, 0], path[:, 1], lw=0.4, color="tab:brown", alpha=0.35)
        for t in trajectories:
            ax.plot(t.path[:, 0], t.path[:, 1], lw=0.8, color=colours.get(t.outcome, "tab:blue"))
            ax.plot(*t.start, "k.", ms=3)
            ax.plot(*t.goal, "x", color="tab:purple", ms=4)
        ax.set_aspect("equal")
        ax.set(title="all trajectories (green: goal, red: collision, orange: timeout%s)" % (
            "; brown: movers" if movers else ""), **view_limits(bounds, trajectories))
        save(fig, "trajectories.png")
    return written
