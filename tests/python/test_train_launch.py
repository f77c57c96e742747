"""`roslaunch drl_nav train.launch` end to end on a short run: the run
directory it writes, refusals that leave nothing behind, and resume."""
import csv
import os
import shutil
import subprocess

import pytest
import torch
import yaml

from drl_nav.ros import launch as rosenv

TINY = {"steps": 300, "start_steps": 150, "batch_size": 32, "hidden": [16, 16], "eval_every": 0,
        "checkpoint_every": 100, "buffer_size": 5000, "log_every_updates": 20,
        "env": {"max_steps": 40, "curriculum_start": 3.0, "curriculum_steps": 1000}}


def launch(tmp_path, shell=None, **args):
    """shell: the environment variables to set or (None) to unset on top of the loopback ones."""
    port = rosenv.free_port()
    cmd = ["roslaunch", "-p", str(port), "drl_nav", "train.launch"] + ["%s:=%s" % kv for kv in args.items()]
    log = tmp_path / ("launch_%d.log" % port)
    env = rosenv.loopback_env(port)
    for name, value in (shell or {}).items():
        if value is None:
            env.pop(name, None)
        else:
            env[name] = value
    with open(log, "w") as out:
        subprocess.run(cmd, env=env, stdout=out, stderr=subprocess.STDOUT, timeout=300)
    return log.read_text()


@pytest.fixture
def tiny_config(tmp_path):
    path = tmp_path / "tiny.yaml"
    path.write_text(yaml.safe_dump(TINY))
    return str(path)


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def test_short_run_writes_the_run_directory_and_resumes(tmp_path, tiny_config):
    run = tmp_path / "run"
    # As `roslaunch` typed in a shell starts it: no BLAS thread variable, or one that asks for more threads.
    out = launch(tmp_path, shell={"OPENBLAS_NUM_THREADS": None, "OMP_NUM_THREADS": "4"}, algorithm="td3",
                 reward="dense", seed=3, run_dir=run, config=tiny_config)
    # What the trainer's own OpenBLAS and torch report, from inside the node.
    assert "trainer: threads: OpenBLAS 1, torch 1 (DRL_NAV_THREADS=1)" in out
    assert "mapper (drl_nav/mapper_node)" in out  # the dense reward reads the map's information gain
    for name in ("config.yaml", "episodes.csv", "updates.csv", "evals.csv", "checkpoint.pt", "best.pt",
                 "buffer_0000300.npz", "curves.png"):
        assert (run / name).exists(), name
    resolved = yaml.safe_load((run / "config.yaml").read_text())
    assert (resolved["algorithm"], resolved["reward"], resolved["seed"]) == ("td3", "dense", 3)
    assert resolved["rewards"]["dense"]["goal"] == 200.0
    episodes = rows(run / "episodes.csv")
    assert int(episodes[-1]["total_steps"]) == 300
    assert {"reward/progress", "reward/smooth", "reward/velocity", "reward/laser", "reward/map"} <= set(episodes[0])
    assert all(e["outcome"] in ("goal", "collision", "timeout", "cut") for e in episodes)
    assert rows(run / "evals.csv")[-1]["eval/success_rate"] != ""

    first_wall = float(rows(run / "evals.csv")[-1]["wall_s"])
    out = launch(tmp_path, algorithm="td3", reward="dense", resume=run, steps=450, world="sparse")
    assert "was trained in world train, not sparse (pass world:=train)" in out
    # Nor with a domain randomisation it was not trained with (nor, the other way, without its own).
    perturb = os.path.join(os.path.dirname(__file__), "..", "..", "config", "perturb.yaml")
    out = launch(tmp_path, algorithm="td3", reward="dense", resume=run, steps=450, perturb=perturb)
    assert "was trained with the domain randomisation none, not {" in out and "none, for this run" in out
    launch(tmp_path, algorithm="td3", reward="dense", resume=run, steps=450)
    episodes = rows(run / "episodes.csv")
    assert int(episodes[-1]["total_steps"]) == 450
    evals = rows(run / "evals.csv")
    assert len(evals) == 2
    # Wall time carries on from the first session's instead of starting again at zero.
    assert float(evals[-1]["wall_s"]) > first_wall


def test_the_sparse_reward_trains_without_a_mapper(tmp_path, tiny_config):
    run = tmp_path / "run"
    out = launch(tmp_path, algorithm="sac", reward="sparse", run_dir=run, config=tiny_config)
    assert "mapper (drl_nav/mapper_node)" not in out and "odometry jumped" not in out
    assert int(rows(run / "episodes.csv")[-1]["total_steps"]) == 300
    out = launch(tmp_path, algorithm="sac", reward="sparse", run_dir=tmp_path / "watched", config=tiny_config,
                 mapping="true")
    assert "mapper (drl_nav/mapper_node)" in out
    # The mapper only listens: the run beside it is the same run, episode for episode.
    def without_wall_time(path):
        return [{k: v for k, v in row.items() if k != "wall_s"} for row in rows(path)]
    assert without_wall_time(tmp_path / "watched" / "episodes.csv") == without_wall_time(run / "episodes.csv")


def test_a_path_guided_run_starts_the_mapper_and_records_its_guidance_and_initial_action(tmp_path):
    run = tmp_path / "run"
    rest = tmp_path / "rest.yaml"
    rest.write_text(yaml.safe_dump(dict(TINY, env=dict(TINY["env"], initial_action="rest"))))
    out = launch(tmp_path, algorithm="sac", reward="sparse", guidance="path", run_dir=run, config=rest)
    assert "mapper (drl_nav/mapper_node)" in out  # the guide plans on the map, whatever the reward
    resolved = yaml.safe_load((run / "config.yaml").read_text())
    assert resolved["guidance"] == "path" and resolved["env"]["initial_action"] == "rest"
    assert int(rows(run / "episodes.csv")[-1]["total_steps"]) == 300
    # Resumed without its guidance, the sparse run would come up without the mapper its guide reads.
    out = launch(tmp_path, algorithm="sac", reward="sparse", resume=run, steps=350)
    assert "was trained with guidance path, not direct (pass guidance:=path)" in out
    assert int(rows(run / "episodes.csv")[-1]["total_steps"]) == 300


def test_bad_names_are_refused_and_nothing_is_written(tmp_path, tiny_config):
    out = launch(tmp_path, algorithm="ppo", run_dir=tmp_path / "a", config=tiny_config)
    assert "unknown 'ppo'" in out
    out = launch(tmp_path, reward="shaped", run_dir=tmp_path / "b", config=tiny_config)
    assert "unknown 'shaped'" in out
    out = launch(tmp_path, guidance="maybe", run_dir=tmp_path / "d", config=tiny_config)
    assert "guidance: unknown 'maybe'" in out
    assert not (tmp_path / "a").exists() and not (tmp_path / "b").exists() and not (tmp_path / "d").exists()
    if not torch.cuda.is_available():  # a GPU asked for where there is none
        out = launch(tmp_path, device="cuda", run_dir=tmp_path / "g", config=tiny_config)
        assert "device 'cuda': torch" in out and "(train.launch device:=)" in out
        assert not (tmp_path / "g").exists()
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(dict(TINY, batch_size="large")))
    out = launch(tmp_path, run_dir=tmp_path / "c", config=bad)
    assert "bad.yaml: batch_size must be a whole number, got 'large'" in out
    bad.write_text(yaml.safe_dump(dict(TINY, env=dict(TINY["env"], initial_action="moving"))))
    out = launch(tmp_path, run_dir=tmp_path / "e", config=bad)
    assert "bad.yaml: env.initial_action: unknown 'moving' (choose from zero, rest)" in out
    assert not (tmp_path / "c").exists() and not (tmp_path / "e").exists()
    # Arguments checked where they enter, each named with its value.
    shutil.copy(os.path.join(os.path.dirname(__file__), "..", "..", "worlds", "sparse.sdf"), tmp_path / "plain.sdf")
    for args, said in ((dict(steps="abc"), "steps:='abc': expected a whole number >= 0"),
                       (dict(steps=-5), "steps:=-5: expected a whole number >= 0 (0: the training config's)"),
                       (dict(resume="true"), "resume:=True: expected a path"),
                       # The simulator refuses it first, and roslaunch stops the trainer while it is importing torch.
                       (dict(seed=-1), "/sim/seed must be >= 0"),
                       (dict(resume=tmp_path / "nowhere"), "resume:=%s: not a run directory" % (tmp_path / "nowhere"))):
        out = launch(tmp_path, run_dir=tmp_path / "f", config=tiny_config, **args)
        assert said in out and "Traceback" not in out, out
    assert not (tmp_path / "f").exists()
    # A world without fixed episodes trains; its evaluations run episodes the simulator draws from fixed seeds.
    out = launch(tmp_path, run_dir=tmp_path / "plain_run", config=tiny_config, world=tmp_path / "plain.sdf",
                 reward="sparse")
    assert "has no fixed episodes (%s)" % (tmp_path / "plain.episodes.yaml") in out and "make_episodes" in out, out
    assert rows(tmp_path / "plain_run" / "evals.csv"), out


def test_a_run_stopped_before_its_first_checkpoint_starts_again_in_place(tmp_path, tiny_config):
    run = tmp_path / "run"
    out = launch(tmp_path, algorithm="td3", reward="sparse", run_dir=run, config=tiny_config, steps=60)
    assert (run / "checkpoint.pt").exists()
    (run / "checkpoint.pt").unlink()  # as if killed before its first checkpoint
    out = launch(tmp_path, algorithm="td3", reward="sparse", run_dir=run, config=tiny_config)
    assert "pass resume:=%s to go on with it" % run in out
    out = launch(tmp_path, algorithm="td3", reward="sparse", resume=run, steps=120)
    assert "has no checkpoint yet (stopped at step 60 of its logs, before the first): starting it again from step 0 " \
        "in place" in out
    episodes = rows(run / "episodes.csv")
    assert int(episodes[-1]["total_steps"]) == 120 and int(episodes[0]["total_steps"]) <= 40


def test_an_existing_run_is_not_overwritten(tmp_path, tiny_config):
    run = tmp_path / "taken"
    run.mkdir()
    (run / "episodes.csv").write_text("precious\n")
    out = launch(tmp_path, run_dir=run, config=tiny_config)
    assert "not empty" in out
    assert (run / "episodes.csv").read_text() == "precious\n"


def test_ctrl_c_leaves_a_loadable_checkpoint(tmp_path, tiny_config):
    import signal
    import time

    from drl_nav.agents import load_agent
    from drl_nav.agents.base import read_checkpoint

    run = tmp_path / "run"
    cfg = dict(TINY, steps=100000, checkpoint_every=0)  # only Ctrl-C writes a checkpoint
    (tmp_path / "long.yaml").write_text(yaml.safe_dump(cfg))
    port = rosenv.free_port()
    proc = subprocess.Popen(["roslaunch", "-p", str(port), "drl_nav", "train.launch", "algorithm:=sac",
                             "reward:=sparse", "run_dir:=%s" % run, "config:=%s" % (tmp_path / "long.yaml")],
                            env=rosenv.loopback_env(port), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    try:
        deadline = time.time() + 120
        while time.time() < deadline and (not (run / "episodes.csv").exists() or
                                          len((run / "episodes.csv").read_text().splitlines()) < 4):
            time.sleep(0.5)
        assert not (run / "checkpoint.pt").exists()
        os.killpg(proc.pid, signal.SIGINT)
        proc.wait(timeout=60)
    finally:
        rosenv.stop(proc)
    agent = load_agent(str(run / "checkpoint.pt"))
    _, meta = read_checkpoint(str(run / "checkpoint.pt"))
    assert agent.name == "sac" and meta["extra"]["total_steps"] > 0
    assert (run / meta["extra"]["buffer"]).exists() and meta["extra"]["buffer"].startswith("buffer_")
