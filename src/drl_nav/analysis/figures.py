"""PNG figures in the spirit of thesis Figs. 4.2–4.8, from evaluate_bag's summaries:
per-episode steps, path length and time; linear and angular jerk; cumulative
reward; and a top view of every trajectory over the world."""
import math
import os
import xml.etree.ElementTree as ET

import numpy as np
from matplotlib.patches import Circle, Rectangle
from matplotlib.transforms import Affine2D

from drl_nav.analysis.bags import label
from drl_nav.common import files
from drl_nav.common.plotting import pyplot


def _pose(el):
    text = el.findtext("pose") if el is not None else None
    v = [float(x) for x in text.split()] if text else [0.0] * 6
    return v + [0.0] * (6 - len(v))


def world_footprints(sdf_path):
    """(kind, x, y, yaw, size) of every box, cylinder and sphere collision, model and link poses composed in the
    plane (upright worlds, as ours). Includes are not followed: ground planes and lights are skipped anyway."""
    shapes = []
    for model in ET.parse(sdf_path).getroot().iter("model"):
        mx, my, _, _, _, myaw = _pose(model)
        for link in model.findall("link"):
            lx, ly, _, _, _, lyaw = _pose(link)
            for col in link.findall("collision"):
                cx, cy, _, _, _, cyaw = _pose(col)
                ox, oy = lx + math.cos(lyaw) * cx - math.sin(lyaw) * cy, ly + math.sin(lyaw) * cx + math.cos(lyaw) * cy
                x = mx + math.cos(myaw) * ox - math.sin(myaw) * oy
                y = my + math.sin(myaw) * ox + math.cos(myaw) * oy
                box = col.find("geometry/box/size")
                cyl = col.find("geometry/cylinder/radius")
                if cyl is None:
                    cyl = col.find("geometry/sphere/radius")  # its footprint, as a cylinder's, is a disc
                if box is not None:
                    sx, sy, _ = (float(v) for v in box.text.split())
                    shapes.append(("box", x, y, myaw + lyaw + cyaw, (sx, sy)))
                elif cyl is not None:
                    shapes.append(("cylinder", x, y, 0.0, (float(cyl.text),)))
    return shapes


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
    ax.bar(names, [s["totals"]["mean_reward"] for s in summaries])
    ax.set(title="average cumulative reward over the episodes")
    plt.setp(ax.get_xticklabels(), rotation=20, ha="right")
    save(fig, "reward.png")

    if trajectories and world_sdf and os.path.exists(world_sdf):
        fig, ax = plt.subplots(figsize=(7, 7))
        for kind, x, y, yaw, size in world_footprints(world_sdf):
            if kind == "box":
                r = Rectangle((-size[0] / 2, -size[1] / 2), size[0], size[1], color="0.25")
                r.set_transform(Affine2D().rotate(yaw).translate(x, y) + ax.transData)
                ax.add_patch(r)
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
            "; brown: movers" if movers else ""), xlim=(-10.5, 10.5), ylim=(-10.5, 10.5))
        save(fig, "trajectories.png")
    return written
