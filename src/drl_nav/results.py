"""docs/results.md from a folder of published runs: the thesis's Tables 4.2 and 4.3 with the mean and 95 %
confidence interval across seeds, the thesis's figures beside ours, how the episodes end, goals behind walls, how
the runs were trained, one figure per metric, and statements checked against the numbers."""
import json
import math
import os

import yaml

from drl_nav.compare import METRICS, fmt, seed_statistics
from drl_nav.grid import ALGORITHMS, BASELINE, LABEL_ORDER, REWARDS, THESIS, WORLDS, cut_short, label, read_evals, \
    validation_pick
from drl_nav.metrics import difference_ci95, mean_ci95


def collect(policies):
    """Per (label, world): {seed: totals}; per run: its training facts."""
    cells, runs = {}, []
    for name in sorted(os.listdir(policies)):
        d = os.path.join(policies, name)
        if not os.path.isdir(d):
            continue
        if name == BASELINE:
            lab, seed, cfg = "A*+DWA", 0, None
        elif os.path.exists(os.path.join(d, "config.yaml")):
            with open(os.path.join(d, "config.yaml")) as f:
                cfg = yaml.safe_load(f)
            lab, seed = label(cfg["algorithm"], cfg["reward"]), int(cfg.get("seed", 0))
        else:
            continue
        facts = {"name": name, "label": lab, "seed": seed}
        for world in WORLDS:
            path = os.path.join(d, "eval_%s.json" % world)
            if os.path.exists(path):
                with open(path) as f:
                    summary = json.load(f)
                bag = summary["bags"][0]
                # Summaries from before evaluations recorded it were evaluated as the run trained.
                facts["eval_guidance"] = summary.get("guidance") or facts.get("eval_guidance")
                totals = bag["totals"]
                shortfall = cut_short(totals, world)
                if shortfall:
                    # Its means would sit beside whole evaluations' as if they were one of them.
                    raise ValueError("%s: %s; evaluate the run again (experiments evaluate --only %s)"
                                     % (d, shortfall, name))
                episodes = bag.get("episodes") or []
                if episodes and all("index" in e for e in episodes):
                    totals = dict(totals, goal_episodes=[e["index"] for e in episodes if e["outcome"] == "goal"])
                cells.setdefault((lab, world), {})[seed] = totals
                facts[world] = totals
        if cfg is not None:
            evals = read_evals(d)
            # The steps trained: a run stopped before its budget (Ctrl-C) has evaluations up to there only.
            facts["steps"] = int(evals[-1]["total_steps"]) if evals else cfg["steps"]
            facts["wall_min"] = float(evals[-1]["wall_s"]) / 60 if evals else math.nan
            ok = [r for r in evals if float(r["eval/success_rate"]) >= 0.9]
            facts["to90_min"] = float(ok[0]["wall_s"]) / 60 if ok else math.nan
            facts["to90_steps"] = int(ok[0]["total_steps"]) if ok else None
            facts["best_train"] = max((float(r["eval/success_rate"]) for r in evals), default=math.nan)
            # The evaluated agent: the validation world's pick (validation.csv), or for a run without one
            # best.pt, the last evaluation at the best success (the trainer keeps ties' later one).
            picked = validation_pick(d)
            if picked:
                facts["picked_by"] = "validation"
                facts["validation"] = float(picked["eval/success_rate"])
                # A pick on one world (before validation_open) has no per-world columns.
                facts["validation_worlds"] = [k.split("/")[0] for k in picked
                                              if k.endswith("/success_rate") and k != "eval/success_rate"] or \
                    ["validation"]
                at = [r for r in evals if r["total_steps"] == picked["total_steps"]]
            else:
                facts["picked_by"] = "training world"
                at = [r for r in evals if float(r["eval/success_rate"]) == facts["best_train"]]
            facts["best_steps"] = int(at[-1]["total_steps"]) if at else None
            facts["best_min"] = float(at[-1]["wall_s"]) / 60 if at else math.nan
            facts["hidden"] = cfg.get("hidden")
            facts["world"] = cfg.get("world")
            facts["config"] = cfg
        runs.append(facts)
    return cells, runs


def best_run(runs, lab="SAC-Dense"):
    """The run of a combination that make demo ships: most goals over both unseen worlds, then the
    sparse world's, then the lowest seed. None while no run of it has both evaluations."""
    done = [r for r in runs if r["label"] == lab and all(w in r for w in WORLDS)]
    if not done:
        return None
    return max(done, key=lambda r: (sum(r[w]["goal"] for w in WORLDS), r["sparse"]["goal"], -r["seed"]))["name"]


# The tables' rows: each algorithm with its rewards dense first, then the baseline.
def rows_for(cells, world, keys=None):
    rows = []
    for lab in LABEL_ORDER:
        runs = cells.get((lab, world))
        if not runs:
            continue
        row = dict(seed_statistics(runs), label=lab, goal=mean_ci95([t["goal"] for t in runs.values()]))
        row["per_seed"] = [runs[s]["goal"] for s in sorted(runs)]
        rows.append(row)
    return rows


def world_table(rows, world):
    head = ("| Algorithm | Seeds | Successful episodes (of 64) | Success rate (%) | Thesis | Steps | Path length (m) "
            "| Time (s) | Linear jerk (m/s³) | Angular jerk (rad/s³) | Cumulative reward |")
    lines = [head, "|" + "---|" * 11]
    for r in rows:
        thesis = THESIS[world].get(r["label"])
        lines.append("| %s | %d | %s (%s) | %s | %s | %s |" % (
            r["label"], r["seeds"], fmt(*r["goal"]), ", ".join(str(g) for g in r["per_seed"]),
            fmt(*r["success_rate"]), "%d/64" % thesis if thesis is not None else "—",
            " | ".join(fmt(*r[k]) for k, _, _ in METRICS[1:])))
    return "\n".join(lines)


def grid_differences(cells, other, world):
    """(label, per-seed successes here, there, difference of the means, half-width of its Welch 95 % interval)
    of each combination either grid holds in world; nan where a side has too few seeds."""
    for lab in LABEL_ORDER:
        sides = [grid.get((lab, world)) or {} for grid in (cells, other)]
        if any(sides):
            goals = [[runs[s]["goal"] for s in sorted(runs)] for runs in sides]
            yield (lab, *goals, *difference_ci95(*goals))


def grids_table(cells, other, names, world):
    """Successes per combination in two grids beside the thesis's, and the difference of their means."""
    lines = ["| Algorithm | Thesis | `%s/` | `%s/` | Difference (95 %% CI) |" % names, "|---|---|---|---|---|"]
    for lab, here, there, diff, half in grid_differences(cells, other, world):
        shown = ["%s (%s)" % (fmt(*mean_ci95(g)), ", ".join(map(str, g))) if g else "—" for g in (here, there)]
        thesis = THESIS[world].get(lab)
        lines.append("| %s | %s | %s | %s | %s |" % (
            lab, "%d/64" % thesis if thesis is not None else "—", shown[0], shown[1],
            "—" if math.isnan(diff) else ("%+.2f" % diff) + ("" if math.isnan(half) else " ± %.2f" % half)))
    return "\n".join(lines)


def outcomes_table(cells):
    """How the episodes end, mean over seeds: a policy that times out (circles, creeps) fails otherwise than
    one that collides, and the success tables cannot tell them apart."""
    lines = ["| Algorithm | " + " | ".join("%s: goal / collision / timeout" % w.capitalize() for w in WORLDS) + " |",
             "|---|" + "---|" * len(WORLDS)]
    labels = list(dict.fromkeys(r["label"] for w in WORLDS for r in rows_for(cells, w)))
    for lab in labels:
        parts = []
        for w in WORLDS:
            runs = cells.get((lab, w))
            if not runs or any("collision" not in t or "timeout" not in t for t in runs.values()):
                parts.append("—")
                continue
            parts.append(" / ".join("%.1f" % (sum(t[k] for t in runs.values()) / len(runs))
                                    for k in ("goal", "collision", "timeout")))
        lines.append("| %s | %s |" % (lab, " | ".join(parts)))
    return "\n".join(lines)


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
    from drl_nav.env import load_episodes
    from drl_nav.figures import world_footprints

    walls = [b for b in world_footprints(world_sdf) if b[0] == "box" and max(b[4]) >= min_wall]
    episodes = load_episodes(episodes_file)
    blocked = {i for i, (start, goal) in enumerate(episodes)
               if any(_segment_crosses_box(start[:2], goal, w) for w in walls)}
    return blocked, len(episodes)


def behind_walls_table(cells, blocked):
    """Successes split by whether the goal is behind a wall; blocked: {world: (indices, episodes)}, worlds
    without such episodes left out. None when no world has any."""
    worlds = [w for w in WORLDS if w in blocked and blocked[w][0]]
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
            if lab != "A*+DWA":
                learned[w] += 1
                lower[w] += means[0] / sizes[w][0] < means[1] / max(sizes[w][1], 1)
        lines.append("| %s | %s |" % (lab, " | ".join(parts)))
    lines.append("")
    for w in worlds:
        lines.append("%s: %d of %d learned combinations reach a smaller share of the goals behind a wall than of "
                     "the others." % (w.capitalize(), lower[w], learned[w]))
    return "\n".join(lines)


def validation_text(runs):
    """What the runs' picks were judged on: the grid's one validation world, or the two pooled."""
    sets = sorted({tuple(f["validation_worlds"]) for f in runs if f.get("picked_by") == "validation"})
    if sets in ([], [("validation",)]):
        return "the 32 episodes of the `validation` world"
    said = ["the " + " and ".join("`%s`" % w for w in ws) + (" worlds, pooled" if len(ws) > 1 else " world")
            for ws in sets]
    return " or, for some runs, ".join(said) + " (32 episodes per world)"


def flatten(cfg, prefix=""):
    """{"rewards/dense/smooth": 0.5, ...}: a nested config as one level of slash-joined keys."""
    out = {}
    for key, value in cfg.items():
        if isinstance(value, dict):
            out.update(flatten(value, prefix + key + "/"))
        else:
            out[prefix + key] = value
    return out


# What tells one grid's training from another's, in the order the report says it.
METHOD_KEYS = (("world", "training world `%s`"), ("steps", "%s environment steps"), ("hidden", "hidden layers %s"),
               ("batch_size", "batch %s"), ("lr", "learning rate %s"),
               ("env/max_steps", "episodes of at most %s steps"))
PER_RUN_KEYS = ("algorithm", "reward", "seed")


def method_text(runs, shipped_rewards=None):
    """How the runs were trained, from their config.yaml: the settings they share, the ones they do not, and
    the reward coefficients that differ from shipped_rewards (config/rewards.yaml's, when given)."""
    configs = []
    for f in runs:
        if f.get("config"):
            c = dict({"guidance": "direct", "env/initial_action": "zero"}, **flatten(f["config"]))
            # What the run trained, not the budget its config asked for (a run stopped early, or resumed further).
            c.update(steps=f["steps"], eval_guidance=f.get("eval_guidance") or c["guidance"])
            configs.append(c)
    if not configs:
        return None
    keys = sorted({k for c in configs for k in c} - set(PER_RUN_KEYS))
    shared = {k: configs[0].get(k) for k in keys if all(c.get(k) == configs[0].get(k) for c in configs)}

    def shown(value):
        if isinstance(value, list):
            return " × ".join(map(str, value))
        return "{:,}".format(value) if isinstance(value, int) else value

    said = [text % shown(shared[k]) for k, text in METHOD_KEYS if k in shared]
    lines = ["%d runs, each with %s." % (len(configs), ", ".join(said))]
    guides = (shared.get("guidance"), shared.get("eval_guidance"))
    plan = "a point on the global plan over the mapper's grid (`guidance: path`, README)"
    if guides == ("direct", "direct"):
        lines.append("The goal in the state is the true goal, as in the thesis.")
    elif guides == ("path", "path"):
        lines.append("The goal in the state is %s, in training and in evaluation; the thesis gives the policy the "
                     "true goal." % plan)
    elif guides == ("direct", "path"):
        lines.append("The runs trained with the true goal in the state, as in the thesis, and were evaluated with "
                     "%s in its place." % plan)
    if shared.get("env/initial_action") == "rest":
        lines.append("Every episode starts with the state's previous action at (−1, 0), the action that stands the "
                     "robot (`env/initial_action: rest`), instead of (0, 0) (`zero`, the default, as in the "
                     "DRL-robot-navigation code), which reads as 0.5 m/s straight on while the robot stands.")
    if shipped_rewards is not None:
        ours = flatten(shipped_rewards, "rewards/")
        changed = ["`%s` %s (`config/rewards.yaml`: %s)" % (k[len("rewards/"):], shared[k], ours.get(k, "none"))
                   for k in sorted(shared) if k.startswith("rewards/") and shared[k] != ours.get(k)]
        some_differ = any(k.startswith("rewards/") and k not in shared for k in keys)
        lines.append(("Reward coefficients the runs share" if some_differ else "Reward coefficients") +
                     ": those of `config/rewards.yaml`" +
                     (" except %s." % ", ".join(changed) if changed else "."))
    differing = []
    for k in keys:
        if k in shared:
            continue
        counts = {}
        for c in configs:
            counts[str(c.get(k, "none"))] = counts.get(str(c.get(k, "none")), 0) + 1
        differing.append("`%s` (%s)" % (k, ", ".join("%s in %d" % kv for kv in sorted(counts.items()))))
    if differing:
        lines.append("Not the same in every run: %s." % "; ".join(differing))
    return " ".join(lines)


def runs_table(runs):
    lines = ["| Run | Steps | Training wall time (min) | First ≥ 90 % on the training world | Best there | "
             "Evaluated agent from | Picked by | Sparse | Cluttered |", "|---|---|---|---|---|---|---|---|---|"]
    for f in runs:
        if "steps" not in f:
            continue
        to90 = "%.1f min (%dk steps)" % (f["to90_min"], f["to90_steps"] // 1000) if f["to90_steps"] else "never"
        best = "%.1f min (%dk steps)" % (f["best_min"], f["best_steps"] // 1000) if f["best_steps"] else "—"
        picked = ("validation (%.0f %%)" % (100 * f["validation"]) if f["picked_by"] == "validation"
                  else f["picked_by"])
        lines.append("| %s | %d | %.1f | %s | %.0f %% | %s | %s | %s | %s |" % (
            f["name"], f["steps"], f["wall_min"], to90, 100 * f["best_train"], best, picked,
            "%d/64" % f["sparse"]["goal"] if "sparse" in f else "—",
            "%d/64" % f["cluttered"]["goal"] if "cluttered" in f else "—"))
    return "\n".join(lines)


def figures(cells, out_dir):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    os.makedirs(out_dir, exist_ok=True)
    written = []
    for key, title, scale in METRICS:
        fig, ax = plt.subplots(figsize=(9, 3.8))
        width = 0.4
        labels = [r["label"] for r in rows_for(cells, WORLDS[0])]
        for w in rows_for(cells, WORLDS[1]):
            if w["label"] not in labels:
                labels.append(w["label"])
        x = np.arange(len(labels))
        for i, world in enumerate(WORLDS):
            by = {r["label"]: r for r in rows_for(cells, world)}
            means = [by[lab][key][0] if lab in by else np.nan for lab in labels]
            errs = [0.0 if lab not in by or math.isnan(by[lab][key][1]) else by[lab][key][1] for lab in labels]
            ax.bar(x + (i - 0.5) * width, means, width, yerr=errs, capsize=3, label=world)
            for lab_i, lab in enumerate(labels):  # each seed as a dot over its bar
                if lab in by:
                    seeds = cells[(lab, world)]
                    ax.plot([x[lab_i] + (i - 0.5) * width] * len(seeds), [scale * t[key] for t in seeds.values()],
                            "k.", ms=3)
        ax.set_xticks(x)
        ax.set_xticklabels(labels, fontsize=7, rotation=20)
        ax.set(title=title + ": mean over seeds, 95 % CI, dots per seed")
        ax.legend(fontsize=7)
        fig.tight_layout()
        name = "results_%s.png" % key
        fig.savefig(os.path.join(out_dir, name), dpi=80)
        plt.close(fig)
        written.append(name)
    return written


def report(policies, out_md, notes=None, worlds_dir=None, title=None, shipped_rewards=None, compare=None):
    """worlds_dir: where <world>.sdf and <world>.episodes.yaml lie, for the table of goals behind walls
    (left out without it). title: the heading of a report on runs other than the grid's (a pilot), which
    says nothing of `make results` or of the policy `make demo` runs. shipped_rewards: config/rewards.yaml's
    coefficients, which the runs' own are compared with. compare: other policies folders (grids trained
    otherwise; one folder or a list), each in a section of its own that sets its successes beside these. The
    figures go to a folder named as out_md."""
    cells, runs = collect(policies)
    fig_dir = os.path.splitext(out_md)[0]
    names = figures(cells, fig_dir) if cells else []
    rel = os.path.relpath(fig_dir, os.path.dirname(out_md))
    command = "`rosrun drl_nav experiments report`" if title else \
        "`make results` (`rosrun drl_nav experiments report`)"
    parts = ["# " + (title or "Results: nine algorithm × reward combinations and a classical baseline"),
             "",
             "Generated by %s from the committed run directories "
             "in `%s/`; nothing here is typed by hand except the notes at the end. Each cell is the mean over seeds "
             "± the half-width of a 95 %% confidence interval (Student t; none with one seed, and with two the "
             "factor t = 12.7 makes it wide); the per-seed successes follow in brackets. Steps, path length, "
             "time, jerk and reward are means over all 64 episodes of a run (failed ones included), then over seeds. "
             "The thesis column is its single run (Tables 4.2 and 4.3)."
             % (command, os.path.basename(os.path.normpath(policies))), ""]
    for world, table in (("sparse", "4.2"), ("cluttered", "4.3")):
        rows = rows_for(cells, world)
        parts += ["## %s world (thesis Table %s)" % (world.capitalize(), table), ""]
        parts += [world_table(rows, world) if rows else "No evaluations yet.", ""]
    compared = []
    for folder in [compare] if isinstance(compare, str) else list(compare or ()):
        other, _ = collect(folder)
        folders = tuple(os.path.basename(os.path.normpath(d)) for d in (policies, folder))
        compared.append((folders[1], other))
        parts += ["## Beside the grid in `%s/`" % folders[1], "",
                  "Successful episodes of 64, mean over seeds ± 95 %% CI (per seed in brackets), here and in the runs "
                  "of `%s/`, trained otherwise (its own report says how). The difference is this grid's mean minus "
                  "that one's, with a 95 %% interval from Welch's t (unequal variances): where it excludes 0, the "
                  "grids differ at the 5 %% level." % folders[1], ""]
        for world in WORLDS:
            parts += ["**%s**" % world.capitalize(), "", grids_table(cells, other, folders, world), ""]
    if cells:
        parts += ["## How the episodes end", "", "Episodes of 64 per world, mean over seeds.", "",
                  outcomes_table(cells), ""]
    blocked = {w: goals_behind_walls(os.path.join(worlds_dir, w + ".sdf"),
                                     os.path.join(worlds_dir, w + ".episodes.yaml")) for w in WORLDS} \
        if worlds_dir else {}
    walls = behind_walls_table(cells, blocked) if cells else None
    if walls:
        parts += ["## Goals behind a wall", "",
                  "Successes, mean over seeds (per seed in brackets), on the episodes whose straight line from "
                  "start to goal crosses a wall (a box at least 3.5 m long: in `cluttered` a segment of the "
                  "partition; `sparse` has none inside), and on the others. The policy's state holds the goal's "
                  "bearing and 21 sector minima but no memory, so a goal behind a wall asks it to find a door it "
                  "may not see.", "", walls, ""]
    method = method_text(runs, shipped_rewards)
    if method:
        parts += ["## How the runs were trained", "", method, ""]
    parts += ["## Runs", "", runs_table(runs), "",
              "Wall time is the trainer's, summed over resumed sessions, on the 2-core development machine "
              "(evaluations of the training world included). Picked by validation: the evaluated agent is the one of "
              "the run's evaluations (every 10k steps, from 50k on) with the best success on %s "
              "(`validate.launch`), neither test world; by the training world: `best.pt`, the "
              "best of those evaluations. Its time is the training time to the numbers in the tables above."
              % validation_text(runs), ""]
    if names:
        parts += ["## Figures", ""] + ["![%s](%s/%s)" % (n, rel, n) for n in names] + [""]
    parts += findings(cells, compared)
    demo = best_run(runs) if not title else None
    if demo:
        parts += ["- `make demo` and `evaluate.launch` use %s, the SAC-Dense seed with the most goals over both "
                  "worlds." % demo]
    if notes and os.path.exists(notes):
        with open(notes) as f:
            parts += ["", f.read().rstrip()]
    text = "\n".join(parts) + "\n"
    tmp = out_md + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, out_md)
    return text


def findings(cells, compared=()):
    """Statements checked against the numbers, so that they stay true when the runs change. compared: (folder
    name, cells) of each grid trained otherwise, which each world's combinations are held against."""
    out = ["## What the numbers say", ""]
    for world, goal in (("sparse", 64), ("cluttered", 56)):
        runs = cells.get(("SAC-Dense", world))
        if runs:
            m, h = mean_ci95([t["goal"] for t in runs.values()])
            out.append("- SAC-Dense, %s: %.1f/64 in the mean over %d seeds (thesis %d/64): the goal %s." % (
                world, m, len(runs), goal, "is met" if m >= goal else "is **not** met"))
    for world in WORLDS:
        rows = [r for r in rows_for(cells, world) if r["label"] != "A*+DWA"]
        if len(rows) < 2:
            out.append("- %s: %s learned combination evaluated so far; the comparison of success and jerk "
                       "across combinations waits for more." % (world.capitalize(), "one" if rows else "no"))
        else:
            best = max(rows, key=lambda r: r["success_rate"][0])
            out.append("- %s: highest success %s (%.1f %%)." % (world.capitalize(), best["label"],
                                                                 best["success_rate"][0]))
            # A policy that seldom reaches its goal and spends its episodes turning slowly scores a low
            # jerk too: the thesis's smoothness claim is judged among those that reach half their goals.
            for pool, which in ((rows, "all learned combinations"),
                                ([r for r in rows if r["success_rate"][0] >= 50], "those with ≥ 50 % success")):
                if len(pool) < 2:
                    out.append("  - Jerk among %s: fewer than two, no verdict." % which)
                    continue
                lin = min(pool, key=lambda r: r["mean_linear_jerk"][0])
                ang = min(pool, key=lambda r: r["mean_angular_jerk"][0])
                out.append("  - Jerk among %s (%d): lowest linear %s (%.2f m/s³), lowest angular %s (%.1f rad/s³): "
                           "the thesis's claim that SAC-Dense is the smoothest %s." % (
                               which, len(pool), lin["label"], lin["mean_linear_jerk"][0], ang["label"],
                               ang["mean_angular_jerk"][0],
                               "holds" if lin["label"] == ang["label"] == "SAC-Dense" else "does not hold"))
            out += against_thesis(rows, world)
            out += reward_ranking(rows, world)
        for folder, other in compared:
            out += against_grid(cells, folder, other, world)
        base = [r for r in rows_for(cells, world) if r["label"] == "A*+DWA"]
        if base:
            b = base[0]
            out.append("- %s, classical A*+DWA: %.0f/64, linear jerk %.2f m/s³, angular jerk %.1f rad/s³." % (
                world.capitalize(), b["goal"][0], b["mean_linear_jerk"][0], b["mean_angular_jerk"][0]))
    return out


def reward_ranking(rows, world):
    """Per algorithm with all three rewards evaluated: the rewards ordered by our mean successes, beside the
    thesis's order, and for how many algorithms the dense reward leads."""
    by = {r["label"]: r["goal"][0] for r in rows}
    parts, leads, thesis_leads = [], 0, 0
    for algorithm in ALGORITHMS:
        labs = [label(algorithm, reward) for reward in REWARDS]
        if not all(lab in by for lab in labs):
            continue
        ours = sorted(labs, key=lambda lab: -by[lab])
        theirs = sorted(labs, key=lambda lab: -THESIS[world][lab])
        dense = label(algorithm, "dense")
        leads += by[dense] >= max(by[lab] for lab in labs)
        thesis_leads += THESIS[world][dense] >= max(THESIS[world][lab] for lab in labs)
        parts.append("%s %s (thesis %s)" % (
            algorithm.upper(), ", ".join("%s %.1f" % (lab.split("-")[1], by[lab]) for lab in ours),
            ", ".join("%s %d" % (lab.split("-")[1], THESIS[world][lab]) for lab in theirs)))
    if not parts:
        return []
    return ["  - Rewards by mean successes: %s. The dense reward has the most successes (alone or tied) for %d of "
            "%d algorithms here, for %d in the thesis." % ("; ".join(parts), leads, len(parts), thesis_leads)]


def against_grid(cells, folder, other, world):
    """Each combination both grids hold, by the difference of their mean successes, and where Welch's interval
    of that difference excludes 0: with three seeds a side, only large differences do."""
    higher, lower, same, apart = [], [], [], []
    for lab, here, there, diff, half in grid_differences(cells, other, world):
        if lab == "A*+DWA" or not here or not there:
            continue
        (higher if diff > 0 else lower if diff < 0 else same).append("%s %+.1f" % (lab, diff))
        if not math.isnan(half) and abs(diff) > half:
            apart.append("%s (%+.1f ± %.1f)" % (lab, diff, half))
    if not higher and not lower and not same:
        return []
    listed = ["%s in %d%s" % (word, len(labs), " (%s)" % ", ".join(labs) if labs else "")
              for word, labs in (("more", higher), ("fewer", lower), ("as many", same))]
    return ["- %s, against `%s/` (difference of mean successes): %s; the difference's 95 %% interval excludes 0 "
            "for %s." % (world.capitalize(), folder, ", ".join(listed), ", ".join(apart) or "none")]


def against_thesis(rows, world):
    """Our mean beside the thesis's single run, and where seeds allow, whether its figure falls outside our
    95 % interval: a single run of the thesis is one draw from a spread it never measured."""
    above, below, outside, inside = [], [], [], []
    for r in rows:
        thesis = THESIS[world].get(r["label"])
        if thesis is None:
            continue
        m, h = r["goal"]
        (above if m >= thesis else below).append("%s %.1f vs %d" % (r["label"], m, thesis))
        if not math.isnan(h):
            (outside if abs(m - thesis) > h else inside).append("%s (%.1f ± %.1f vs %d)" % (r["label"], m, h, thesis))
    if not above and not below:
        return []
    out = ["  - Against the thesis (our mean successes vs its run): at or above it in %d of %d%s; below in %d%s." % (
        len(above), len(above) + len(below), " (%s)" % ", ".join(above) if above else "", len(below),
        " (%s)" % ", ".join(below) if below else "")]
    if outside or inside:
        out.append("  - With several seeds, the thesis's figure lies outside our 95 %% interval (our mean differs from "
                   "it at the 5 %% level) for %s; inside it (no evidence of a difference) for %s." % (
                       ", ".join(outside) or "none", ", ".join(inside) or "none"))
    return out
