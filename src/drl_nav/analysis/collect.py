"""What a folder of published runs holds, gathered for the report: per combination and world the seeds' totals,
per run its training facts."""
import math
import os

from drl_nav.analysis.compare import seed_statistics
from drl_nav.analysis.metrics import mean_ci95
from drl_nav.common.names import BASELINES, LABEL_ORDER, WORLDS, label
from drl_nav.common.paths import world_variant
from drl_nav.common.rundir import CONFIG, RunDir, cut_short


def collect(policies, worlds=WORLDS):
    """Per (label, world): {seed: totals} of each of `worlds` (the grid's test worlds); per run: its training
    facts."""
    cells, runs = {}, []
    for name in sorted(os.listdir(policies)):
        d = os.path.join(policies, name)
        run = RunDir(d)
        if not os.path.isdir(d):
            continue
        if name in BASELINES:
            lab, seed, cfg = BASELINES[name], 0, None
        elif run.exists(CONFIG):
            cfg = run.config()
            lab, seed = label(cfg["algorithm"], cfg["reward"]), int(cfg.get("seed", 0))
        else:
            continue
        facts = {"name": name, "label": lab, "seed": seed}
        for world in worlds:
            summary = run.evaluation_summary(world)
            if summary is not None:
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
                if episodes and all("collision_with" in e for e in episodes):
                    totals = dict(totals, collisions_with=[e["collision_with"] for e in episodes
                                                           if e["outcome"] == "collision"])
                cells.setdefault((lab, world), {})[seed] = totals
                facts[world] = totals
        if cfg is not None:
            evals = run.evals()
            # The steps trained: a run stopped before its budget (Ctrl-C) has evaluations up to there only.
            facts["steps"] = int(evals[-1]["total_steps"]) if evals else cfg["steps"]
            facts["wall_min"] = float(evals[-1]["wall_s"]) / 60 if evals else math.nan
            ok = [r for r in evals if float(r["eval/success_rate"]) >= 0.9]
            facts["to90_min"] = float(ok[0]["wall_s"]) / 60 if ok else math.nan
            facts["to90_steps"] = int(ok[0]["total_steps"]) if ok else None
            facts["best_train"] = max((float(r["eval/success_rate"]) for r in evals), default=math.nan)
            # The evaluated agent: the validation world's pick (validation.csv), or for a run without one
            # best.pt, the last evaluation at the best success (the trainer keeps ties' later one).
            picked = run.validation_pick()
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


def shared_worlds(policies, other, worlds):
    """The worlds beyond `worlds` in which runs of both folders were evaluated (the shipped runs perturbed, beside
    a grid trained for it), each after the world it varies ("sparse+perturb" after "sparse")."""
    def evaluated(folder):
        return {w for name in os.listdir(folder) for w in RunDir(os.path.join(folder, name)).evaluated_worlds()}
    extra = (evaluated(policies) & evaluated(other)) - set(worlds)
    order = list(worlds)
    base = {w: world_variant(w)[0] for w in extra}
    return sorted(extra, key=lambda w: (order.index(base[w]) if base[w] in order else len(order), w))


def best_run(runs, lab="SAC-Dense"):
    """The run of a combination that make demo ships: most goals over both unseen worlds, then the
    sparse world's, then the lowest seed. None while no run of it has both evaluations."""
    done = [r for r in runs if r["label"] == lab and all(w in r for w in WORLDS)]
    if not done:
        return None
    return max(done, key=lambda r: (sum(r[w]["goal"] for w in WORLDS), r["sparse"]["goal"], -r["seed"]))["name"]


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
