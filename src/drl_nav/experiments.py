"""The thesis's experiment grid (chapter 4): every algorithm x reward x seed
trained with the same step budget, each policy evaluated on the 64 fixed
episodes of the unseen worlds, and docs/results.md written from what that
left on disk.

A run lives in <runs>/<algorithm>_<reward>_s<seed>/: the trainer's run
directory (resumed where a checkpoint exists, so a grid may span sessions),
plus eval_<world>.json, evaluate_bag's summary of the run's bag. `publish`
copies the small files a reader needs into policies/, which is what the
report reads and what the repository keeps.
"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

import yaml

from drl_nav import rosenv
from drl_nav.bag_eval import write_json
from drl_nav.compare import METRICS, fmt, seed_statistics
from drl_nav.metrics import difference_ci95, mean_ci95

ALGORITHMS = ("sac", "td3", "ddpg")
REWARDS = ("sparse", "slam", "dense")
WORLDS = ("sparse", "cluttered")
BASELINE = "astar_dwa"
PUBLISHED = ("selected.pt", "validation.csv", "config.yaml", "evals.csv", "episodes.csv", "curves.png")

# Thesis Tables 4.2 and 4.3: successful episodes of 64, one run each. Table 4.2 prints DDPG-Sparse
# as "53/6"; its 82.81 % is 53/64.
THESIS = {
    "sparse": {"SAC-Dense": 64, "SAC-Slam": 63, "SAC-Sparse": 63, "TD3-Slam": 63, "TD3-Sparse": 63,
               "TD3-Dense": 58, "DDPG-Dense": 55, "DDPG-Slam": 22, "DDPG-Sparse": 53},
    "cluttered": {"SAC-Dense": 56, "SAC-Slam": 48, "SAC-Sparse": 55, "TD3-Slam": 46, "TD3-Sparse": 40,
                  "TD3-Dense": 30, "DDPG-Dense": 10, "DDPG-Slam": 29, "DDPG-Sparse": 50},
}


def run_name(algorithm, reward, seed):
    return "%s_%s_s%d" % (algorithm, reward, seed)


def label(algorithm, reward):
    return "%s-%s" % (algorithm.upper(), reward.capitalize())


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def read_evals(run_dir):
    """evals.csv, one row per evaluation. A run killed after the evaluation that followed a checkpoint redoes it
    on resume (the checkpoint came first): the same agent, the same scores, a second row; the last one stands."""
    rows = {}
    for r in read_csv(os.path.join(run_dir, "evals.csv")):
        rows.pop(r["total_steps"], None)
        rows[r["total_steps"]] = r
    return list(rows.values())


def validation_pick(run_dir):
    """The row of validation.csv that validate.launch selected, or None."""
    return next((r for r in read_csv(os.path.join(run_dir, "validation.csv")) if r.get("selected") == "1"), None)


def trained_steps(run_dir):
    rows = read_evals(run_dir)
    return max((int(r["total_steps"]) for r in rows), default=0)


def steps_so_far(run_dir):
    """Steps a run has trained: between its evaluations, the episodes log tells how far it has got."""
    episodes = read_csv(os.path.join(run_dir, "episodes.csv"))
    done = trained_steps(run_dir)
    return max(done, int(episodes[-1]["total_steps"])) if episodes else done


def duration(seconds):
    return "%d h %02d min" % divmod(int(round(seconds / 60)), 60) if seconds >= 3600 else "%d min" % round(seconds / 60)


def log(msg):
    print("[experiments %s] %s" % (time.strftime("%H:%M:%S"), msg), flush=True)


def start_launch(args, out):
    """roslaunch drl_nav <args> on a master of its own (loopback, a free port), output to `out`."""
    port = rosenv.free_port()
    return subprocess.Popen(["roslaunch", "-p", str(port), "drl_nav"] + args, env=rosenv.loopback_env(port),
                            stdout=out, stderr=subprocess.STDOUT)


def train_command(run_dir, algorithm, reward, seed, steps, world, guidance="direct", rewards_file=""):
    """train.launch's arguments for a new run or for the resume of an unfinished one. A resumed run keeps the
    reward coefficients it began with (its config.yaml); world and guidance must match it, or the trainer refuses."""
    args = ["train.launch", "algorithm:=" + algorithm, "reward:=" + reward, "seed:=%d" % seed,
            "steps:=%d" % steps, "world:=" + world, "guidance:=" + guidance]
    if os.path.exists(os.path.join(run_dir, "checkpoint.pt")):
        return args + ["resume:=" + run_dir]
    if os.path.isdir(run_dir) and os.listdir(run_dir):
        # A directory the trainer refuses (no checkpoint yet): a run killed in its first minutes.
        shutil.rmtree(run_dir)
    return args + ["run_dir:=" + run_dir] + (["rewards:=" + os.path.abspath(rewards_file)] if rewards_file else [])


def start_evaluation(runs, name, steps, out):
    """`experiments evaluate` of one run (or the baseline) in a process of its own, output to `out`."""
    return subprocess.Popen(["rosrun", "drl_nav", "experiments", "evaluate", "--runs", runs, "--only", name,
                             "--steps", str(steps)], stdout=out, stderr=subprocess.STDOUT)


def evaluated(run_dir):
    """Whether a run (or the baseline) has both test worlds' evaluations, and its validation pick where it
    kept agents to pick from."""
    needed = ["eval_%s.json" % w for w in WORLDS]
    if os.path.isdir(os.path.join(run_dir, "evals")):
        needed.append("selected.pt")
    return all(os.path.exists(os.path.join(run_dir, f)) for f in needed)


def goals_line(run_dir):
    """'sparse 64/64, cluttered 59/64' from a run's evaluations."""
    parts = []
    for world in WORLDS:
        with open(os.path.join(run_dir, "eval_%s.json" % world)) as f:
            t = json.load(f)["bags"][0]["totals"]
        parts.append("%s %d/%d" % (world, t["goal"], t["episodes"]))
    return ", ".join(parts)


PROGRESS_EVERY_S = 600


def progress(mark, done, total, training, evaluating, waiting):
    """Logs how far the grid's training has got, its rate since mark = (monotonic time, steps then) and when it
    would end at that rate, and the evaluations under way and waiting; returns the new mark."""
    now = time.monotonic()
    # A resumed run takes up after its checkpoint, behind the episodes log it left: the sum may go back.
    rate = max(0.0, (done - mark[1]) / (now - mark[0]))
    eta = ", so it ends in about %s" % duration((total - done) / rate) if rate > 0 and done < total else ""
    log("grid: %d of %d steps trained (%.0f %%); %.1f steps/s over the last %s in %d training%s%s; evaluations: "
        "%d running, %d waiting" % (done, total, 100.0 * done / total, rate, duration(now - mark[0]), training,
                                    "" if training == 1 else "s", eta, evaluating, waiting))
    return now, done


def reap(jobs):
    """The (process, log file, name) entries of jobs whose process has ended, taken out of jobs, logs closed."""
    ended = [job for job in jobs if job[0].poll() is not None]
    for job in ended:
        jobs.remove(job)
        job[1].close()
    return ended


def train(runs, algorithms, rewards, seeds, steps, world="train", jobs=1, guidance="direct", rewards_file="",
          evaluate_finished=False, launch_training=start_launch, launch_evaluation=start_evaluation):
    """Trains every missing or unfinished run; `jobs` at a time. guidance and rewards_file (train.launch's
    guidance and rewards) apply to every run alike. evaluate_finished: each run trained to the budget is
    validated and tested as soon as its training ends, and the baseline too, one at a time beside the trainings
    and `jobs` at a time once none is left to train, so that a grid's evaluations need not wait for its last
    training. Returns the runs left unfinished (their training or evaluation stopped short)."""
    # SAC-dense first, all its seeds: the goals are stated for it and make demo ships it.
    grid = sorted(((a, r, s) for s in seeds for a in algorithms for r in rewards),
                  key=lambda x: ((x[0], x[1]) != ("sac", "dense"), x[2]))
    todo = [x for x in grid if trained_steps(os.path.join(runs, run_name(*x))) < steps]
    log("%d of %d runs to train (%d steps each) in %s" % (len(todo), len(grid), steps, runs))
    os.makedirs(runs, exist_ok=True)
    to_evaluate = [n for n in [BASELINE] + [run_name(*x) for x in grid if x not in todo]
                   if not evaluated(os.path.join(runs, n))] if evaluate_finished else []
    running, evaluating, failed = [], [], []

    def grid_steps():
        return sum(min(steps, steps_so_far(os.path.join(runs, run_name(*x)))) for x in grid)

    mark = (time.monotonic(), grid_steps())
    while todo or running or to_evaluate or evaluating:
        while todo and len(running) < jobs:
            a, r, s = todo.pop(0)
            name = run_name(a, r, s)
            run_dir = os.path.abspath(os.path.join(runs, name))
            args = train_command(run_dir, a, r, s, steps, world, guidance, rewards_file)
            log("train %s (%s)" % (name, "resume" if "resume:=" + run_dir in args else "new"))
            logfile = open(run_dir + ".train.log", "a")
            running.append((launch_training(args, logfile), logfile, name))
        # A validation loads the machine about as one more guided training does.
        while to_evaluate and len(evaluating) < (1 if todo or running else jobs):
            name = to_evaluate.pop(0)
            log("evaluate %s" % name)
            logfile = open(os.path.join(os.path.abspath(runs), name + ".evaluate.log"), "a")
            evaluating.append((launch_evaluation(os.path.abspath(runs), name, steps, logfile), logfile, name))
        time.sleep(5)
        if time.monotonic() - mark[0] >= PROGRESS_EVERY_S:
            mark = progress(mark, grid_steps(), len(grid) * steps, len(running), len(evaluating),
                            len(to_evaluate))
        for proc, _, name in reap(running):
            done = trained_steps(os.path.join(runs, name))
            log("%s: exit %d, %d/%d steps" % (name, proc.returncode, done, steps))
            if done < steps:
                failed.append(name)
            elif evaluate_finished:
                to_evaluate.append(name)
        for proc, logfile, name in reap(evaluating):
            if proc.returncode == 0 and evaluated(os.path.join(runs, name)):
                log("%s evaluated: %s" % (name, goals_line(os.path.join(runs, name))))
            else:
                log("%s: evaluation exit %d (%s)" % (name, proc.returncode, logfile.name))
                failed.append(name)
    return failed


def evaluate(run_dir, world, episodes=64, guidance=""):
    """Evaluates one run (or the baseline, run_dir=<dir>/astar_dwa) on a world; writes eval_<world>.json.
    guidance: evaluate.launch's (direct, path; "": as the run was trained)."""
    from drl_nav.training import run_guidance  # torch, which the report does not need
    name = os.path.basename(run_dir.rstrip("/"))
    policy = BASELINE if name == BASELINE else run_dir
    os.makedirs(run_dir, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix="drl_nav_eval_")
    try:
        bag = os.path.join(tmp, "evaluation_%s.bag" % world)
        with open(os.path.join(tmp, "launch.log"), "w") as out:
            start_launch(["evaluate.launch", "policy:=" + policy, "world:=" + world, "episodes:=%d" % episodes,
                          "bag:=" + bag] + (["guidance:=" + guidance] if guidance else []), out).wait()
        report = os.path.join(tmp, "report")
        p = subprocess.run(["rosrun", "drl_nav", "evaluate_bag", bag, "--out", report], capture_output=True, text=True)
        if p.returncode != 0 or not os.path.exists(os.path.join(report, "summary.json")):
            with open(os.path.join(tmp, "launch.log")) as f:
                tail = f.read()[-2000:]
            raise RuntimeError("evaluation of %s on %s failed:\n%s\n%s" % (run_dir, world, p.stderr[-2000:], tail))
        with open(os.path.join(report, "summary.json")) as f:
            summary = json.load(f)
        # Paths on this machine mean nothing in a clone: keep the run's name.
        summary["guidance"] = guidance or (run_guidance(run_dir) if policy != BASELINE else "direct")
        for bag_summary in summary["bags"]:
            bag_summary["bag"] = os.path.basename(bag_summary["bag"])
            for e in bag_summary["episodes"]:
                e["policy"] = name
        write_json(os.path.join(run_dir, "eval_%s.json" % world), summary)
        return summary["bags"][0]["totals"]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def validate(run_dir, fresh=False):
    """Picks the run's policy on the validation worlds (validate.launch, once per world): writes selected.pt,
    validation.csv. An interrupted validation goes on where it stopped (validate.launch keeps the agents each
    world judged); fresh judges every agent anew."""
    from drl_nav.validate_node import DEFAULT_WORLDS, remove_pick

    remove_pick(run_dir)  # a failed validation must not leave the last pick standing
    if fresh:
        shutil.rmtree(os.path.join(run_dir, "validation"), ignore_errors=True)
    with open(os.path.join(run_dir, "validate.log"), "w") as out:
        for world in DEFAULT_WORLDS:
            start_launch(["validate.launch", "run_dir:=" + os.path.abspath(run_dir), "world:=" + world,
                          "worlds:=" + " ".join(DEFAULT_WORLDS)], out).wait()
    chosen = validation_pick(run_dir)
    if chosen is None:
        raise RuntimeError("validation of %s failed: see %s" % (run_dir, os.path.join(run_dir, "validate.log")))
    return chosen


def is_trained(run_dir, min_steps):
    """Trained to min_steps with an agent to evaluate (a published run keeps only selected.pt)."""
    return trained_steps(run_dir) >= min_steps and any(os.path.exists(os.path.join(run_dir, f))
                                                       for f in ("best.pt", "selected.pt"))


def evaluate_all(runs, worlds=WORLDS, baseline=True, force=False, min_steps=1, only=None, guidance=""):
    names = sorted(n for n in os.listdir(runs) if os.path.isdir(os.path.join(runs, n))) if os.path.isdir(runs) else []
    if baseline and BASELINE not in names:
        names.append(BASELINE)
    for name in names:
        if only and name not in only:
            continue
        run_dir = os.path.join(runs, name)
        if name != BASELINE and not is_trained(run_dir, min_steps):
            continue
        if name != BASELINE and (force or not os.path.exists(os.path.join(run_dir, "selected.pt"))):
            if not os.path.isdir(os.path.join(run_dir, "evals")):
                log("%s keeps no evaluation agents (trained before they were kept): its best.pt is evaluated" % name)
            else:
                log("validate %s" % name)
                chosen = validate(run_dir, fresh=force)
                log("%s: the agent at %s steps (%.0f %% on the validation worlds)" % (
                    name, chosen["total_steps"], 100 * float(chosen["eval/success_rate"])))
                for world in worlds:  # a new pick makes the old test-world numbers stale
                    stale = os.path.join(run_dir, "eval_%s.json" % world)
                    if os.path.exists(stale):
                        os.remove(stale)
        for world in worlds:
            if os.path.exists(os.path.join(run_dir, "eval_%s.json" % world)) and not force:
                continue
            log("evaluate %s on %s" % (name, world))
            t = evaluate(run_dir, world, guidance=guidance if name != BASELINE else "")
            log("%s on %s: %d/%d goals" % (name, world, t["goal"], t["episodes"]))


def publish(runs, dest, min_steps):
    """Copies finished, evaluated runs' small files into dest (the repository's policies/)."""
    for name in sorted(os.listdir(runs)):
        src = os.path.join(runs, name)
        if not os.path.isdir(src) or (name != BASELINE and trained_steps(src) < min_steps):
            continue
        out = os.path.join(dest, name)
        os.makedirs(out, exist_ok=True)
        # The evaluated agent only: selected.pt, or best.pt for a run that predates validation.
        policy = ("best.pt",) if not os.path.exists(os.path.join(src, "selected.pt")) else ()
        for f in PUBLISHED + policy + tuple("eval_%s.json" % w for w in WORLDS):
            if os.path.exists(os.path.join(src, f)):
                shutil.copy2(os.path.join(src, f), os.path.join(out, f))
        log("published %s -> %s" % (name, out))


def validation_state(run_dir):
    """Where a run's validation stands, in words: the pick, or the agents each world has judged so far."""
    from drl_nav.validate_node import DEFAULT_WORLDS, candidates, partial_results_path, read_rows, \
        read_world_results

    picked = validation_pick(run_dir)
    if picked and os.path.exists(os.path.join(run_dir, "selected.pt")):
        return "picked %dk (%.0f %%)" % (int(picked["total_steps"]) // 1000, 100 * float(picked["eval/success_rate"]))
    n = len(candidates(run_dir, 50000))
    done = []
    for world in DEFAULT_WORLDS:
        rows = read_world_results(run_dir, world)
        if rows is None:
            rows = read_rows(partial_results_path(run_dir, world))
        if rows is not None:
            done.append("%s %d/%d" % (world, len(rows), n))
    return ", ".join(done) or "not started"


def status(runs, algorithms, rewards, seeds, steps):
    """A table of the grid's runs: steps trained, validation, the test worlds' goals; and a count of each."""
    lines = ["| Run | Trained | Validation | Sparse | Cluttered |", "|---|---|---|---|---|"]
    names = [run_name(a, r, s) for s in seeds for a in algorithms for r in rewards] + [BASELINE]
    counts = {"trained": 0, "validated": 0, "evaluated": 0}
    for name in names:
        run_dir = os.path.join(runs, name)
        goals = []
        for world in WORLDS:
            path = os.path.join(run_dir, "eval_%s.json" % world)
            if os.path.exists(path):
                with open(path) as f:
                    t = json.load(f)["bags"][0]["totals"]
                goals.append("%d/%d" % (t["goal"], t["episodes"]))
            else:
                goals.append("—")
        counts["evaluated"] += all(g != "—" for g in goals)
        if name == BASELINE:
            lines.append("| %s | — | — | %s | %s |" % (name, *goals))
            continue
        done, so_far = trained_steps(run_dir), steps_so_far(run_dir)
        counts["trained"] += done >= steps
        state = validation_state(run_dir) if done >= steps else "—"
        counts["validated"] += state.startswith("picked")
        lines.append("| %s | %s | %s | %s | %s |" % (name, "%d/%d" % (so_far, steps) if so_far else "not started",
                                                    state, *goals))
    lines += ["", "%d of %d runs trained to %d steps, %d validated, %d of %d (baseline included) evaluated on both "
              "test worlds." % (counts["trained"], len(names) - 1, steps, counts["validated"], counts["evaluated"],
                                len(names))]
    return "\n".join(lines)


# ---------------------------------------------------------------- the report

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
LABEL_ORDER = [label(a, r) for a in ALGORITHMS for r in reversed(REWARDS)] + ["A*+DWA"]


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


def grids_table(cells, other, names, world):
    """Successes per combination in two grids beside the thesis's, and the difference of their means."""
    lines = ["| Algorithm | Thesis | `%s/` | `%s/` | Difference (95 %% CI) |" % names, "|---|---|---|---|---|"]
    for lab in LABEL_ORDER:
        sides = [grid.get((lab, world)) or {} for grid in (cells, other)]
        if not any(sides):
            continue
        goals = [[runs[s]["goal"] for s in sorted(runs)] for runs in sides]
        shown = ["%s (%s)" % (fmt(*mean_ci95(g)), ", ".join(map(str, g))) if g else "—" for g in goals]
        diff, half = difference_ci95(*goals)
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
            c = flatten(dict({"guidance": "direct"}, **f["config"]))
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
    coefficients, which the runs' own are compared with. compare: another policies folder (a grid trained
    otherwise), whose successes are set beside these. The figures go to a folder named as out_md."""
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
    compared = None
    if compare:
        other, _ = collect(compare)
        folders = tuple(os.path.basename(os.path.normpath(d)) for d in (policies, compare))
        compared = (folders[1], other)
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


def findings(cells, compared=None):
    """Statements checked against the numbers, so that they stay true when the runs change. compared: (folder
    name, cells) of a grid trained otherwise, which each world's combinations are held against."""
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
        if compared:
            out += against_grid(cells, *compared, world)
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
    for lab in LABEL_ORDER:
        if lab == "A*+DWA" or not cells.get((lab, world)) or not other.get((lab, world)):
            continue
        diff, half = difference_ci95(*[[t["goal"] for t in grid[(lab, world)].values()] for grid in (cells, other)])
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


def main(argv=None):
    import argparse

    ap = argparse.ArgumentParser(prog="experiments", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)

    def grid(p):
        p.add_argument("--runs", default=os.path.join(os.getcwd(), "runs", "experiments"))
        p.add_argument("--algorithms", nargs="+", default=list(ALGORITHMS), choices=ALGORITHMS)
        p.add_argument("--rewards", nargs="+", default=list(REWARDS), choices=REWARDS)
        p.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2])
        p.add_argument("--steps", type=int, default=0, help="env steps per run; 0: config/train.yaml's")
        p.add_argument("--jobs", type=int, default=1, help="trainings at once (two cores: 1 or 2)")
        p.add_argument("--world", default="train")
        p.add_argument("--guidance", choices=("direct", "path"), default="direct",
                       help="the state's goal: the true goal (the thesis's) or the path guide's (train.launch)")
        p.add_argument("--rewards-file", default="", help="reward coefficients for new runs; "
                       "default: config/rewards.yaml")

    def report_options(p):
        p.add_argument("--notes", default="")
        p.add_argument("--worlds", default="", help="folder of the worlds' .sdf and .episodes.yaml; "
                       "default: the package's worlds/")
        p.add_argument("--title", default="", help="heading of a report on runs other than the shipped grid's "
                       "(the thesis-method grid, a pilot)")
        p.add_argument("--compare", default="", help="another policies folder whose successes are set beside "
                       "these")

    for name, text in (("train", "train missing or unfinished runs (resuming checkpoints)"),
                       ("all", "train, evaluating each run once trained; publish to --publish and write the "
                        "report")):
        p = sub.add_parser(name, help=text)
        grid(p)
        if name == "all":
            p.add_argument("--publish", default="")
            p.add_argument("--out", default="")
            report_options(p)
    p = sub.add_parser("evaluate", help="evaluate finished runs and the baseline on both worlds")
    p.add_argument("--runs", default=os.path.join(os.getcwd(), "runs", "experiments"))
    p.add_argument("--steps", type=int, default=0, help="a run is finished at this many steps; 0: config's")
    p.add_argument("--only", nargs="+", default=None, help="run names (astar_dwa: the baseline)")
    p.add_argument("--force", action="store_true")
    p.add_argument("--no-baseline", action="store_true")
    p.add_argument("--guidance", choices=("direct", "path"), default="",
                   help="path: each policy's goal moved onto the global plan on the mapper's grid; "
                   "default: as each run was trained")
    p = sub.add_parser("status", help="where each run of a grid stands: training, validation, test worlds")
    p.add_argument("--runs", default=os.path.join(os.getcwd(), "runs", "experiments"))
    p.add_argument("--algorithms", nargs="+", default=list(ALGORITHMS), choices=ALGORITHMS)
    p.add_argument("--rewards", nargs="+", default=list(REWARDS), choices=REWARDS)
    p.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2])
    p.add_argument("--steps", type=int, default=0, help="the grid's budget; 0: config/train.yaml's")
    p = sub.add_parser("publish", help="copy finished runs' small files into the policies folder")
    p.add_argument("--runs", default=os.path.join(os.getcwd(), "runs", "experiments"))
    p.add_argument("--to", required=True)
    p.add_argument("--steps", type=int, default=0)
    p = sub.add_parser("report", help="write results.md from a policies folder")
    p.add_argument("--policies", required=True)
    p.add_argument("--out", required=True)
    report_options(p)
    args = ap.parse_args(argv)

    def worlds_dir():
        if getattr(args, "worlds", ""):
            return args.worlds
        from drl_nav.train_node import package_path

        return package_path("worlds")

    def shipped_rewards():
        from drl_nav.rewards import load_config
        from drl_nav.train_node import package_path

        return load_config(package_path("config", "rewards.yaml"))

    def budget(steps):
        if steps:
            return steps
        from drl_nav.train_node import package_path

        with open(package_path("config", "train.yaml")) as f:
            return int(yaml.safe_load(f)["steps"])

    if args.command in ("train", "all"):
        steps = budget(args.steps)
        failed = train(args.runs, args.algorithms, args.rewards, args.seeds, steps, args.world, args.jobs,
                       args.guidance, args.rewards_file, evaluate_finished=args.command == "all")
        if failed:
            log("unfinished: %s (run the same command again to resume)" % ", ".join(failed))
            return 1
        if args.command == "all":
            evaluate_all(args.runs, min_steps=steps)
            if args.publish:
                publish(args.runs, args.publish, steps)
            report(args.publish or args.runs, args.out or os.path.join(args.runs, "results.md"), args.notes or None,
                   worlds_dir(), args.title or None, shipped_rewards(), args.compare or None)
    elif args.command == "evaluate":
        evaluate_all(args.runs, baseline=not args.no_baseline, force=args.force, min_steps=budget(args.steps),
                     only=args.only, guidance=args.guidance)
    elif args.command == "status":
        print(status(args.runs, args.algorithms, args.rewards, args.seeds, budget(args.steps)))
    elif args.command == "publish":
        publish(args.runs, args.to, budget(args.steps))
    elif args.command == "report":
        print(report(args.policies, args.out, args.notes or None, worlds_dir(), args.title or None,
                     shipped_rewards(), args.compare or None))
    return 0


if __name__ == "__main__":
    sys.exit(main())
