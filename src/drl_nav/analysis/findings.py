"""The report's statements, each checked against the numbers, so that they stay true when the runs change."""
import math

from drl_nav.analysis.collect import rows_for
from drl_nav.analysis.metrics import mean_ci95
from drl_nav.analysis.tables import grid_differences
from drl_nav.analysis.thesis import THESIS
from drl_nav.common.episodes import episode_count
from drl_nav.common.names import ALGORITHMS, BASELINE_LABEL, BASELINE_LABELS, REWARDS, WORLDS, label


def findings(cells, compared=(), worlds=WORLDS):
    """Statements checked against the numbers, so that they stay true when the runs change. compared: (folder
    name, cells) of each grid trained otherwise, which each world's combinations are held against."""
    out = ["## What the numbers say", ""]
    for world, goal in (("sparse", 64), ("cluttered", 56)):
        runs = cells.get(("SAC-Dense", world))
        if runs:
            m, h = mean_ci95([t["goal"] for t in runs.values()])
            out.append("- SAC-Dense, %s: %.1f/64 in the mean over %d seeds (thesis %d/64): the goal %s." % (
                world, m, len(runs), goal, "is met" if m >= goal else "is **not** met"))
    for world in worlds:
        rows = [r for r in rows_for(cells, world) if r["label"] not in BASELINE_LABELS]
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
        base = [r for r in rows_for(cells, world) if r["label"] == BASELINE_LABEL]
        if base:
            b = base[0]
            out.append("- %s, classical A*+DWA: %.0f/%d, linear jerk %.2f m/s³, angular jerk %.1f rad/s³." % (
                world.capitalize(), b["goal"][0], episode_count(world), b["mean_linear_jerk"][0],
                b["mean_angular_jerk"][0]))
    return out


def reward_ranking(rows, world):
    """Per algorithm with all three rewards evaluated: the rewards ordered by our mean successes, beside the
    thesis's order, and for how many algorithms the dense reward leads."""
    by = {r["label"]: r["goal"][0] for r in rows}
    parts, leads, thesis_leads = [], 0, 0
    if world not in THESIS:
        return []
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
        if lab in BASELINE_LABELS or not here or not there:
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
        thesis = THESIS.get(world, {}).get(r["label"])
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
