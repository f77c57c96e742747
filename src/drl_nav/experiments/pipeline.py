"""One run through the grid's stages: the train.launch arguments that start or resume it, its validation pick,
its evaluation on each test world, and its publication."""
import json
import os
import shutil
import subprocess
import tempfile

from drl_nav.common import files
from drl_nav.common.episodes import episode_count
from drl_nav.common.names import BASELINE, BASELINES, WORLDS
from drl_nav.common.paths import step_limit, variant_file, world_variant
from drl_nav.common.rundir import BEST, CHECKPOINT, PUBLISHED, SELECTED, VALIDATE_LOG, RunDir, cut_short
from drl_nav.experiments.console import log
from drl_nav.experiments.status import is_trained, pick_is_due
from drl_nav.rl.validation import DEFAULT_WORLDS, remove_pick
from drl_nav.ros.launch import start_launch, wait_launch


def train_command(run_dir, algorithm, reward, seed, steps, world, guidance="direct", rewards_file="", config_file="",
                  device="cpu", perturb_file=""):
    """train.launch's arguments for a new run or for the resume of an unfinished one. A resumed run keeps the
    reward coefficients and the training configuration it began with (its config.yaml); world, guidance and the
    domain randomisation (perturb_file, the simulator's, so given again at every start) must match it, or the
    trainer refuses. device: the learner's, for this start only (a run may resume elsewhere)."""
    args = ["train.launch", "algorithm:=" + algorithm, "reward:=" + reward, "seed:=%d" % seed,
            "steps:=%d" % steps, "world:=" + world, "guidance:=" + guidance] + \
        (["device:=" + device] if device != "cpu" else []) + \
        (["perturb:=" + os.path.abspath(perturb_file)] if perturb_file else [])
    if RunDir(run_dir).exists(CHECKPOINT):
        return args + ["resume:=" + run_dir]
    if os.path.isdir(run_dir) and os.listdir(run_dir):
        # A directory the trainer refuses (no checkpoint yet): a run killed in its first minutes.
        shutil.rmtree(run_dir)
    return args + ["run_dir:=" + run_dir] + (["rewards:=" + os.path.abspath(rewards_file)] if rewards_file else []) \
        + (["config:=" + os.path.abspath(config_file)] if config_file else [])


def start_evaluation(runs, name, steps, out, test_worlds=WORLDS, validation_worlds=DEFAULT_WORLDS, preexec_fn=None,
                     baseline_state_source="scan", prefix=()):
    """`experiments evaluate` of one run (or the baseline) in a process of its own, output to `out`; prefix: a
    command that runs it (a cluster task's guard)."""
    return subprocess.Popen(list(prefix) + ["rosrun", "drl_nav", "experiments", "evaluate", "--runs", runs, "--only",
                                            name, "--steps", str(steps), "--test-worlds"] + list(test_worlds)
                            + ["--validation-worlds"] + list(validation_worlds)
                            + ["--baseline-state-source", baseline_state_source],
                            stdout=out, stderr=subprocess.STDOUT, start_new_session=True, preexec_fn=preexec_fn)


def evaluate(run_dir, world, episodes=None, guidance="", state_source=""):
    """Evaluates one run (or the baseline, run_dir=<dir>/astar_dwa) on a world; writes eval_<world>.json.
    episodes: how many of the world's fixed episodes (None: all of them, a test world's 64, a validation world's 32).
    guidance: evaluate.launch's (direct, path; "": as the run was trained). A world "<world>+<variant>" is that
    world's episodes under config/<variant>.yaml's domain randomisation (evaluate.launch perturb:=), one
    "<world>@<steps>" its episodes to at most that many steps (max_steps:=) instead of 500.
    state_source: evaluate.launch's (scan, cloud; "": as the run was trained, the baseline's scan)."""
    base, variant = world_variant(world)
    limit = step_limit(world)[1]
    episodes = episode_count(world) if episodes is None else episodes
    name = os.path.basename(run_dir.rstrip("/"))
    policy = name if name in BASELINES else run_dir
    os.makedirs(run_dir, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix="drl_nav_eval_")
    try:
        bag = os.path.join(tmp, "evaluation_%s.bag" % world)
        with open(os.path.join(tmp, "launch.log"), "w") as out:
            wait_launch(start_launch(["evaluate.launch", "policy:=" + policy, "world:=" + base,
                                      "episodes:=%d" % episodes, "bag:=" + bag]
                                     + (["guidance:=" + guidance] if guidance else [])
                                     + (["perturb:=" + variant_file(variant)] if variant else [])
                                     + (["max_steps:=%d" % limit] if limit else [])
                                     + (["state_source:=" + state_source] if state_source else []), out))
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
        planner = policy in BASELINES
        summary["guidance"] = guidance or (RunDir(run_dir).guidance() if not planner else "direct")
        summary["state_source"] = state_source or (RunDir(run_dir).state_source() if not planner else "scan")
        for bag_summary in summary["bags"]:
            bag_summary["bag"] = os.path.basename(bag_summary["bag"])
            for e in bag_summary["episodes"]:
                e["policy"] = name
        files.write_json(RunDir(run_dir).evaluation_path(world), summary)
        return summary["bags"][0]["totals"]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def launch_tail(tmp):
    with open(os.path.join(tmp, "launch.log")) as f:
        return f.read()[-2000:]


def validate(run_dir, fresh=False, worlds=DEFAULT_WORLDS):
    """Picks the run's policy on the validation worlds (validate.launch, once per world): writes selected.pt,
    validation.csv. An interrupted validation goes on where it stopped (validate.launch keeps the agents each
    world judged); fresh judges every agent anew."""
    remove_pick(run_dir)  # a failed validation must not leave the last pick standing
    if fresh:
        RunDir(run_dir).remove_world_validations()
    with open(RunDir(run_dir).file(VALIDATE_LOG), "w") as out:
        for world in worlds:
            wait_launch(start_launch(["validate.launch", "run_dir:=" + os.path.abspath(run_dir), "world:=" + world,
                                      "worlds:=" + " ".join(worlds)], out))
    chosen = RunDir(run_dir).validation_pick()
    if chosen is None:
        raise RuntimeError("validation of %s failed: see %s" % (run_dir, RunDir(run_dir).file(VALIDATE_LOG)))
    return chosen


def evaluate_all(runs, worlds=WORLDS, baseline=True, force=False, min_steps=1, only=None, guidance="",
                 validation_worlds=DEFAULT_WORLDS, baseline_state_source="scan", baselines=(BASELINE,)):
    names = sorted(n for n in os.listdir(runs) if os.path.isdir(os.path.join(runs, n))) if os.path.isdir(runs) else []
    # Asked for by name (--only astar_dwa_tracked), a baseline is evaluated whether the grid names it or not.
    wanted = list(baselines) + [b for b in BASELINES if only and b in only and b not in baselines]
    names += [b for b in wanted if baseline and b not in names]
    for name in names:
        if only and name not in only:
            continue
        run_dir = os.path.join(runs, name)
        if name not in BASELINES and not is_trained(run_dir, min_steps):
            continue
        if name not in BASELINES and (force or pick_is_due(run_dir) or
                                 not RunDir(run_dir).exists(SELECTED)):
            if not RunDir(run_dir).keeps_candidates():
                log("%s keeps no evaluation agents (trained before they were kept): its best.pt is evaluated" % name)
            else:
                log("validate %s" % name)
                chosen = validate(run_dir, fresh=force, worlds=validation_worlds)
                log("%s: the agent at %s steps (%.0f %% on the validation worlds)" % (
                    name, chosen["total_steps"], 100 * float(chosen["eval/success_rate"])))
                for world in worlds:  # a new pick makes the old test-world numbers stale
                    stale = RunDir(run_dir).evaluation_path(world)
                    if os.path.exists(stale):
                        os.remove(stale)
        for world in worlds:
            totals = RunDir(run_dir).evaluation(world)
            shortfall = totals and cut_short(totals, world)
            if totals and not shortfall and not force:
                continue
            if shortfall:
                log("%s: %s; evaluating it again" % (name, shortfall))
            log("evaluate %s on %s" % (name, world))
            t = evaluate(run_dir, world, guidance=guidance if name not in BASELINES else "",
                         state_source=baseline_state_source if name in BASELINES else "")
            log("%s on %s: %d/%d goals" % (name, world, t["goal"], t["episodes"]))


def publish(runs, dest, min_steps, worlds=WORLDS):
    """Copies finished, evaluated runs' small files into dest (the repository's policies/)."""
    for name in sorted(os.listdir(runs)):
        src = os.path.join(runs, name)
        if not os.path.isdir(src) or (name not in BASELINES and RunDir(src).trained_steps() < min_steps):
            continue
        # Mid-grid, a trained run may wait for its validation: its best.pt is not the agent its report will judge.
        totals = {w: RunDir(src).evaluation(w) for w in worlds}
        untested = [w for w in worlds if totals[w] is None]
        partial = [why for why in (cut_short(totals[w], w) for w in worlds if w not in untested) if why]
        unpicked = pick_is_due(src)
        if untested or partial or unpicked:
            why = ["not validated"] if unpicked else \
                (["not evaluated on " + ", ".join(untested)] if untested else []) + partial
            log("not published: %s (%s)" % (name, "; ".join(why)))
            continue
        out = os.path.join(dest, name)
        os.makedirs(out, exist_ok=True)
        # The evaluated agent only: selected.pt, or best.pt for a run that predates validation.
        policy = (BEST,) if not RunDir(src).exists(SELECTED) else ()
        for f in PUBLISHED + policy + tuple(os.path.basename(RunDir(src).evaluation_path(w)) for w in worlds):
            if os.path.exists(os.path.join(src, f)):
                shutil.copy2(os.path.join(src, f), os.path.join(out, f))
        log("published %s -> %s" % (name, out))
