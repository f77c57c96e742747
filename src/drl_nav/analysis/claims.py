"""The thesis's claims, one line each: confirmed, refuted or untested, with the number that decides it, from a
grid's test worlds `sparse` and `cluttered` (the thesis's Tables 4.2 and 4.3), and, where a grid met it, `corridors`
(its third condition, narrow corridors and local minima, §1.4) for the two claims that speak of it: DRL beats the
classical planner, and the dense reward escapes local minima. A claim needs the combinations it speaks of; without
them it is untested. Where seeds allow an interval, a difference counts only when its 95 %
interval excludes 0."""
import math

from drl_nav.analysis.collect import rows_for
from drl_nav.analysis.metrics import difference_ci95
from drl_nav.analysis.movers import against_baseline, verdict
from drl_nav.common.names import ALGORITHMS, BASELINE_LABEL, BASELINE_LABELS, label

WORLDS = ("sparse", "cluttered")
# The thesis names A*'s being "trapped in thin corridors" and the dense reward's escaping local minima.
THIRD = "corridors"
CLAIMED = "SAC-Dense"


def _learned(cells, world, at_least=0.0):
    return [r for r in rows_for(cells, world) if r["label"] not in BASELINE_LABELS and r["success_rate"][0] >= at_least]


def _goals(cells, lab, world):
    runs = cells.get((lab, world)) or {}
    return [runs[s]["goal"] for s in sorted(runs)]


def _lowest(cells, keys):
    """SAC-Dense lowest in each of `keys` among the learned combinations with >= 50 % success, in both worlds."""
    parts, holds, tested = [], True, False
    for world in WORLDS:
        pool = _learned(cells, world, 50.0)
        if len(pool) < 2 or CLAIMED not in [r["label"] for r in pool]:
            continue
        tested = True
        for key, unit in keys:
            best = min(pool, key=lambda r: r[key][0])
            mine = next(r for r in pool if r["label"] == CLAIMED)[key][0]
            holds = holds and best["label"] == CLAIMED
            parts.append("%s %s: %s %.2f%s, %s" % (world, key[5:].replace("_", " "), CLAIMED, mine, unit,
                                                    "the lowest" if best["label"] == CLAIMED else
                                                    "above %s's %.2f" % (best["label"], best[key][0])))
    if not tested:
        return "untested (fewer than two learned combinations with >= 50 %% success beside %s)" % CLAIMED
    return "%s (%s)" % ("confirmed" if holds else "refuted", "; ".join(parts))


def claims(cells, blocked=None):
    """The lines of the section. blocked: {world: (indices of the episodes whose goal lies behind a wall, count)}."""
    third = any(world == THIRD for _, world in cells)
    out = ["", "### The thesis's claims", "",
           "Each judged on `sparse` and `cluttered` as the thesis did (successes of 64, mean over seeds)%s." % (
               "; the planner and the local minima also on `corridors`, the thesis's third condition" if third
               else ""), ""]

    # 1. SAC-Dense is the best combination.
    parts, top, tested = [], True, False
    for world in WORLDS:
        rows = _learned(cells, world)
        if len(rows) < 2 or CLAIMED not in [r["label"] for r in rows]:
            continue
        tested = True
        best = max(rows, key=lambda r: r["goal"][0])
        mine = next(r for r in rows if r["label"] == CLAIMED)["goal"][0]
        top = top and mine >= best["goal"][0]
        parts.append("%s: %s %.1f, %s" % (world, CLAIMED, mine, "the highest mean" if mine >= best["goal"][0] else
                                          "below %s's %.1f" % (best["label"], best["goal"][0])))
    out.append("- SAC-Dense succeeds most often: " + (
        "%s (%s)." % ("confirmed" if top else "refuted", "; ".join(parts)) if tested else
        "untested (it needs SAC-Dense and another learned combination)."))

    # 2 and 3. The smoothest; the fewest steps and the shortest paths.
    out.append("- SAC-Dense is the smoothest: " + _lowest(
        cells, (("mean_linear_jerk", " m/s³"), ("mean_angular_jerk", " rad/s³"))) + ".")
    out.append("- SAC-Dense takes the fewest steps and the shortest paths: " + _lowest(
        cells, (("mean_steps", ""), ("mean_path_length", " m"))) + ".")

    # 4. The sparse reward is competitive: no algorithm's sparse runs fewer successes than its dense ones by an
    # interval that excludes 0.
    diffs, behind = [], []
    for algorithm in ALGORITHMS:
        for world in WORLDS:
            sparse, dense = (_goals(cells, label(algorithm, r), world) for r in ("sparse", "dense"))
            if not sparse or not dense:
                continue
            diff, half = difference_ci95(sparse, dense)
            diffs.append("%s %s %+.1f%s" % (algorithm.upper(), world, diff,
                                            "" if math.isnan(half) else " ± %.1f" % half))
            if not math.isnan(half) and diff + half < 0:
                behind.append(diffs[-1])
    out.append("- The sparse reward is competitive with the dense one (no algorithm's sparse runs behind its dense "
               "ones by an interval that excludes 0): " + (
        "%s (sparse minus dense successes: %s)." % ("refuted" if behind else "confirmed", ", ".join(diffs))
        if diffs else "untested (it needs an algorithm with both rewards)."))

    # 5. DDPG fails with the dense reward (the thesis: 10/64 in cluttered).
    ddpg = _goals(cells, "DDPG-Dense", "cluttered")
    out.append("- DDPG fails with the dense reward (below half the goals in `cluttered`; the thesis 10/64): " + (
        "%s (%.1f/64)." % ("confirmed" if sum(ddpg) / len(ddpg) < 32 else "refuted", sum(ddpg) / len(ddpg))
        if ddpg else "untested (no DDPG-Dense runs)."))

    # 6. DRL beats classical planners.
    parts, verdicts = [], []
    for world in WORLDS + ((THIRD,) if third else ()):
        mine, base = _goals(cells, CLAIMED, world), _goals(cells, BASELINE_LABEL, world)
        if mine and base:
            diff, half = against_baseline(mine, base[0])
            verdicts.append(verdict(diff, half))
            parts.append("%s %s, %+.1f%s against A*+DWA's %d" % (
                world, verdicts[-1], diff, "" if math.isnan(half) else " ± %.1f" % half, base[0]))
    out.append("- DRL beats the classical planner (SAC-Dense's successes minus A*+DWA's, 95 % interval over its "
               "seeds): " + ("%s." % "; ".join(parts) if parts else
                             "untested (it needs SAC-Dense and A*+DWA in the same worlds)."))

    # 7. The dense reward escapes local minima: on the goals behind a wall in cluttered, SAC-Dense ahead of SAC's
    # other rewards.
    indices = set((blocked or {}).get("cluttered", ((), 0))[0])
    runs = {lab: cells.get((lab, "cluttered")) or {} for lab in (CLAIMED, "SAC-Sparse", "SAC-Slam")}
    usable = indices and runs[CLAIMED] and all("goal_episodes" in t for r in runs.values() for t in r.values())
    if usable and (runs["SAC-Sparse"] or runs["SAC-Slam"]):
        behind_wall = {lab: [len(indices & set(t["goal_episodes"])) for _, t in sorted(r.items())]
                       for lab, r in runs.items() if r}
        parts = []
        for other in ("SAC-Sparse", "SAC-Slam"):
            if other not in behind_wall:
                continue
            parts.append(_against(other, behind_wall[CLAIMED], behind_wall[other]))
        out.append("- The dense reward escapes local minima (SAC-Dense's successes on the %d `cluttered` goals behind "
                   "a wall minus those of SAC with another reward, Welch's 95 %% interval): %s%s." % (
                       len(indices), "; ".join(parts), _in_third(cells)))
    else:
        out.append("- The dense reward escapes local minima: untested (it needs SAC with the dense and another "
                   "reward, and the `cluttered` goals behind a wall)%s." % _in_third(cells))
    return out


def _in_third(cells):
    """The local-minima claim on all of `corridors`' episodes, a world made of them: SAC-Dense's successes minus
    SAC's with each other reward; "" where the grid has no such pair there."""
    mine = _goals(cells, CLAIMED, THIRD)
    parts = []
    for other in ("SAC-Sparse", "SAC-Slam"):
        theirs = _goals(cells, other, THIRD)
        if mine and theirs:
            parts.append(_against(other, mine, theirs))
    if not parts:
        return ""
    episodes = next(iter(cells[(CLAIMED, THIRD)].values()))["episodes"]
    return "; in `%s`, all %d of its episodes: %s" % (THIRD, episodes, "; ".join(parts))


def _against(other, mine, theirs):
    """"against SAC-Sparse confirmed, +10.0 ± 9.9": SAC-Dense's successes minus another combination's, Welch's."""
    diff, half = difference_ci95(mine, theirs)
    return "against %s %s, %+.1f%s" % (other, verdict(diff, half), diff, "" if math.isnan(half) else " ± %.1f" % half)
