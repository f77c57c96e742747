"""The grid's trainings and evaluations, as many at a time as the cluster has CPUs, each run resumed where it
stopped. What runs them is passed in: drl_nav.experiments.cluster's Ray tasks, or the tests' stand-ins."""
import os
import time

from drl_nav.common.names import BASELINE, WORLDS, run_name
from drl_nav.common.rundir import CHECKPOINT, RunDir
from drl_nav.experiments.console import duration, log
from drl_nav.experiments.status import evaluated, goals
from drl_nav.ros.launch import stop

STOP_GRACE_S = 60


PROGRESS_EVERY_S = 600


def progress(start, mark, done, total, training, evaluating, waiting, sink=None):
    """Logs how far the grid's training has got, its rate since mark = (monotonic time, steps then), and when it
    would end at its rate since start (the scheduler's first mark), which counts the stretches spent on
    evaluations too; also the evaluations under way and waiting. sink(line, seconds left or None) gets the same
    (the cluster's state, for `experiments status`). Returns the new mark."""
    now = time.monotonic()

    def rate_since(then):
        # A resumed run takes up after its checkpoint, behind the episodes log it left: the sum may go back.
        return max(0.0, (done - then[1]) / (now - then[0])) if now > then[0] else 0.0

    overall = rate_since(start)
    left = (total - done) / overall if overall > 0 and done < total else None
    eta = ", so it ends in about %s" % duration(left) if left is not None else ""
    line = ("grid: %d of %d steps trained (%.0f %%); %.1f steps/s over the last %s in %d training%s, %.1f over "
            "%s%s; evaluations: %d running, %d waiting"
            % (done, total, 100.0 * done / total, rate_since(mark), duration(now - mark[0]), training,
               "" if training == 1 else "s", overall, duration(now - start[0]), eta, evaluating, waiting))
    log(line)
    if sink:
        sink(line, left)
    return now, done


def reap(jobs):
    """The (task, name) entries of jobs whose task has ended, taken out of jobs."""
    ended = [job for job in jobs if job[0].poll() is not None]
    for job in ended:
        jobs.remove(job)
    return ended


def halt(task):
    """Stops a task as Ctrl-C would: a Ray task's own stop(), or a child process's group."""
    if hasattr(task, "stop"):
        task.stop(STOP_GRACE_S)
    else:
        stop(task, STOP_GRACE_S)


def resume_point(run):
    """Where a run with a checkpoint resumes, for the log: trained_steps() would give its last evaluation's."""
    steps = run.checkpoint_steps()
    return "resume from its checkpoint" + (" at %d steps" % steps if steps is not None else "")


def train(runs, algorithms, rewards, seeds, steps, launch_training, launch_evaluation, capacity, world="train",
          guidance="direct", rewards_file="", evaluate_finished=False, config_file="", combinations=None,
          test_worlds=WORLDS, on_progress=None, perturb_file="", baselines=(BASELINE,)):
    """Trains every missing or unfinished run. guidance, rewards_file and config_file (train.launch's guidance,
    rewards and config) apply to every run alike, and perturb_file (its perturb:=) to their resumes too.
    evaluate_finished: each run trained to the budget is validated and tested as soon as its training ends, and
    the baseline too.
    launch_training(name, algorithm, reward, seed, steps, world, guidance, rewards_file, config_file,
    perturb_file) and
    launch_evaluation(name, steps) start a task and return its handle (poll(), and stop() or a process group);
    capacity() says how many may run at once, trainings and evaluations together: each steps a simulator in
    lockstep and keeps about one core busy, and more of them than cores cost the grid 2.5 times the wall time per
    run trained. A waiting evaluation takes the next free slot before a training does, so that finished runs are
    whole (and can be published) before the next ones start. combinations: the (algorithm, reward) pairs, where
    not every algorithm with every reward; test_worlds: where the finished runs are tested; baselines: the
    classical planners evaluated there too.
    Returns the runs left unfinished (their training or evaluation stopped short)."""
    pairs = combinations or [(a, r) for a in algorithms for r in rewards]
    # SAC-dense first, all its seeds: the goals are stated for it and make demo ships it.
    grid = sorted(((a, r, s) for s in seeds for a, r in pairs), key=lambda x: ((x[0], x[1]) != ("sac", "dense"), x[2]))
    runs = os.path.abspath(runs)
    todo = [x for x in grid if RunDir(os.path.join(runs, run_name(*x))).trained_steps() < steps]
    log("%d of %d runs to train (%d steps each) in %s" % (len(todo), len(grid), steps, runs))
    os.makedirs(runs, exist_ok=True)
    to_evaluate = [n for n in list(baselines) + [run_name(*x) for x in grid if x not in todo]
                   if not evaluated(os.path.join(runs, n), test_worlds)] if evaluate_finished else []
    running, evaluating, failed = [], [], []

    def grid_steps():
        return sum(min(steps, RunDir(os.path.join(runs, run_name(*x))).steps_so_far()) for x in grid)

    start = mark = (time.monotonic(), grid_steps())
    reached_at_launch, evaluations_retried = {}, set()
    try:
        while todo or running or to_evaluate or evaluating:
            slots = capacity()
            while to_evaluate and len(running) + len(evaluating) < slots:
                name = to_evaluate.pop(0)
                log("evaluate %s" % name)
                evaluating.append((launch_evaluation(name, steps), name))
            while todo and len(running) + len(evaluating) < slots:
                a, r, s = todo.pop(0)
                name = run_name(a, r, s)
                run = RunDir(os.path.join(runs, name))
                reached_at_launch[name] = ((a, r, s), run.steps_so_far())
                log("train %s (%s)" % (name, resume_point(run) if run.exists(CHECKPOINT) else "new"))
                running.append((launch_training(name, a, r, s, steps, world, guidance, rewards_file, config_file,
                                                perturb_file), name))
            time.sleep(5)
            if time.monotonic() - mark[0] >= PROGRESS_EVERY_S:
                mark = progress(start, mark, grid_steps(), len(grid) * steps, len(running), len(evaluating),
                                len(to_evaluate), on_progress)
            for proc, name in reap(running):
                if getattr(proc, "error", None):
                    log("%s: %s" % (name, proc.error))  # Ray's word on a task it gave up on
                done = RunDir(os.path.join(runs, name)).trained_steps()
                if done < steps:
                    # roslaunch exits 0 even when the trainer, a required node, has died: the steps tell. A
                    # trainer that got further than the last try resumes at once (a mapper reply timed out while
                    # the machine was busy or the grid paused); one that died where it died before is left to the
                    # user.
                    combination, reached_before = reached_at_launch[name]
                    reached = RunDir(os.path.join(runs, name)).steps_so_far()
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
            for proc, name in reap(evaluating):
                if getattr(proc, "error", None):
                    log("%s: %s" % (name, proc.error))
                logfile = os.path.join(runs, name + ".evaluate.log")
                if proc.returncode == 0 and evaluated(os.path.join(runs, name), test_worlds):
                    log("%s evaluated: %s" % (name, ", ".join("%s %s" % (w, goals(os.path.join(runs, name), w))
                                                              for w in test_worlds)))
                elif name not in evaluations_retried:
                    # Once more, for the same passing reasons; the validation goes on from the agents it has
                    # judged.
                    log("%s: evaluation exit %d (%s); trying it once more" % (name, proc.returncode, logfile))
                    evaluations_retried.add(name)
                    to_evaluate.insert(0, name)
                else:
                    log("%s: evaluation exit %d (%s)" % (name, proc.returncode, logfile))
                    failed.append(name)
    except BaseException:
        # Stopped (Ctrl-C, SIGTERM): the children are in process groups of their own and would go on alone,
        # and an evaluation left running would be cut short later and leave a summary of part of its episodes.
        log("stopping %d trainings and %d evaluations; the same command resumes them"
            % (len(running), len(evaluating)))
        for proc, _ in running + evaluating:
            halt(proc)
        raise
    return failed
