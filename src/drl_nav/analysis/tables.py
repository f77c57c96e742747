"""The report's tables, each from what drl_nav.analysis.collect gathered."""
import math

from drl_nav.analysis.collect import rows_for
from drl_nav.analysis.compare import METRICS, fmt
from drl_nav.analysis.metrics import difference_ci95, mean_ci95
from drl_nav.analysis.thesis import THESIS
from drl_nav.common.episodes import episode_count
from drl_nav.common.names import LABEL_ORDER, WORLDS


def episodes_of(worlds):
    """The worlds' episode count as the report's prose gives it: "64" for the test worlds, "32" for the validation
    worlds a pilot is scored on, "32 or 64" where a report holds both."""
    return " or ".join(str(n) for n in sorted({episode_count(w) for w in worlds}))


def world_table(rows, world):
    head = ("| Algorithm | Seeds | Successful episodes (of %d) | Success rate (%%) | Thesis | Steps "
            "| Path length (m) | Time (s) | Linear jerk (m/s³) | Angular jerk (rad/s³) | Cumulative reward "
            "| Own training reward |" % episode_count(world))
    lines = [head, "|" + "---|" * 12]
    for r in rows:
        thesis = THESIS.get(world, {}).get(r["label"])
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
        thesis = THESIS.get(world, {}).get(lab)
        lines.append("| %s | %s | %s | %s | %s |" % (
            lab, "%d/64" % thesis if thesis is not None else "—", shown[0], shown[1],
            "—" if math.isnan(diff) else ("%+.2f" % diff) + ("" if math.isnan(half) else " ± %.2f" % half)))
    return "\n".join(lines)


def outcomes_table(cells, worlds=WORLDS):
    """How the episodes end, mean over seeds: a policy that times out (circles, creeps) fails otherwise than
    one that collides, and the success tables cannot tell them apart."""
    lines = ["| Algorithm | " + " | ".join("%s: goal / collision / timeout" % w.capitalize() for w in worlds) + " |",
             "|---|" + "---|" * len(worlds)]
    labels = list(dict.fromkeys(r["label"] for w in worlds for r in rows_for(cells, w)))
    for lab in labels:
        parts = []
        for w in worlds:
            runs = cells.get((lab, w))
            if not runs or any("collision" not in t or "timeout" not in t for t in runs.values()):
                parts.append("—")
                continue
            parts.append(" / ".join("%.1f" % (sum(t[k] for t in runs.values()) / len(runs))
                                    for k in ("goal", "collision", "timeout")))
        lines.append("| %s | %s |" % (lab, " | ".join(parts)))
    return "\n".join(lines)


def runs_table(runs, worlds=WORLDS):
    lines = ["| Run | Steps | Training wall time (min) | First ≥ 90 % on the training world | Best there | "
             "Evaluated agent from | Picked by | " + " | ".join(w.capitalize() for w in worlds) + " |",
             "|---|---|---|---|---|---|---|" + "---|" * len(worlds)]
    for f in runs:
        if "steps" not in f:
            continue
        to90 = "%.1f min (%dk steps)" % (f["to90_min"], f["to90_steps"] // 1000) if f["to90_steps"] else "never"
        best = "%.1f min (%dk steps)" % (f["best_min"], f["best_steps"] // 1000) if f["best_steps"] else "—"
        picked = ("validation (%.0f %%)" % (100 * f["validation"]) if f["picked_by"] == "validation"
                  else f["picked_by"])
        lines.append("| %s | %d | %.1f | %s | %.0f %% | %s | %s | %s |" % (
            f["name"], f["steps"], f["wall_min"], to90, 100 * f["best_train"], best, picked,
            " | ".join("%d/%d" % (f[w]["goal"], episode_count(w)) if w in f else "—" for w in worlds)))
    return "\n".join(lines)
