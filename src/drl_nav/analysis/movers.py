"""The report among moving obstacles: how each combination meets the movers (collisions with them and with the
static world, the closest approach, the time near one), and the thesis's claim that a learned policy beats the
classical planner where the world moves, judged for SAC-Dense (the thesis's method, named before any test) with
a 95 % interval, the other combinations beside it."""
import math

import numpy as np
from scipy.stats import t as student_t

from drl_nav.analysis.collect import rows_for
from drl_nav.analysis.compare import fmt
from drl_nav.analysis.metrics import mean_ci95
from drl_nav.common.episodes import episode_count
from drl_nav.common.names import BASELINE_LABEL, BASELINE_LABELS, TRACKED_LABEL

CLAIMED = "SAC-Dense"


def _among(cells, world):
    """(label, {seed: totals}) of the combinations evaluated among movers in world."""
    return [(r["label"], cells[(r["label"], world)]) for r in rows_for(cells, world)
            if all("mean_min_mover_distance" in t for t in cells[(r["label"], world)].values())]


def movers_text(cells, world):
    """The table of how the episodes met the movers, mean over seeds ± 95 % CI; None where no combination was
    evaluated among movers in world."""
    among = _among(cells, world)
    if not among:
        return None
    lines = ["Among the movers (mean over seeds ± 95 % CI): collisions with a mover and with the static world "
             "(of 64), the closest approach to a mover (the gap from a 0.3 m disc round the robot to a mover's "
             "footprint: the episodes' minima, their mean and the smallest; a collision reads slightly below 0, "
             "the chassis being smaller than the disc), and the time spent within 0.5 m of one.", "",
             "| Algorithm | Seeds | Collisions with movers | Collisions with the static world | Closest approach, "
             "mean (m) | Closest approach, smallest (m) | Time within 0.5 m (s) |", "|---|---|---|---|---|---|---|"]
    for lab, runs in among:
        stats = [mean_ci95([t[k] for t in runs.values()]) for k in
                 ("collision_moving", "collision_static", "mean_min_mover_distance", "min_mover_distance",
                  "mean_time_near_mover")]
        lines.append("| %s | %d | %s |" % (lab, len(runs), " | ".join(fmt(*s) for s in stats)))
    return "\n".join(lines)


def against_baseline(goals, baseline):
    """Mean successes minus the baseline's (deterministic: one value) and the half-width of its 95 % interval
    (Student t over the seeds); nan with fewer than two seeds."""
    x = np.asarray(goals, np.float64)
    diff = float(x.mean() - baseline)
    if len(x) < 2:
        return diff, math.nan
    return diff, float(student_t.ppf(0.975, len(x) - 1) * x.std(ddof=1) / math.sqrt(len(x)))


def verdict(diff, half):
    if math.isnan(half):
        return "untested (one seed: no interval)"
    if diff == 0 and half == 0:
        return "tied (every seed as many)"
    if diff - half > 0:
        return "confirmed"
    if diff + half < 0:
        return "refuted"
    return "not shown (the interval includes 0)"


def movers_findings(cells, worlds, source=None):
    """Per world among movers: the claim for SAC-Dense against A*+DWA (and against its velocity-aware variant
    where that was run), and every combination's difference. source: the folder of those runs where they are
    another grid's than the report's."""
    out = []
    for world in worlds:
        among = dict(_among(cells, world))
        bases = [(lab, next(iter(among[lab].values()))["goal"]) for lab in BASELINE_LABELS if among.get(lab)]
        if not bases:
            continue
        if not out:
            out += ["", "### Among moving obstacles: learned policies against the classical planner" +
                    (" (the runs in `%s/`)" % source if source else ""), "",
                    "The thesis argues that DRL beats A*/Dijkstra planners because those \"cannot adapt to dynamic "
                    "changes in the environment\" (§1.4–1.5). Judged for %s, the thesis's method, named before "
                    "any test world was run; the difference is its mean successes minus the planner's (one "
                    "deterministic run), with a 95 %% interval over the seeds. %s sees the movers only as cells "
                    "of the map; %s tracks them in the scan and keeps DWA's trajectories clear of where each "
                    "will be.%s" % (CLAIMED, BASELINE_LABEL, TRACKED_LABEL, (
                        " These runs trained among movers; their tables are in their own report, and this "
                        "section is generated from them." if source else "")), ""]
        runs = among.get(CLAIMED)
        for base_label, b in bases:
            if runs:
                goals = [t["goal"] for t in runs.values()]
                diff, half = against_baseline(goals, b)
                whole = episode_count(world)
                out.append("- %s: %s %.1f/%d against %s %d/%d: %+.1f%s: the claim is **%s** here." % (
                    world.capitalize(), CLAIMED, np.mean(goals), whole, base_label, b, whole, diff,
                    "" if math.isnan(half) else " ± %.1f" % half, verdict(diff, half)))
            others = []
            for lab, seeds in among.items():
                if lab == CLAIMED or lab in BASELINE_LABELS:
                    continue
                diff, half = against_baseline([t["goal"] for t in seeds.values()], b)
                others.append("%s %+.1f%s" % (lab, diff, "" if math.isnan(half) else " ± %.1f" % half))
            if others:
                out.append("  - The other combinations against %s there: %s." % (base_label, ", ".join(others)))
    return out
