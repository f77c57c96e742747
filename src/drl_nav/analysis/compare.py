"""One table and one figure per metric across runs (algorithms x rewards x
seeds): the mean over seeds with a 95 % confidence interval, from the
summary.json files that evaluate_bag writes."""
import json
import math
import os
from collections import defaultdict

from drl_nav.analysis.metrics import mean_ci95
from drl_nav.common import files
from drl_nav.common.names import BASELINES, label
from drl_nav.common.plotting import pyplot
from drl_nav.common.rundir import CONFIG, RunDir

METRICS = [("success_rate", "Success rate (%)", 100.0), ("mean_steps", "Steps", 1.0),
           ("mean_path_length", "Path length (m)", 1.0), ("mean_time", "Time (s)", 1.0),
           ("mean_linear_jerk", "Linear jerk (m/s³)", 1.0), ("mean_angular_jerk", "Angular jerk (rad/s³)", 1.0),
           ("mean_reward", "Cumulative reward", 1.0), ("mean_own_reward", "Own training reward", 1.0)]


def run_identity(bag_summary):
    """(algorithm-reward, world, seed) from the policy's run directory, else from the file names."""
    eps = bag_summary["episodes"]
    world = eps[0]["world"] if eps else "?"
    policy = eps[0]["policy"] if eps else ""
    if policy in BASELINES:  # the classical baseline is deterministic: one "seed"
        return BASELINES[policy], world, 0
    run = RunDir.of_policy(policy)
    if policy and run.exists(CONFIG):
        c = run.config()
        return label(c["algorithm"], c["reward"]), world, c.get("seed", 0)
    name = os.path.basename(os.path.dirname(policy)) or os.path.splitext(os.path.basename(bag_summary["bag"]))[0]
    return name, world, name


def compare(summary_files):
    groups = defaultdict(dict)  # (label, world) -> seed -> totals
    for path in summary_files:
        with open(path) as f:
            for bag in json.load(f)["bags"]:
                label, world, seed = run_identity(bag)
                groups[(label, world)][seed] = bag["totals"]
    return [dict(seed_statistics(runs), label=label, world=world) for (label, world), runs in sorted(groups.items())]


def seed_statistics(runs):
    """{seed: totals} -> seeds and (mean, 95 % CI half-width) of each metric across them."""
    row = {"seeds": len(runs)}
    for key, _, scale in METRICS:
        # A run evaluated before the evaluator summed its own training reward has none: nan (shown as —) unless
        # every seed has it, so that no mean is of some seeds only.
        values = [scale * t[key] for t in runs.values() if key in t]
        row[key] = mean_ci95(values) if len(values) == len(runs) else (math.nan, math.nan)
    return row


def fmt(mean, half):
    if math.isnan(mean):
        return "—"
    return "%.2f" % mean if math.isnan(half) else "%.2f ± %.2f" % (mean, half)


def write(rows, out_dir):
    plt = pyplot()

    os.makedirs(out_dir, exist_ok=True)
    head = "| Algorithm | World | Seeds | " + " | ".join(title for _, title, _ in METRICS) + " |"
    lines = [head, "|" + "---|" * (3 + len(METRICS))]
    for r in rows:
        lines.append("| %s | %s | %d | %s |" % (r["label"], r["world"], r["seeds"],
                                               " | ".join(fmt(*r[k]) for k, _, _ in METRICS)))
    table = "\n".join(lines) + "\n\nMean over seeds ± half-width of the 95 % confidence interval (Student t).\n"
    files.write_text(os.path.join(out_dir, "comparison.md"), table)
    files.write_json(os.path.join(out_dir, "comparison.json"), rows)
    for key, title, _ in METRICS:
        if all(math.isnan(r[key][0]) for r in rows):
            continue  # the own training reward, of bags from before the evaluator summed it
        fig, ax = plt.subplots(figsize=(7, 3.8))
        names = ["%s\n%s" % (r["label"], r["world"]) for r in rows]
        means = [r[key][0] for r in rows]
        errs = [0.0 if math.isnan(r[key][1]) else r[key][1] for r in rows]
        ax.bar(names, means, yerr=errs, capsize=4)
        ax.set(title=title + " (mean, 95 % CI across seeds)")
        plt.setp(ax.get_xticklabels(), fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, "compare_%s.png" % key), dpi=80)
        plt.close(fig)
    return table
