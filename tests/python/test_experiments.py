"""The experiment grid's bookkeeping without training: which runs are done, resume or fresh start, the
scheduling of trainings and evaluations, its progress line, publish, status and the validation pick."""
import json
import os
import subprocess
import sys
import time

import pytest
import yaml

from drl_nav.analysis import collect
from drl_nav.common import names
from drl_nav.common.rundir import RunDir, cut_short as cut_short_why
from drl_nav.experiments import cli, pipeline, scheduler
from drl_nav.experiments import status as st
from drl_nav.experiments.recipes import load_recipe
from drl_nav.rl.config import load_train_file
from drl_nav.rl.rewards import load_config
from grid_runs import make_run, write_evaluations

REPO = os.path.join(os.path.dirname(__file__), "..", "..")


def test_finished_runs_are_skipped_and_unfinished_ones_resume(tmp_path):
    done = make_run(tmp_path, "sac", "dense", 0, (64, 50))
    assert RunDir(done).trained_steps() == 110000
    half = make_run(tmp_path, "td3", "dense", 0, (60, 40), steps=50000)
    (half / "checkpoint.pt").write_bytes(b"x")
    args = pipeline.train_command(str(half), "td3", "dense", 0, 110000, "train")
    assert "resume:=" + str(half) in args and "steps:=110000" in args
    # Killed before its first checkpoint: the trainer would refuse the non-empty folder.
    early = tmp_path / "ddpg_dense_s0"
    early.mkdir()
    (early / "episodes.csv").write_text("episode\n")
    args = pipeline.train_command(str(early), "ddpg", "dense", 0, 110000, "train")
    assert "run_dir:=" + str(early) in args and not early.exists()


def test_a_guided_grid_passes_its_guidance_always_and_its_rewards_and_config_to_new_runs_only(tmp_path):
    rewards, config = tmp_path / "rewards.yaml", tmp_path / "train.yaml"
    args = pipeline.train_command(str(tmp_path / "sac_dense_s0"), "sac", "dense", 0, 110000, "train_doors", "path",
                            str(rewards), str(config))
    assert {"world:=train_doors", "guidance:=path", "rewards:=" + str(rewards), "config:=" + str(config)} <= set(args)
    half = make_run(tmp_path, "td3", "dense", 0, (60, 40), steps=50000)
    (half / "checkpoint.pt").write_bytes(b"x")
    args = pipeline.train_command(str(half), "td3", "dense", 0, 110000, "train_doors", "path", str(rewards), str(config))
    # The trainer refuses a resume in another world or guidance; the coefficients and the configuration come from
    # the run's config.yaml.
    assert "guidance:=path" in args and "resume:=" + str(half) in args
    assert not any(a.startswith(("rewards:=", "config:=")) for a in args)


def test_a_randomised_grid_gives_its_perturbation_to_new_runs_and_resumes_alike(tmp_path):
    perturb = os.path.join(REPO, "config", "perturb.yaml")
    args = pipeline.train_command(str(tmp_path / "sac_dense_s0"), "sac", "dense", 0, 110000, "train", "path",
                                  perturb_file=perturb)
    assert "perturb:=" + os.path.abspath(perturb) in args and "run_dir:=" + str(tmp_path / "sac_dense_s0") in args
    half = make_run(tmp_path, "td3", "dense", 0, (60, 40), steps=50000)
    (half / "checkpoint.pt").write_bytes(b"x")
    # The simulator takes it at every start: a resume without it would train on unperturbed (the trainer refuses).
    args = pipeline.train_command(str(half), "td3", "dense", 0, 110000, "train", perturb_file=perturb)
    assert "perturb:=" + os.path.abspath(perturb) in args and "resume:=" + str(half) in args
    assert not any(a.startswith("perturb:=") for a in pipeline.train_command(str(half), "td3", "dense", 0, 110000,
                                                                            "train"))
    recipe = load_recipe(os.path.join(REPO, "config", "grids", "randomised.yaml"))
    assert recipe.validate() is None and recipe.perturb == os.path.join(os.path.abspath(REPO), "config", "perturb.yaml")
    assert "sparse+perturb" in recipe.test_worlds


class Launched(Exception):
    """What a patched start_launch raises once it has kept the launch's arguments."""


@pytest.fixture
def launched(monkeypatch):
    """The arguments of every launch pipeline starts; each start raises Launched instead of launching."""
    calls = []

    def start_launch(args, out):
        calls.append(args)
        raise Launched()
    monkeypatch.setattr(pipeline, "start_launch", start_launch)
    return calls


def test_a_test_world_variant_is_its_world_under_the_variants_randomisation(tmp_path, launched):
    from drl_nav.common.paths import package_path, world_files, world_variant
    assert world_variant("cluttered+perturb") == ("cluttered", "perturb")
    assert world_variant("cluttered") == ("cluttered", "")
    assert world_variant("cluttered+no_such_config") == ("cluttered+no_such_config", "")
    assert world_files("sparse+perturb") == world_files("sparse")
    with pytest.raises(Launched):
        pipeline.evaluate(str(tmp_path / "sac_dense_s0"), "sparse+perturb")
    assert "world:=sparse" in launched[0] and "perturb:=" + package_path("config", "perturb.yaml") in launched[0]


def test_a_step_limit_runs_its_worlds_episodes_to_that_many_steps(tmp_path, launched):
    # The held-back figures are at 1,000 steps, which some corridor episodes need; the evaluation's
    # default (the thesis code's) is 500.
    from drl_nav.common.paths import step_limit, world_files, world_variant
    assert step_limit("corridors@1000") == ("corridors", 1000) and step_limit("corridors") == ("corridors", None)
    assert step_limit("corridors@0") == ("corridors@0", None) and step_limit("corridors@many")[1] is None
    assert world_variant("cluttered+perturb@1000") == ("cluttered", "perturb")
    assert world_files("validation_traps@1000") == world_files("validation_traps")
    for world, limit in (("validation_traps@1000", "max_steps:=1000"), ("validation_traps", None)):
        with pytest.raises(Launched):
            pipeline.evaluate(str(tmp_path / "astar_dwa"), world)
        assert "world:=validation_traps" in launched[-1] and "episodes:=32" in launched[-1]
        assert [a for a in launched[-1] if a.startswith("max_steps:=")] == ([limit] if limit else [])
    assert cut_short_why({"episodes": 32}, "validation_traps@1000") is None


def test_an_evaluation_asks_for_all_of_a_worlds_episodes_and_is_whole_with_them(tmp_path, launched):
    # A pilot tests on validation worlds (32 fixed episodes): asking for a test world's 64 made every one of its
    # evaluations "end early" and write nothing.
    for world, whole in (("validation_corridors", 32), ("sparse+perturb", 64)):
        with pytest.raises(Launched):
            pipeline.evaluate(str(tmp_path / "astar_dwa"), world)
        assert "episodes:=%d" % whole in launched[-1]
        assert cut_short_why({"episodes": whole}, world) is None
    assert cut_short_why({"episodes": 32}, "sparse") == \
        "eval_sparse.json holds 32 of the 64 episodes: an evaluation cut short"


def test_a_cloud_grids_baseline_plans_on_the_projected_clouds_costmap(tmp_path, launched):
    for name in ("astar_dwa", "sac_dense_s0"):
        with pytest.raises(Launched):
            pipeline.evaluate_all(str(tmp_path), worlds=["sparse"], only=[name], baseline_state_source="cloud",
                                  min_steps=0) if name == "astar_dwa" else \
                pipeline.evaluate(str(tmp_path / name), "sparse")
    assert "state_source:=cloud" in launched[0] and "policy:=astar_dwa" in launched[0]
    assert not any(a.startswith("state_source:=") for a in launched[1])  # a run: as it was trained
    recipe = load_recipe(os.path.join(REPO, "config", "grids", "cloud.yaml"))
    assert recipe.validate() is None and recipe.baseline_state_source == "cloud"
    args = cli.parse(["evaluate", "--grid", os.path.join(REPO, "config", "grids", "cloud.yaml")])
    assert args.baseline_state_source == "cloud"


def test_a_dynamic_grid_evaluates_the_velocity_aware_baseline_beside_the_plain_one(tmp_path, launched):
    recipe = load_recipe(os.path.join(REPO, "config", "grids", "dynamic.yaml"))
    assert recipe.validate() is None and recipe.baselines == ["astar_dwa", "astar_dwa_tracked"]
    for command in ("evaluate", "status", "all"):
        args = cli.parse([command, "--grid", os.path.join(REPO, "config", "grids", "dynamic.yaml")])
        assert args.baselines == ["astar_dwa", "astar_dwa_tracked"], command
    assert cli.parse(["evaluate"]).baselines == ["astar_dwa"]  # elsewhere the plain one alone, as before
    # Asked for by name, the variant is evaluated as a baseline: its own policy, no run directory needed.
    with pytest.raises(Launched):
        pipeline.evaluate_all(str(tmp_path), worlds=["sparse"], only=["astar_dwa_tracked"], min_steps=0)
    assert "policy:=astar_dwa_tracked" in launched[0]
    text = st.status(str(tmp_path), ["sac"], ["dense"], [0], 1000, baselines=recipe.baselines)
    assert "| astar_dwa_tracked | — | — |" in text and "0 of 1 runs trained" in text
    assert "0 of 3 (baselines included)" in text
    bad = tmp_path / "config" / "grids" / "bad.yaml"
    bad.parent.mkdir(parents=True)
    bad.write_text("baselines: [move_base]\n")
    with pytest.raises(ValueError, match="bad.yaml: baselines: move_base"):
        load_recipe(str(bad))


class FakeProcess:
    """Ends at its `polls`-th poll, when `finish` leaves on disk what the real process would have."""

    def __init__(self, polls, finish, exit_code=0):
        self.polls, self.finish, self.exit_code, self.returncode = polls, finish, exit_code, None

    def poll(self):
        self.polls -= 1
        if self.returncode is None and self.polls <= 0:
            self.finish()
            self.returncode = self.exit_code
        return self.returncode


def test_a_grid_keeps_jobs_processes_busy_evaluating_each_finished_run_first(tmp_path, monkeypatch):
    monkeypatch.setattr(scheduler.time, "sleep", lambda s: None)
    runs = tmp_path / "runs"
    make_run(runs, "sac", "dense", 0, (64, 56), evaluations=False)  # trained before, never evaluated
    events, polls = [], {"sac_dense_s1": 2, "td3_dense_s0": 6, "td3_dense_s1": 9}

    def launch_training(name, algorithm, reward, seed, steps, world, guidance, rewards_file, config_file,
                        perturb_file):
        assert (steps, world, guidance) == (110000, "train", "direct")
        events.append(("train", name))

        def finish():
            algorithm, reward, seed = name.split("_")
            make_run(runs, algorithm, reward, int(seed[1:]), (60, 50), evaluations=False)
            events.append(("trained", name))
        return FakeProcess(polls[name], finish)

    def launch_evaluation(name, steps):
        assert steps == 110000
        events.append(("evaluate", name))

        def finish():
            write_evaluations(runs / name, (63, 55))
            (runs / name / "selected.pt").write_bytes(b"x")
            events.append(("evaluated", name))
        return FakeProcess(3, finish, exit_code=1 if name == "td3_dense_s1" else 0)

    failed = scheduler.train(str(runs), ["sac", "td3"], ["dense"], [0, 1], 110000, launch_training,
                             launch_evaluation, capacity=lambda: 2, evaluate_finished=True)
    assert [e[1] for e in events if e[0] == "train"] == ["sac_dense_s1", "td3_dense_s0", "td3_dense_s1"]
    # The baseline and what was trained before are evaluated from the start; each run once its training ends.
    # td3_dense_s1's evaluation fails, and is tried once more.
    assert [e[1] for e in events if e[0] == "evaluate"] == ["astar_dwa", "sac_dense_s0", "sac_dense_s1",
                                                            "td3_dense_s0", "td3_dense_s1", "td3_dense_s1"]
    for name in polls:
        assert events.index(("trained", name)) < events.index(("evaluate", name))
    # Never more than two (jobs) processes; a waiting evaluation starts before the next training.
    in_flight, training, waiting = 0, 0, 2  # the baseline and sac_dense_s0 wait from the start
    for kind, _ in events:
        if kind == "train":
            assert waiting == 0
        training += {"train": 1, "trained": -1}.get(kind, 0)
        in_flight += {"evaluate": 1, "evaluated": -1}.get(kind, 0)
        waiting += {"trained": 1, "evaluate": -1}.get(kind, 0)
        assert training + in_flight <= 2
    assert events[:2] == [("evaluate", "astar_dwa"), ("evaluate", "sac_dense_s0")]
    # td3_dense_s1's evaluation left its files but exited non-zero: it is the one reported unfinished.
    assert failed == ["td3_dense_s1"]


def test_a_trainer_that_died_resumes_while_it_gets_further_then_is_named_and_not_evaluated(tmp_path, monkeypatch,
                                                                                            capsys):
    monkeypatch.setattr(scheduler.time, "sleep", lambda s: None)
    runs = tmp_path / "runs"
    make_run(runs, "sac", "dense", 0, (64, 56))
    (runs / "astar_dwa").mkdir()
    write_evaluations(runs / "astar_dwa", (64, 62))
    evaluations, launches = [], []
    deaths = iter([12000, 14000, 14000])  # one further, then where it died before

    def launch_training(name, *_):
        launches.append((name, (runs / name / "checkpoint.pt").exists()))
        reached = next(deaths)

        def died():  # after one evaluation at 10,000 steps; roslaunch still exits 0
            d = runs / "sac_slam_s0"
            if not d.exists():
                make_run(runs, "sac", "slam", 0, (0, 0), steps=20000, evaluations=False)
            (d / "evals.csv").write_text("total_steps,wall_s,eval/success_rate\n10000,300.0,0.1\n")
            (d / "episodes.csv").write_text("episode,total_steps\n1,500\n2,%d\n" % reached)
            (d / "checkpoint.pt").write_bytes(b"x")
            for old in d.glob("buffer_*.npz"):  # as the trainer's save: the checkpoint's buffer only
                old.unlink()
            (d / "buffer_0010000.npz").write_bytes(b"x")
        return FakeProcess(2, died)

    failed = scheduler.train(str(runs), ["sac"], ["dense", "slam"], [0], 110000, launch_training,
                             lambda name, steps: evaluations.append(name) or FakeProcess(1, lambda: None),
                             capacity=lambda: 2, evaluate_finished=True)
    assert failed == ["sac_slam_s0"] and "sac_slam_s0" not in evaluations
    # New, then resumed from its checkpoint twice.
    assert launches == [("sac_slam_s0", False), ("sac_slam_s0", True), ("sac_slam_s0", True)]
    out = capsys.readouterr().out
    assert "train sac_slam_s0 (resume from its checkpoint at 10000 steps)" in out
    assert "sac_slam_s0: stopped at 12000 of 110000 steps (exit 0); starting it again" in out
    assert "sac_slam_s0: stopped at 14000 of 110000 steps (exit 0); starting it again" in out
    assert ("sac_slam_s0: stopped at 14000 of 110000 steps, no further than before this start (exit 0); run the same "
            "command again to resume it") in out


def test_the_grid_logs_its_progress_and_when_its_training_would_end(monkeypatch, capsys):
    monkeypatch.setattr(scheduler.time, "monotonic", lambda: 4200.0)
    start = (600.0, 784000)
    assert scheduler.progress(start, (3600.0, 1000000), 1043200, 4050000, 3, 1, 4) == (4200.0, 1043200)
    # The end comes from the rate since the start, 72 steps/s: 3,006,800 steps left take 41,761 s.
    assert "grid: 1043200 of 4050000 steps trained (26 %); 72.0 steps/s over the last 10 min in 3 trainings, " \
           "72.0 over 1 h 00 min, so it ends in about 11 h 36 min; evaluations: 1 running, 4 waiting" in \
           capsys.readouterr().out
    # Ten minutes of evaluations alone train nothing; the end still comes from the whole stretch.
    scheduler.progress(start, (3600.0, 1043200), 1043200, 4050000, 0, 2, 0)
    assert "0.0 steps/s over the last 10 min in 0 trainings, 72.0 over 1 h 00 min, so it ends in about 11 h 36 min;" \
        in capsys.readouterr().out
    # A run resumed from its checkpoint drops the episodes it had logged after it: no rate, no end.
    scheduler.progress((3600.0, 1050000), (3600.0, 1050000), 1043200, 4050000, 1, 0, 0)
    assert "1043200 of 4050000 steps trained (26 %); 0.0 steps/s over the last 10 min in 1 training, 0.0 over " \
           "10 min; evaluations: 0 running, 0 waiting" in capsys.readouterr().out


def test_publish_copies_the_small_files_of_finished_evaluated_runs_only(tmp_path, capsys):
    runs, dest = tmp_path / "runs", tmp_path / "policies"
    make_run(runs, "sac", "dense", 0, (64, 50), picked=(55000, 0.9))
    make_run(runs, "td3", "slam", 0, (60, 40), steps=20000)
    pipeline.publish(str(runs), str(dest), 110000)
    assert sorted(os.listdir(dest)) == ["sac_dense_s0"]
    got = set(os.listdir(dest / "sac_dense_s0"))
    assert {"selected.pt", "validation.csv", "config.yaml", "evals.csv", "eval_sparse.json",
            "eval_cluttered.json"} <= got
    assert not [f for f in got if f.startswith("buffer")] and "best.pt" not in got
    make_run(runs, "sac", "dense", 1, (64, 50))  # trained before validation: its best.pt is the policy
    pipeline.publish(str(runs), str(dest), 110000)
    assert "best.pt" in os.listdir(dest / "sac_dense_s1") and "selected.pt" not in os.listdir(dest / "sac_dense_s1")
    # Mid-grid: one run trained but waiting for its validation, one validated but not yet on the test worlds.
    (make_run(runs, "ddpg", "dense", 0, (0, 0), evaluations=False) / "evals").mkdir()
    make_run(runs, "ddpg", "slam", 0, (0, 0), picked=(55000, 0.5), evaluations=False)
    pipeline.publish(str(runs), str(dest), 110000)
    assert sorted(os.listdir(dest)) == ["sac_dense_s0", "sac_dense_s1"]
    out = capsys.readouterr().out
    assert "not published: ddpg_dense_s0 (not validated)" in out
    assert "not published: ddpg_slam_s0 (not evaluated on sparse, cluttered)" in out


def cut_short(run_dir, world, episodes=40):
    """eval_<world>.json as an evaluation stopped after `episodes` leaves it: its bag scored as far as it went."""
    path = run_dir / ("eval_%s.json" % world)
    summary = json.loads(path.read_text())
    summary["bags"][0]["totals"].update(episodes=episodes, goal=1)
    path.write_text(json.dumps(summary))


def test_an_evaluation_cut_short_is_not_counted_published_or_reported(tmp_path, monkeypatch, capsys):
    runs = tmp_path / "runs"
    run = make_run(runs, "td3", "sparse", 2, (29, 19), picked=(110000, 0.4))
    cut_short(run, "sparse")
    assert not st.evaluated(str(run))
    text = st.status(str(runs), ["td3"], ["sparse"], [2], 110000)
    assert "| td3_sparse_s2 | 110000/110000 | picked 110k (40 %) | 1/40 (cut short) | 19/64 |" in text
    assert "0 of 2 (baseline included) evaluated" in text
    pipeline.publish(str(runs), str(tmp_path / "policies"), 110000)
    assert "not published: td3_sparse_s2 (eval_sparse.json holds 40 of the 64 episodes: an evaluation cut short)" \
        in capsys.readouterr().out
    assert not (tmp_path / "policies").exists()
    with pytest.raises(ValueError, match="td3_sparse_s2: eval_sparse.json holds 40 of the 64 episodes"):
        collect.collect(str(runs))
    # The grid evaluates that world again, and leaves the whole one be.
    calls = []
    monkeypatch.setattr(pipeline, "evaluate", lambda run_dir, world, episodes=64, guidance="", state_source="":
                        calls.append(world) or {"goal": 29, "episodes": 64})
    pipeline.evaluate_all(str(runs), baseline=False, min_steps=110000)
    assert calls == ["sparse"]
    assert "td3_sparse_s2: eval_sparse.json holds 40 of the 64 episodes: an evaluation cut short; evaluating it " \
        "again" in capsys.readouterr().out


def test_an_evaluation_whose_launch_ended_early_writes_nothing(tmp_path, monkeypatch):
    run = make_run(tmp_path, "td3", "sparse", 2, (29, 19), picked=(110000, 0.4), evaluations=False)
    launched = []

    class Ended:
        def wait(self):
            return 0

    def start_launch(args, out):
        launched.append(args)
        out.write("[evaluator-2] process has died\n")
        return Ended()

    def evaluate_bag(cmd, **kwargs):  # scores the 40 episodes the bag got to
        out = cmd[cmd.index("--out") + 1]
        os.makedirs(out)
        with open(os.path.join(out, "summary.json"), "w") as f:
            json.dump({"bags": [{"bag": cmd[3], "episodes": [], "totals": {"episodes": 40, "goal": 12}}]}, f)
        return subprocess.CompletedProcess(cmd, 0, "", "")
    monkeypatch.setattr(pipeline, "start_launch", start_launch)
    monkeypatch.setattr(pipeline.subprocess, "run", evaluate_bag)
    with pytest.raises(RuntimeError, match=r"ended after 40 of 64 episodes; nothing written(.|\n)*process has died"):
        pipeline.evaluate(str(run), "sparse")
    assert "episodes:=64" in launched[0] and not (run / "eval_sparse.json").exists()


STOPPABLE = """
import signal, sys, time
def stopped(*_):
    open(sys.argv[1] + ".stopped", "w").close()
    sys.exit(0)
signal.signal(signal.SIGINT, stopped)
open(sys.argv[1] + ".ready", "w").close()
time.sleep(120)
"""


def start_stoppable(marker):
    """A child in a process group of its own, as start_launch starts roslaunch, that notes the SIGINT it gets."""
    return subprocess.Popen([sys.executable, "-c", STOPPABLE, str(marker)], start_new_session=True)


def test_a_stopped_grid_stops_its_trainings_and_evaluations(tmp_path, monkeypatch, capsys):
    runs = tmp_path / "runs"
    make_run(runs, "sac", "dense", 0, (0, 0), picked=(110000, 0.9), evaluations=False)
    procs = []

    def launch(marker):
        procs.append(start_stoppable(marker))
        return procs[-1]
    sleep = time.sleep

    def interrupted(seconds):  # Ctrl-C while the grid waits for its three children
        monkeypatch.setattr(scheduler.time, "sleep", sleep)
        while not all(os.path.exists("%s.ready" % m) for m in ("astar_dwa", "sac_dense_s0", "sac_dense_s1")):
            sleep(0.05)
        raise KeyboardInterrupt
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(scheduler.time, "sleep", interrupted)
    with pytest.raises(KeyboardInterrupt):
        scheduler.train(str(runs), ["sac"], ["dense"], [0, 1], 110000, lambda *_: launch("sac_dense_s1"),
                        lambda name, steps: launch(name), capacity=lambda: 3, evaluate_finished=True)
    assert len(procs) == 3 and all(p.poll() == 0 for p in procs)
    assert sorted(f for f in os.listdir(tmp_path) if f.endswith(".stopped")) == [
        "astar_dwa.stopped", "sac_dense_s0.stopped", "sac_dense_s1.stopped"]
    assert "stopping 1 trainings and 2 evaluations; the same command resumes them" in capsys.readouterr().out


def test_an_evaluation_stopped_while_it_waits_stops_its_launch(tmp_path):
    child = start_stoppable(tmp_path / "roslaunch")

    class StoppedWhileWaiting:
        """The launch, seen from an evaluation that gets Ctrl-C (or SIGTERM) while it waits on it."""
        pid = child.pid

        def wait(self, timeout=None):
            if timeout is None:
                while not (tmp_path / "roslaunch.ready").exists():
                    time.sleep(0.05)
                raise KeyboardInterrupt
            return child.wait(timeout)

        def poll(self):
            return child.poll()
    with pytest.raises(KeyboardInterrupt):
        pipeline.wait_launch(StoppedWhileWaiting())
    assert child.poll() == 0 and (tmp_path / "roslaunch.stopped").exists()


def test_validation_picks_success_then_fewer_collisions_then_the_later_agent():
    from drl_nav.rl.validation import pick

    rows = [{"total_steps": s, "eval/success_rate": g, "eval/collision_rate": c}
            for s, g, c in [(50000, 0.9, 0.1), (60000, 0.9, 0.0), (70000, 0.8, 0.0), (80000, 0.9, 0.0)]]
    assert pick(rows)["total_steps"] == 80000
    rows[3]["eval/collision_rate"] = 0.05
    assert pick(rows)["total_steps"] == 60000


def test_the_pick_pools_the_validation_worlds_and_refuses_stale_ones():
    from drl_nav.rl.validation import StaleValidation, combine, parse_worlds, pick

    found = [(50000, "/r/evals/0050000.pt", "aa"), (60000, "/r/evals/0060000.pt", "bb")]

    def rows(successes, collisions, episodes, digests=("aa", "bb")):
        return [{"total_steps": s, "checkpoint": d, "episodes": episodes, "eval/success_rate": g,
                 "eval/collision_rate": c, "eval/mean_return": 100 * g, "eval/mean_steps": 200.0}
                for s, d, g, c in zip((50000, 60000), digests, successes, collisions)]

    # 60k leads in the cluttered world and loses more in the open one: pooled, 50k is the better driver.
    per_world = {"validation": rows((0.90, 0.97), (0.1, 0.03), 32), "validation_open": rows((1.0, 0.8), (0, 0.2), 32)}
    combined = combine(found, per_world)
    assert [round(r["eval/success_rate"], 4) for r in combined] == [0.95, 0.885]
    assert combined[1]["validation/success_rate"] == 0.97 and combined[1]["validation_open/success_rate"] == 0.8
    assert pick(combined)["path"] == "/r/evals/0050000.pt"
    # Unequal episode counts weigh each world by its episodes.
    per_world["validation_open"] = rows((1.0, 0.8), (0, 0.2), 96)
    assert round(combine(found, per_world)[0]["eval/success_rate"], 4) == 0.975
    with pytest.raises(StaleValidation, match="validation_open"):
        combine(found, dict(per_world, validation_open=rows((1, 1), (0, 0), 32, digests=("aa", "cc"))))
    with pytest.raises(StaleValidation, match="validation"):
        combine(found, {"validation": rows((1, 1), (0, 0), 32)[:1]})  # a candidate kept since
    assert parse_worlds("validation, validation_open") == ("validation", "validation_open")
    with pytest.raises(ValueError, match="distinct world names"):
        parse_worlds("validation validation")


def test_a_run_trained_past_its_pick_is_validated_again_before_its_tests(tmp_path, monkeypatch, capsys):
    runs = tmp_path / "runs"
    run = make_run(runs, "sac", "dense", 0, (63, 57), picked=(110000, 0.94))
    (run / "evals").mkdir()
    for steps in (50000, 55000, 110000):  # 50,000: validation.csv's make_run rows start at 55,000
        (run / "evals" / ("%07d.pt" % steps)).write_bytes(b"x")
    with open(run / "validation.csv", "a") as f:
        f.write("50000,0.1,0\n")
    assert not st.pick_is_due(str(run)) and st.evaluated(str(run))
    # Resumed to a larger budget: the agent it kept since was no candidate of its pick.
    (run / "evals" / "0120000.pt").write_bytes(b"x")
    with open(run / "evals.csv", "a") as f:
        f.write("120000,700.0,0.97\n")
    assert st.pick_is_due(str(run)) and not st.evaluated(str(run))
    assert "| sac_dense_s0 | 120000/120000 | " in st.status(str(runs), ["sac"], ["dense"], [0], 120000)
    assert "picked" not in st.status(str(runs), ["sac"], ["dense"], [0], 120000)
    pipeline.publish(str(runs), str(tmp_path / "policies"), 120000)
    assert "not published: sac_dense_s0 (not validated)" in capsys.readouterr().out
    calls = []

    def validate(run_dir, fresh=False, worlds=()):
        calls.append(("validate", fresh, sorted(os.listdir(run_dir))))
        return {"total_steps": "120000", "eval/success_rate": "0.97"}

    def evaluate(run_dir, world, episodes=64, guidance="", state_source=""):
        calls.append(("evaluate", world))
        return {"goal": 64, "episodes": 64}
    monkeypatch.setattr(pipeline, "validate", validate)
    monkeypatch.setattr(pipeline, "evaluate", evaluate)
    pipeline.evaluate_all(str(runs), baseline=False, min_steps=120000)
    # Not afresh: the validator judges only the new agent. The old pick's test-world numbers are stale.
    assert calls[0][:2] == ("validate", False) and "eval_sparse.json" in calls[0][2]
    assert calls[1:] == [("evaluate", "sparse"), ("evaluate", "cluttered")]


def test_status_tells_how_far_each_run_has_got(tmp_path):
    from drl_nav.rl import validation as vn

    make_run(tmp_path, "sac", "dense", 0, (64, 59), picked=(110000, 0.97))
    half = make_run(tmp_path, "td3", "dense", 0, (0, 0))
    for world in names.WORLDS:
        os.remove(half / ("eval_%s.json" % world))
    (half / "evals").mkdir()
    for steps in (50000, 60000, 70000):
        (half / "evals" / ("%07d.pt" % steps)).write_bytes(b"x")
    row = {"total_steps": 50000, "eval/success_rate": 0.5, "eval/collision_rate": 0.0, "eval/mean_return": 1.0,
           "eval/mean_steps": 100.0, "episodes": 32, "checkpoint": "abc"}
    vn.write_world_results(str(half), "validation", [row, dict(row, total_steps=60000), dict(row, total_steps=70000)])
    vn.write_world_results(str(half), "validation_open", [row], partial=True)
    early = tmp_path / "ddpg_dense_s0"
    early.mkdir()
    (early / "episodes.csv").write_text("episode,total_steps\n0,120\n1,2345\n")
    text = st.status(str(tmp_path), ["sac", "td3", "ddpg"], ["dense"], [0], 110000)
    assert "| sac_dense_s0 | 110000/110000 | picked 110k (97 %) | 64/64 | 59/64 | — |" in text
    assert "| td3_dense_s0 | 110000/110000 | validation 3/3, validation_open 1/3 | — | — | — |" in text
    assert "| ddpg_dense_s0 | 2345/110000 | — | — | — | — |" in text
    assert "| astar_dwa | — | — | — | — | — |" in text
    assert text.endswith("2 of 3 runs trained to 110000 steps, 1 validated, 1 of 4 (baseline included) evaluated on "
                         "every test world (sparse, cluttered).")
    # On Ray: where each task runs, from the grid's state file, and its last progress line.
    line = "grid: 2345 of 330000 steps trained (1 %); ... so it ends in about 2 h 10 min"
    state = {"tasks": {"ddpg_dense_s0": {"kind": "train", "node_ip": "10.0.0.2", "attempt": 2, "state": "running",
                                         "since": time.time() - 190},
                       "sac_dense_s0": {"kind": "evaluate", "node_ip": "10.0.0.3", "attempt": 1, "state": "ended",
                                        "since": time.time() - 900}},
             "progress": {"line": line, "eta_s": 7800.0, "at": time.time() - 125}}
    text = st.status(str(tmp_path), ["sac", "td3", "ddpg"], ["dense"], [0], 110000, cluster=state)
    assert "| ddpg_dense_s0 | 2345/110000 | — | — | — | training on 10.0.0.2 (attempt 2, 3 min) |" in text
    assert "| sac_dense_s0 | 110000/110000 | picked 110k (97 %) | 64/64 | 59/64 | — |" in text
    assert text.endswith("Last progress, 2 min ago: " + line)


@pytest.mark.parametrize("argv, said", [
    (["train", "--jobs", "0"], "argument --jobs: 0: must be >= 1"),
    (["train", "--seeds", "-1"], "-1: must be >= 0"),
    (["status", "--steps", "many"], "'many' is not a whole number"),
    (["publish"], "publish needs --to (or --grid)"),
])
def test_bad_arguments_are_refused_with_their_value(argv, said, capsys):
    with pytest.raises(SystemExit) as e:
        cli.parse(argv)
    assert e.value.code == 2 and said in capsys.readouterr().err


@pytest.mark.parametrize("name", ["train", "evaluate", "status", "publish", "carry", "report", "all"])
def test_every_subcommand_has_help(name, capsys):
    with pytest.raises(SystemExit) as e:
        cli.main([name, "--help"])
    assert e.value.code == 0 and "usage" in capsys.readouterr().out


def test_the_guided_rewards_are_the_shipped_ones_but_for_the_smoothness_weight():
    """config/rewards_guided.yaml changes only the dense reward's smoothness weight, and over config/rewards.yaml
    it gives results/pilots/doors_guided/rewards.yaml, the whole file the grid's first runs were started with."""
    def load(*path):
        with open(os.path.join(REPO, *path)) as f:
            return yaml.safe_load(f)

    assert load("config", "rewards_guided.yaml") == {"dense": {"smooth": 0.5}}
    guided = load_config(os.path.join(REPO, "config", "rewards_guided.yaml"))
    assert guided == load("results", "pilots", "doors_guided", "rewards.yaml")
    assert guided["dense"]["smooth"] == 0.5 and load("config", "rewards.yaml")["dense"]["smooth"] == 0.05


def test_the_grid_recipes_say_what_the_makefile_flags_said(tmp_path):
    rest = load_recipe(os.path.join(REPO, "config", "grids", "rest.yaml"))
    assert (rest.steps, rest.world, rest.guidance, rest.jobs) == (150000, "train_doors_near", "path", 2)
    assert rest.publish == os.path.join(os.path.abspath(REPO), "results", "grids", "rest")
    assert [os.path.basename(c) for c in rest.report.compare] == ["thesis_method", "initial_zero", "randomised"]
    thesis = load_recipe(os.path.join(REPO, "config", "grids", "thesis_method.yaml"))
    assert (thesis.world, thesis.guidance, thesis.train_config, thesis.rewards_config) == ("train", "direct", "", "")
    # The grid with memory is the thesis's method but for the memory its pilot chose, and meets the third condition
    # and the worlds with movers, beside both baselines.
    memory = load_recipe(os.path.join(REPO, "config", "grids", "memory.yaml"))
    assert (memory.world, memory.guidance, memory.rewards_config, memory.steps) == ("train", "direct", "", 0)
    assert sorted(memory.grid()) == [("ddpg", "dense"), ("sac", "dense"), ("sac", "slam"), ("sac", "sparse"),
                                     ("td3", "dense")]
    assert memory.test_worlds == ["sparse", "cluttered", "corridors", "sparse_dynamic", "crowd"]
    assert memory.seeds == [0, 1, 2] and memory.baselines == ["astar_dwa", "astar_dwa_tracked"]
    chosen = load_train_file(memory.train_config)
    assert chosen.memory.kind == "stack" and chosen.steps == 110000 and chosen.hidden == [128, 128]
    assert [os.path.basename(c) for c in memory.report.compare] == ["thesis_method", "rest"]
    args = cli.parse(["all", "--grid", os.path.join(REPO, "config", "grids", "rest.yaml"), "--jobs", "1"])
    assert (args.jobs, args.steps, args.world, args.config_file) == (1, 150000, "train_doors_near",
                                                                    rest.train_config)
    bad = tmp_path / "config" / "grids" / "bad.yaml"
    bad.parent.mkdir(parents=True)
    bad.write_text("algorithms: [ppo]\n")
    with pytest.raises(ValueError, match="bad.yaml: algorithms: ppo"):
        load_recipe(str(bad))


def test_each_test_world_has_the_episodes_a_whole_evaluation_holds():
    from drl_nav.common.episodes import load_episodes

    for world in names.WORLDS:
        assert len(load_episodes(os.path.join(REPO, "worlds", world + ".episodes.yaml"))) == names.TEST_EPISODES


def git(repo, *args):
    return subprocess.run(["git", "-C", str(repo)] + list(args), check=True, capture_output=True, text=True).stdout


def test_carry_stages_what_a_clone_needs_to_resume_and_unstages_what_it_no_longer_needs(tmp_path):
    repo = tmp_path / "repo"
    runs = repo / "runs" / "g"
    runs.mkdir(parents=True)
    git(repo, "init", "-q")
    (repo / ".gitignore").write_text("/runs/\n")
    done = make_run(runs, "sac", "dense", 0, [60, 50], steps=110000, picked=(110000, 0.9))
    going = make_run(runs, "td3", "dense", 0, [0, 0], steps=50000, evaluations=False)
    for d in (done, going):
        (d / "checkpoint.pt").write_bytes(b"ckpt")
        (d / "evals").mkdir()
        (d / "evals" / "0050000.pt").write_bytes(b"agent")
    (going / "buffer_0110000.npz").rename(going / "buffer_0050000.npz")
    (going / "checkpoint.pt.tmp123").write_bytes(b"half")
    (runs / "td3_dense_s0.train.log").write_text("training\n")
    (runs / "cluster.json").write_text("{}")

    staged, unstaged, size = carry_grid(runs)
    names_ = set(git(repo, "diff", "--cached", "--name-only").split())
    assert names_ == set(staged) and not unstaged and size > 0
    assert {"runs/g/td3_dense_s0/buffer_0050000.npz", "runs/g/td3_dense_s0/evals/0050000.pt",
            "runs/g/td3_dense_s0/checkpoint.pt", "runs/g/td3_dense_s0.train.log",
            "runs/g/sac_dense_s0/selected.pt", "runs/g/sac_dense_s0/eval_sparse.json"} <= names_
    # A trained run's buffer and a picked run's candidates stay here; temporaries and the grid's state too.
    assert not {"runs/g/sac_dense_s0/buffer_0110000.npz", "runs/g/sac_dense_s0/evals/0050000.pt",
                "runs/g/td3_dense_s0/checkpoint.pt.tmp123", "runs/g/cluster.json"} & names_
    git(repo, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "half way")

    # The run goes on to its budget and is picked: its buffer and candidates leave the repository, not the disk.
    with open(going / "evals.csv", "a") as f:
        f.write("110000,900.0,0.9\n")
    (going / "selected.pt").write_bytes(b"x")
    (going / "validation.csv").write_text("total_steps,eval/success_rate,selected\n110000,0.9,1\n")
    staged, unstaged, _ = carry_grid(runs)
    assert set(unstaged) == {"runs/g/td3_dense_s0/buffer_0050000.npz", "runs/g/td3_dense_s0/evals/0050000.pt"}
    assert (going / "buffer_0050000.npz").exists()
    git(repo, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "trained")
    clone = tmp_path / "clone"
    subprocess.run(["git", "clone", "-q", str(repo), str(clone)], check=True)
    copy = RunDir(clone / "runs" / "g" / "td3_dense_s0")
    assert copy.trained_steps() == 110000 and copy.exists("selected.pt") and not copy.exists("evals")


def carry_grid(runs):
    from drl_nav.experiments.carry import carry
    return carry(str(runs), 110000)


def test_carry_refuses_a_runs_folder_outside_a_work_tree(tmp_path):
    from drl_nav.experiments.carry import carry
    (tmp_path / "runs").mkdir()
    with pytest.raises(RuntimeError, match="not inside a git work tree"):
        carry(str(tmp_path / "runs"), 1000)
