"""Where a grid's runs stand: trained, validated, evaluated, and where each task runs; the table `experiments
status` prints."""
import os
import time

from drl_nav.common.names import BASELINE, BASELINES, WORLDS, run_name
from drl_nav.common.rundir import BEST, SELECTED, RunDir, cut_short
from drl_nav.rl.validation import DEFAULT_WORLDS, FROM_STEP, read_rows, read_world_results


def pick_is_due(run_dir):
    """Whether a run that keeps agents to pick from needs validate.launch: it was never picked, or it trained on
    past its pick (resumed to a larger budget), so that agents it keeps now were no candidates then. The
    validator judges only those again: the others' rows are kept under validation/."""
    run = RunDir(run_dir)
    if not run.keeps_candidates():
        return False
    if not run.exists(SELECTED):
        return True
    judged = run.validated_steps()
    return any(steps not in judged for steps, _ in run.candidates(FROM_STEP))


def evaluated(run_dir, worlds=WORLDS):
    """Whether a run (or the baseline) has every test world's whole evaluation, and its validation pick where
    it kept agents to pick from."""
    return not pick_is_due(run_dir) and not any(RunDir(run_dir).evaluation_shortfall(w) for w in worlds)


def goals(run_dir, world):
    """'59/64' from a run's evaluation on a test world, or None before it."""
    t = RunDir(run_dir).evaluation(world)
    if t is None:
        return None
    return "%d/%d" % (t["goal"], t["episodes"]) + (" (cut short)" if cut_short(t, world) else "")


def is_trained(run_dir, min_steps):
    """Trained to min_steps with an agent to evaluate (a published run keeps only selected.pt)."""
    run = RunDir(run_dir)
    return run.trained_steps() >= min_steps and any(run.exists(f) for f in (BEST, SELECTED))


def validation_state(run_dir, worlds=DEFAULT_WORLDS):
    """Where a run's validation stands, in words: the pick, or the agents each world has judged so far."""
    run = RunDir(run_dir)
    picked = run.validation_pick()
    if picked and run.exists(SELECTED) and not pick_is_due(run_dir):
        return "picked %dk (%.0f %%)" % (int(picked["total_steps"]) // 1000, 100 * float(picked["eval/success_rate"]))
    n = len(run.candidates(FROM_STEP))
    done = []
    for world in worlds:
        rows = read_world_results(run_dir, world)
        if rows is None:
            rows = read_rows(run.world_validation(world, partial=True))
        if rows is not None:
            done.append("%s %d/%d" % (world, len(rows), n))
    return ", ".join(done) or "not started"


def task_state(task, now):
    """A task of the grid's state file (drl_nav.experiments.sync) in words: 'training on 10.0.0.2 (attempt 2,
    12 min)'; '—' for one that ended."""
    if not task or task.get("state") != "running":
        return "—"
    return "%s on %s (attempt %d, %d min)" % ("training" if task["kind"] == "train" else "evaluating",
                                              task["node_ip"], task["attempt"], (now - task["since"]) // 60)


def status(runs, algorithms, rewards, seeds, steps, combinations=None, worlds=WORLDS,
           validation_worlds=DEFAULT_WORLDS, cluster=None, baselines=(BASELINE,)):
    """A table of the grid's runs: steps trained, validation, the test worlds' goals, where its task runs; and a
    count of each. combinations: the (algorithm, reward) pairs, where not every algorithm with every reward.
    cluster: the grid's state file (sync.read_state), whose tasks and last progress line are shown; a grid that
    is not running leaves its last tasks as they were, which the line's age tells."""
    cluster = cluster or {"tasks": {}}
    now = time.time()
    lines = ["| Run | Trained | Validation | " + " | ".join(w.capitalize() for w in worlds) + " | Task |",
             "|---|---|---|" + "---|" * len(worlds) + "---|"]
    pairs = combinations or [(a, r) for a in algorithms for r in rewards]
    names = [run_name(a, r, s) for s in seeds for a, r in pairs] + list(baselines)
    counts = {"trained": 0, "validated": 0, "evaluated": 0}
    for name in names:
        run_dir = os.path.join(runs, name)
        run = RunDir(run_dir)
        got = [goals(run_dir, world) or "—" for world in worlds]
        counts["evaluated"] += not any(run.evaluation_shortfall(world) for world in worlds)
        if name in BASELINES:
            lines.append("| %s | — | — | %s | %s |" % (name, " | ".join(got),
                                                       task_state(cluster["tasks"].get(name), now)))
            continue
        done, so_far = run.trained_steps(), run.steps_so_far()
        counts["trained"] += done >= steps
        state = validation_state(run_dir, validation_worlds) if done >= steps else "—"
        counts["validated"] += state.startswith("picked")
        lines.append("| %s | %s | %s | %s | %s |" % (name, "%d/%d" % (so_far, steps) if so_far else "not started",
                                                    state, " | ".join(got), task_state(cluster["tasks"].get(name),
                                                                                       now)))
    lines += ["", "%d of %d runs trained to %d steps, %d validated, %d of %d (%s included) evaluated on every "
              "test world (%s)." % (counts["trained"], len(names) - len(baselines), steps, counts["validated"],
                                   counts["evaluated"], len(names), "baseline" if len(baselines) == 1 else "baselines",
                                   ", ".join(worlds))]
    if cluster.get("progress"):
        lines.append("Last progress, %d min ago: %s" % ((now - cluster["progress"]["at"]) // 60,
                                                      cluster["progress"]["line"]))
    return "\n".join(lines)
