"""Fault injection on train.launch: the trainer killed outright (kill -9) at random moments, among them while
it writes its checkpoint and replay buffer, and the simulator or the mapper killed under it. Each leaves a run
that resumes where its last checkpoint stood and finishes as one consistent run. (Ctrl-C of training:
test_train_launch; of an evaluation: test_evaluate_launch; bad arguments: both.)"""
import csv
import os
import signal
import subprocess
import time

import numpy as np
import pytest
import yaml

from drl_nav.agents import load_agent
from drl_nav.agents.base import read_checkpoint
from drl_nav.agents.replay_buffer import ReplayBuffer
from drl_nav.rl.env import ACT_DIM, OBS_DIM
from drl_nav.ros import launch as rosenv

# Writes often (every 20 steps) and a checkpoint of some size, so that a kill aimed at a write lands in one.
CONFIG = {"steps": 100000, "start_steps": 60, "batch_size": 32, "hidden": [64, 64], "eval_every": 0,
          "checkpoint_every": 20, "buffer_size": 20000, "log_every_updates": 20,
          "env": {"max_steps": 40, "curriculum_start": 3.0, "curriculum_steps": 1000}}


@pytest.fixture
def config(tmp_path):
    path = tmp_path / "faults.yaml"
    path.write_text(yaml.safe_dump(CONFIG))
    return str(path)


def start(tmp_path, **args):
    port = rosenv.free_port()
    log = open(tmp_path / ("launch_%d.log" % port), "w+")
    proc = subprocess.Popen(["roslaunch", "-p", str(port), "drl_nav", "train.launch"] +
                            ["%s:=%s" % kv for kv in args.items()], env=rosenv.loopback_env(port), stdout=log,
                            stderr=subprocess.STDOUT, start_new_session=True)
    return proc, log


def output(log):
    log.flush()
    log.seek(0)
    return log.read()


def node_pid(launch, name, log, timeout=120):
    """The pid of roslaunch's child node `name` (its command line carries __name:=<name>). The trainer's start
    (torch's import, the simulator's world) takes seconds on an idle machine and far longer on one whose cores are
    all taken; a roslaunch that exited first fails at once, with what it said."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        if launch.poll() is not None:
            raise AssertionError("roslaunch %d exited (%d) before node %s started:\n%s" % (
                launch.pid, launch.returncode, name, output(log)[-3000:]))
        for entry in os.listdir("/proc"):
            if not entry.isdigit():
                continue
            try:
                with open("/proc/%s/stat" % entry) as f:
                    ppid = int(f.read().rsplit(")", 1)[1].split()[1])
                with open("/proc/%s/cmdline" % entry, "rb") as f:
                    argv = f.read().split(b"\0")
            except (OSError, IndexError, ValueError):
                continue
            if ppid == launch.pid and ("__name:=%s" % name).encode() in argv:
                return int(entry)
        time.sleep(0.05)
    raise AssertionError("no node %s under roslaunch %d after %d s:\n%s" % (name, launch.pid, timeout,
                                                                         output(log)[-3000:]))


def wait_for(predicate, timeout, poll=0.1):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if predicate():
            return True
        time.sleep(poll)
    return False


def rows(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def writing(run):
    """A temporary of a checkpoint or buffer write in progress."""
    try:
        return any(".tmp" in name for name in os.listdir(run))
    except FileNotFoundError:
        return False


def consistent(run):
    """What a resume will find: (checkpoint steps or None, temporaries and orphan buffers left). Asserts that a
    checkpoint present loads, and that the buffer it names holds exactly the transitions of its steps."""
    names = os.listdir(run)
    leftovers = [n for n in names if ".tmp" in n]
    ckpt = run / "checkpoint.pt"
    if not ckpt.exists():
        return None, leftovers + [n for n in names if n.startswith("buffer_")]
    _, meta = read_checkpoint(str(ckpt))  # raises on a cut or corrupt file
    extra = meta["extra"]
    assert (run / extra["buffer"]).exists(), (names, extra["buffer"])
    buffer = ReplayBuffer(OBS_DIM, ACT_DIM, CONFIG["buffer_size"])
    buffer.load(str(run / extra["buffer"]))
    assert len(buffer) == min(extra["total_steps"], CONFIG["buffer_size"]), (len(buffer), extra["total_steps"])
    return extra["total_steps"], leftovers + [n for n in names if n.startswith("buffer_") and n != extra["buffer"]]


def test_kill_9_of_the_trainer_at_random_moments_always_leaves_a_run_that_resumes(tmp_path, config):
    run = tmp_path / "run"
    rng = np.random.default_rng(35)
    steps_seen, mid_write, left_behind = [], 0, 0
    for attempt in range(10):
        # A kill before the run directory had its config.yaml leaves nothing to resume: that run starts anew.
        args = dict(resume=run) if (run / "config.yaml").exists() else dict(run_dir=run, config=config)
        launch, log = start(tmp_path, algorithm="sac", reward="sparse", **args)
        try:
            trainer = node_pid(launch, "trainer", log)
            if attempt % 2:
                # Aimed at a write: wait for the trainer to be under way, then for a temporary to appear.
                assert wait_for(lambda: len(rows(run / "episodes.csv")) >= 2, 120), output(log)
                mid_write += wait_for(lambda: writing(run), 20, poll=0.0002)
            else:
                time.sleep(rng.uniform(1.0, 12.0))  # anywhere: importing, starting, collecting, updating
            assert launch.poll() is None, output(log)  # still training when the kill comes
            os.kill(trainer, signal.SIGKILL)
            launch.wait(timeout=60)
        finally:
            rosenv.stop(launch)
        said = output(log)
        assert "Traceback" not in said, said
        if "resumed at step" in said:  # the resume got that far before its kill: from the last checkpoint
            assert "(resumed at step %d)" % steps_seen[-1] in said, (steps_seen, said)
        steps, leftovers = consistent(run) if run.exists() else (None, [])
        left_behind += bool(leftovers)
        steps_seen.append(steps or 0)
    # The run only ever moves on: a resume never goes back past a checkpoint it found.
    assert steps_seen == sorted(steps_seen) and steps_seen[-1] > 0, steps_seen
    # The aimed kills did land in writes (a kill between a temporary's rename and the next write leaves none).
    assert mid_write >= 3 and left_behind >= 1, (mid_write, left_behind)

    last = steps_seen[-1]
    launch, log = start(tmp_path, algorithm="sac", reward="sparse", resume=run, steps=last + 100)
    assert launch.wait(timeout=300) == 0, output(log)
    said = output(log)
    steps, leftovers = consistent(run)
    assert steps == last + 100 and leftovers == [], (steps, leftovers)
    # One run's logs: every episode once, in order, none overlapping the one before, the last at the budget. (An
    # episode a kill cut has no row: its steps before the checkpoint were learned from, the rest never ran.)
    episodes = rows(run / "episodes.csv")
    assert [int(r["episode"]) for r in episodes] == list(range(len(episodes))), said
    ends = [int(r["total_steps"]) for r in episodes]
    starts = [int(r["total_steps"]) - int(r["steps"]) for r in episodes]
    assert all(s >= e for s, e in zip(starts[1:], ends)) and ends[-1] == last + 100, list(zip(starts, ends))
    assert load_agent(str(run / "checkpoint.pt")).name == "sac"


@pytest.mark.parametrize("node", ["sim", "mapper"])
def test_a_node_killed_under_the_trainer_leaves_a_checkpoint_to_resume_from(tmp_path, config, node):
    run = tmp_path / "run"
    launch, log = start(tmp_path, algorithm="td3", reward="dense", run_dir=run, config=config)
    try:
        victim = node_pid(launch, node, log)
        assert wait_for(lambda: len(rows(run / "episodes.csv")) >= 3, 120), output(log)
        os.kill(victim, signal.SIGKILL)
        launch.wait(timeout=60)
    finally:
        rosenv.stop(launch)
    said = output(log)
    # roslaunch names the node that died; the trainer says where its checkpoint is and how to go on.
    assert "REQUIRED process [%s-" % node in said and "has died" in said, said
    assert "checkpoint in %s (resume:=%s)" % (run, run) in said and "Traceback" not in said, said
    steps, _ = consistent(run)
    assert steps and (run / "curves.png").exists(), said
    launch, log = start(tmp_path, algorithm="td3", reward="dense", resume=run, steps=steps + 60)
    assert launch.wait(timeout=300) == 0, output(log)
    assert consistent(run) == (steps + 60, [])
