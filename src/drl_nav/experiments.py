"""The thesis's experiment grid (chapter 4): every algorithm x reward x seed
trained with the same step budget, each policy validated and evaluated on
the 64 fixed episodes of the unseen worlds, and docs/results.md written
(drl_nav.results) from what that left on disk.

A run lives in <runs>/<algorithm>_<reward>_s<seed>/: the trainer's run
directory (resumed where a checkpoint exists, so a grid may span sessions),
plus eval_<world>.json, evaluate_bag's summary of the run's bag. `publish`
copies the small files a reader needs into policies/, which is what the
report reads and what the repository keeps.
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import yaml

from drl_nav import results, rosenv
from drl_nav.bag_eval import write_json
from drl_nav.grid import ALGORITHMS, BASELINE, REWARDS, WORLDS, cut_short, evaluation_path, evaluation_shortfall, \
    read_csv, read_evaluation, run_name, trained_steps, validation_pick

# What publish copies of a finished run, besides its evaluated agent and its test worlds' evaluations.
PUBLISHED = ("selected.pt", "validation.csv", "config.yaml", "evals.csv", "episodes.csv", "curves.png")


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
    """roslaunch drl_nav <args> on a master of its own (loopback, a free port), output to `out`, in a process
    group of its own, which stop() ends: a Ctrl-C meant for the grid reaches each child once, through it."""
    port = rosenv.free_port()
    return subprocess.Popen(["roslaunch", "-p", str(port), "drl_nav"] + args, env=rosenv.loopback_env(port),
                            stdout=out, stderr=subprocess.STDOUT, start_new_session=True)


STOP_GRACE_S = 60


def stop(proc):
    """Ends a child started in a process group of its own as Ctrl-C in its terminal would: SIGINT to the group
    (roslaunch shuts its nodes down; a trainer has its checkpoint to resume from), SIGKILL after STOP_GRACE_S.
    roslaunch itself escalates to SIGKILL within about 20 s."""
    if proc.poll() is not None:
        return
    try:
        os.killpg(proc.pid, signal.SIGINT)
        proc.wait(STOP_GRACE_S)
    except ProcessLookupError:
        pass
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()


def wait_launch(proc):
    """Waits for a child; stopped itself (Ctrl-C, SIGTERM), it stops the child before it goes."""
    try:
        return proc.wait()
    except BaseException:
        stop(proc)
        raise


def train_command(run_dir, algorithm, reward, seed, steps, world, guidance="direct", rewards_file="", config_file=""):
    """train.launch's arguments for a new run or for the resume of an unfinished one. A resumed run keeps the
    reward coefficients and the training configuration it began with (its config.yaml); world and guidance must
    match it, or the trainer refuses."""
    args = ["train.launch", "algorithm:=" + algorithm, "reward:=" + reward, "seed:=%d" % seed,
            "steps:=%d" % steps, "world:=" + world, "guidance:=" + guidance]
    if os.path.exists(os.path.join(run_dir, "checkpoint.pt")):
        return args + ["resume:=" + run_dir]
    if os.path.isdir(run_dir) and os.listdir(run_dir):
        # A directory the trainer refuses (no checkpoint yet): a run killed in its first minutes.
        shutil.rmtree(run_dir)
    return args + ["run_dir:=" + run_dir] + (["rewards:=" + os.path.abspath(rewards_file)] if rewards_file else []) \
        + (["config:=" + os.path.abspath(config_file)] if config_file else [])


def start_evaluation(runs, name, steps, out):
    """`experiments evaluate` of one run (or the baseline) in a process of its own, output to `out`."""
    return subprocess.Popen(["rosrun", "drl_nav", "experiments", "evaluate", "--runs", runs, "--only", name,
                             "--steps", str(steps)], stdout=out, stderr=subprocess.STDOUT, start_new_session=True)


def pick_is_due(run_dir):
    """Whether a run that keeps agents to pick from needs validate.launch: it was never picked, or it trained on
    past its pick (resumed to a larger budget), so that agents it keeps now were no candidates then. The
    validator judges only those again: the others' rows are kept under validation/."""
    from drl_nav.validate_node import FROM_STEP, candidates

    if not os.path.isdir(os.path.join(run_dir, "evals")):
        return False
    if not os.path.exists(os.path.join(run_dir, "selected.pt")):
        return True
    judged = {int(r["total_steps"]) for r in read_csv(os.path.join(run_dir, "validation.csv"))}
    return any(steps not in judged for steps, _ in candidates(run_dir, FROM_STEP))


def evaluated(run_dir):
    """Whether a run (or the baseline) has both test worlds' whole evaluations, and its validation pick where
    it kept agents to pick from."""
    return not pick_is_due(run_dir) and not any(evaluation_shortfall(run_dir, w) for w in WORLDS)


def goals(run_dir, world):
    """'59/64' from a run's evaluation on a test world, or None before it."""
    t = read_evaluation(run_dir, world)
    if t is None:
        return None
    return "%d/%d" % (t["goal"], t["episodes"]) + (" (cut short)" if cut_short(t, world) else "")


PROGRESS_EVERY_S = 600


def progress(start, mark, done, total, training, evaluating, waiting):
    """Logs how far the grid's training has got, its rate since mark = (monotonic time, steps then), and when it
    would end at its rate since start (the scheduler's first mark), which counts the stretches spent on
    evaluations too; also the evaluations under way and waiting. Returns the new mark."""
    now = time.monotonic()

    def rate_since(then):
        # A resumed run takes up after its checkpoint, behind the episodes log it left: the sum may go back.
        return max(0.0, (done - then[1]) / (now - then[0])) if now > then[0] else 0.0

    overall = rate_since(start)
    eta = ", so it ends in about %s" % duration((total - done) / overall) if overall > 0 and done < total else ""
    log("grid: %d of %d steps trained (%.0f %%); %.1f steps/s over the last %s in %d training%s, %.1f over %s%s; "
        "evaluations: %d running, %d waiting"
        % (done, total, 100.0 * done / total, rate_since(mark), duration(now - mark[0]), training,
           "" if training == 1 else "s", overall, duration(now - start[0]), eta, evaluating, waiting))
    return now, done


def reap(jobs):
    """The (process, log file, name) entries of jobs whose process has ended, taken out of jobs, logs closed."""
    ended = [job for job in jobs if job[0].poll() is not None]
    for job in ended:
        jobs.remove(job)
        job[1].close()
    return ended


def train(runs, algorithms, rewards, seeds, steps, world="train", jobs=1, guidance="direct", rewards_file="",
          evaluate_finished=False, launch_training=start_launch, launch_evaluation=start_evaluation, config_file=""):
    """Trains every missing or unfinished run. guidance, rewards_file and config_file (train.launch's guidance,
    rewards and config) apply to every run alike. evaluate_finished: each run trained to the budget is validated
    and tested as soon as its training ends, and the baseline too. `jobs` processes at once, trainings and
    evaluations together: each steps a simulator in lockstep and keeps about one core busy, and more of them than
    cores cost the grid 2.5 times the wall time per run trained. A waiting evaluation takes the next free slot
    before a training does, so that finished runs are whole (and can be published) before the next ones start.
    Returns the runs left unfinished (their training or evaluation stopped short)."""
    # SAC-dense first, all its seeds: the goals are stated for it and make demo ships it.
    grid = sorted(((a, r, s) for s in seeds for a in algorithms for r in rewards),
                  key=lambda x: ((x[0], x[1]) != ("sac", "dense"), x[2]))
    runs = os.path.abspath(runs)
    todo = [x for x in grid if trained_steps(os.path.join(runs, run_name(*x))) < steps]
    log("%d of %d runs to train (%d steps each) in %s" % (len(todo), len(grid), steps, runs))
    os.makedirs(runs, exist_ok=True)
    to_evaluate = [n for n in [BASELINE] + [run_name(*x) for x in grid if x not in todo]
                   if not evaluated(os.path.join(runs, n))] if evaluate_finished else []
    running, evaluating, failed = [], [], []

    def grid_steps():
        return sum(min(steps, steps_so_far(os.path.join(runs, run_name(*x)))) for x in grid)

    start = mark = (time.monotonic(), grid_steps())
    reached_at_launch, evaluations_retried = {}, set()
    try:
        while todo or running or to_evaluate or evaluating:
            while to_evaluate and len(running) + len(evaluating) < jobs:
                name = to_evaluate.pop(0)
                log("evaluate %s" % name)
                logfile = open(os.path.join(runs, name + ".evaluate.log"), "a")
                evaluating.append((launch_evaluation(runs, name, steps, logfile), logfile, name))
            while todo and len(running) + len(evaluating) < jobs:
                a, r, s = todo.pop(0)
                name = run_name(a, r, s)
                run_dir = os.path.join(runs, name)
                reached_at_launch[name] = ((a, r, s), steps_so_far(run_dir))
                args = train_command(run_dir, a, r, s, steps, world, guidance, rewards_file, config_file)
                log("train %s (%s)" % (name, "resume" if "resume:=" + run_dir in args else "new"))
                logfile = open(run_dir + ".train.log", "a")
                running.append((launch_training(args, logfile), logfile, name))
            time.sleep(5)
            if time.monotonic() - mark[0] >= PROGRESS_EVERY_S:
                mark = progress(start, mark, grid_steps(), len(grid) * steps, len(running), len(evaluating),
                                len(to_evaluate))
            for proc, _, name in reap(running):
                done = trained_steps(os.path.join(runs, name))
                if done < steps:
                    # roslaunch exits 0 even when the trainer, a required node, has died: the steps tell. A
                    # trainer that got further than the last try resumes at once (a mapper reply timed out while
                    # the machine was busy or the grid paused); one that died where it died before is left to the
                    # user.
                    combination, reached_before = reached_at_launch[name]
                    reached = steps_so_far(os.path.join(runs, name))
                    if reached > reached_before:
                        log("%s: stopped at %d of %d steps (exit %d); starting it again" % (
                            name, reached, steps, proc.returncode))
                        todo.insert(0, combination)
                    else:
                        log("%s: stopped at %d of %d steps, no further than before this start (exit %d); run the "
                            "same command again to resume it" % (name, reached, steps, proc.returncode))
                        failed.append(name)
                    continue
                log("%s: trained, %d steps" % (name, done))
                if evaluate_finished:
                    to_evaluate.append(name)
            for proc, logfile, name in reap(evaluating):
                if proc.returncode == 0 and evaluated(os.path.join(runs, name)):
                    log("%s evaluated: %s" % (name, ", ".join("%s %s" % (w, goals(os.path.join(runs, name), w))
                                                              for w in WORLDS)))
                elif name not in evaluations_retried:
                    # Once more, for the same passing reasons; the validation goes on from the agents it has
                    # judged.
                    log("%s: evaluation exit %d (%s); trying it once more" % (name, proc.returncode,
                                                                             logfile.name))
                    evaluations_retried.add(name)
                    to_evaluate.insert(0, name)
                else:
                    log("%s: evaluation exit %d (%s)" % (name, proc.returncode, logfile.name))
                    failed.append(name)
    except BaseException:
        # Stopped (Ctrl-C, SIGTERM): the children are in process groups of their own and would go on alone,
        # and an evaluation left running would be cut short later and leave a summary of part of its episodes.
        log("stopping %d trainings and %d evaluations; the same command resumes them"
            % (len(running), len(evaluating)))
        for proc, logfile, _ in running + evaluating:
            stop(proc)
            logfile.close()
        raise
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
            wait_launch(start_launch(["evaluate.launch", "policy:=" + policy, "world:=" + world,
                                      "episodes:=%d" % episodes, "bag:=" + bag]
                                     + (["guidance:=" + guidance] if guidance else []), out))
        scored = os.path.join(tmp, "report")
        p = subprocess.run(["rosrun", "drl_nav", "evaluate_bag", bag, "--out", scored], capture_output=True, text=True)
        if p.returncode != 0 or not os.path.exists(os.path.join(scored, "summary.json")):
            raise RuntimeError("evaluation of %s on %s failed:\n%s\n%s" % (run_dir, world, p.stderr[-2000:],
                                                                         launch_tail(tmp)))
        with open(os.path.join(scored, "summary.json")) as f:
            summary = json.load(f)
        scored_episodes = summary["bags"][0]["totals"]["episodes"]
        if scored_episodes != episodes:
            # roslaunch stopped from outside (a Ctrl-C to it alone, a node that died) leaves a bag of the
            # episodes so far, which evaluate_bag scores as it would a whole one.
            raise RuntimeError("evaluation of %s on %s ended after %d of %d episodes; nothing written. The "
                               "launch's output ended:\n%s" % (run_dir, world, scored_episodes, episodes,
                                                                launch_tail(tmp)))
        # Paths on this machine mean nothing in a clone: keep the run's name.
        summary["guidance"] = guidance or (run_guidance(run_dir) if policy != BASELINE else "direct")
        for bag_summary in summary["bags"]:
            bag_summary["bag"] = os.path.basename(bag_summary["bag"])
            for e in bag_summary["episodes"]:
                e["policy"] = name
        write_json(evaluation_path(run_dir, world), summary)
        return summary["bags"][0]["totals"]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def launch_tail(tmp):
    with open(os.path.join(tmp, "launch.log")) as f:
        return f.read()[-2000:]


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
            wait_launch(start_launch(["validate.launch", "run_dir:=" + os.path.abspath(run_dir), "world:=" + world,
                                      "worlds:=" + " ".join(DEFAULT_WORLDS)], out))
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
        if name != BASELINE and (force or pick_is_due(run_dir) or
                                 not os.path.exists(os.path.join(run_dir, "selected.pt"))):
            if not os.path.isdir(os.path.join(run_dir, "evals")):
                log("%s keeps no evaluation agents (trained before they were kept): its best.pt is evaluated" % name)
            else:
                log("validate %s" % name)
                chosen = validate(run_dir, fresh=force)
                log("%s: the agent at %s steps (%.0f %% on the validation worlds)" % (
                    name, chosen["total_steps"], 100 * float(chosen["eval/success_rate"])))
                for world in worlds:  # a new pick makes the old test-world numbers stale
                    stale = evaluation_path(run_dir, world)
                    if os.path.exists(stale):
                        os.remove(stale)
        for world in worlds:
            totals = read_evaluation(run_dir, world)
            shortfall = totals and cut_short(totals, world)
            if totals and not shortfall and not force:
                continue
            if shortfall:
                log("%s: %s; evaluating it again" % (name, shortfall))
            log("evaluate %s on %s" % (name, world))
            t = evaluate(run_dir, world, guidance=guidance if name != BASELINE else "")
            log("%s on %s: %d/%d goals" % (name, world, t["goal"], t["episodes"]))


def publish(runs, dest, min_steps):
    """Copies finished, evaluated runs' small files into dest (the repository's policies/)."""
    for name in sorted(os.listdir(runs)):
        src = os.path.join(runs, name)
        if not os.path.isdir(src) or (name != BASELINE and trained_steps(src) < min_steps):
            continue
        # Mid-grid, a trained run may wait for its validation: its best.pt is not the agent its report will judge.
        totals = {w: read_evaluation(src, w) for w in WORLDS}
        untested = [w for w in WORLDS if totals[w] is None]
        partial = [why for why in (cut_short(totals[w], w) for w in WORLDS if w not in untested) if why]
        unpicked = pick_is_due(src)
        if untested or partial or unpicked:
            why = ["not validated"] if unpicked else \
                (["not evaluated on " + ", ".join(untested)] if untested else []) + partial
            log("not published: %s (%s)" % (name, "; ".join(why)))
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
    from drl_nav.validate_node import DEFAULT_WORLDS, FROM_STEP, candidates, partial_results_path, read_rows, \
        read_world_results

    picked = validation_pick(run_dir)
    if picked and os.path.exists(os.path.join(run_dir, "selected.pt")) and not pick_is_due(run_dir):
        return "picked %dk (%.0f %%)" % (int(picked["total_steps"]) // 1000, 100 * float(picked["eval/success_rate"]))
    n = len(candidates(run_dir, FROM_STEP))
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
        got = [goals(run_dir, world) or "—" for world in WORLDS]
        counts["evaluated"] += not any(evaluation_shortfall(run_dir, world) for world in WORLDS)
        if name == BASELINE:
            lines.append("| %s | — | — | %s | %s |" % (name, *got))
            continue
        done, so_far = trained_steps(run_dir), steps_so_far(run_dir)
        counts["trained"] += done >= steps
        state = validation_state(run_dir) if done >= steps else "—"
        counts["validated"] += state.startswith("picked")
        lines.append("| %s | %s | %s | %s | %s |" % (name, "%d/%d" % (so_far, steps) if so_far else "not started",
                                                    state, *got))
    lines += ["", "%d of %d runs trained to %d steps, %d validated, %d of %d (baseline included) evaluated on both "
              "test worlds." % (counts["trained"], len(names) - 1, steps, counts["validated"], counts["evaluated"],
                                len(names))]
    return "\n".join(lines)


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
        p.add_argument("--jobs", type=int, default=1,
                       help="trainings (and, with all, evaluations) at once: at most one per core")
        p.add_argument("--world", default="train")
        p.add_argument("--guidance", choices=("direct", "path"), default="direct",
                       help="the state's goal: the true goal (the thesis's) or the path guide's (train.launch)")
        p.add_argument("--rewards-file", default="", help="reward coefficients for new runs; "
                       "default: config/rewards.yaml")
        p.add_argument("--config-file", default="", help="training configuration for new runs (train.launch's "
                       "config; --steps still sets the budget); default: config/train.yaml")

    def report_options(p):
        p.add_argument("--notes", default="")
        p.add_argument("--worlds", default="", help="folder of the worlds' .sdf and .episodes.yaml; "
                       "default: the package's worlds/")
        p.add_argument("--title", default="", help="heading of a report on runs other than the shipped grid's "
                       "(the thesis-method grid, a pilot)")
        p.add_argument("--compare", nargs="+", default=[], help="other policies folders, each set beside "
                       "these in a section of its own")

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
                       args.guidance, args.rewards_file, evaluate_finished=args.command == "all",
                       config_file=args.config_file)
        if failed:
            log("unfinished: %s (run the same command again to resume)" % ", ".join(failed))
            return 1
        if args.command == "all":
            evaluate_all(args.runs, min_steps=steps)
            if args.publish:
                publish(args.runs, args.publish, steps)
            results.report(args.publish or args.runs, args.out or os.path.join(args.runs, "results.md"),
                           args.notes or None, worlds_dir(), args.title or None, shipped_rewards(),
                           args.compare)
    elif args.command == "evaluate":
        evaluate_all(args.runs, baseline=not args.no_baseline, force=args.force, min_steps=budget(args.steps),
                     only=args.only, guidance=args.guidance)
    elif args.command == "status":
        print(status(args.runs, args.algorithms, args.rewards, args.seeds, budget(args.steps)))
    elif args.command == "publish":
        publish(args.runs, args.to, budget(args.steps))
    elif args.command == "report":
        print(results.report(args.policies, args.out, args.notes or None, worlds_dir(), args.title or None,
                             shipped_rewards(), args.compare))
    return 0


if __name__ == "__main__":
    sys.exit(main())
