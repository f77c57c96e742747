"""The grid on Ray: what a node sends the head at each checkpoint and how the head takes it in (no Ray), a task's
launch stopped with its worker, and a grid on a two-node cluster on this machine that loses a node mid-training and
still completes, the lost run resumed from the last checkpoint the head had (make venv installs Ray; make test makes
it first)."""
import contextlib
import csv
import os
import shutil
import signal
import subprocess
import tempfile
import time

import pytest
import yaml

from drl_nav.common.rundir import RunDir
from drl_nav.experiments import cluster, sync
from drl_nav.ros.launch import free_port, loopback_env
from processes import descendants

TINY_FILE = os.path.join(os.path.dirname(__file__), "..", "..", "config", "train_tiny.yaml")
with open(TINY_FILE) as _f:
    TINY = yaml.safe_load(_f)


def tree(root):
    out = {}
    for folder, _, names in os.walk(root):
        for n in names:
            with open(os.path.join(folder, n), "rb") as f:
                out[os.path.relpath(os.path.join(folder, n), root)] = f.read()
    return out


def checkpoint(run, steps):
    """What the trainer does at a checkpoint: the buffer under its own name, the checkpoint over the old one,
    the old buffer gone."""
    (run / ("buffer_%07d.npz" % steps)).write_bytes(b"buffer %d" % steps)
    (run / "checkpoint.pt").write_bytes(b"checkpoint %d" % steps)
    for old in run.glob("buffer_*.npz"):
        if old.name != "buffer_%07d.npz" % steps:
            old.unlink()
    (run / "evals").mkdir(exist_ok=True)
    (run / "evals" / ("%07d.pt" % steps)).write_bytes(b"agent %d" % steps)
    with open(run / "episodes.csv", "a") as f:
        f.write("%d\n" % steps)


def test_a_node_sends_what_changed_and_the_head_ends_with_its_files_exactly(tmp_path, monkeypatch):
    node, head = tmp_path / "node", tmp_path / "head"
    run = node / "sac_dense_s0"
    run.mkdir(parents=True)
    head.mkdir()
    checkpoint(run, 500)
    (node / "sac_dense_s0.train.log").write_text("started\n")
    (run / "checkpoint.pt.tmp").write_bytes(b"half")  # a write in progress is not sent
    changed, keep = sync.snapshot(str(node), "sac_dense_s0", {})
    assert "sac_dense_s0/checkpoint.pt.tmp" not in changed and "sac_dense_s0.train.log" in changed
    sync.apply(str(head), "sac_dense_s0", changed, keep)
    (run / "checkpoint.pt.tmp").unlink()
    assert tree(head) == tree(node)

    time.sleep(0.01)
    checkpoint(run, 1000)
    written = []
    real = sync.files.atomic_open

    def recording(path, *a, **k):
        written.append(os.path.relpath(path, head))
        return real(path, *a, **k)
    monkeypatch.setattr(sync.files, "atomic_open", recording)
    changed, keep2 = sync.snapshot(str(node), "sac_dense_s0", keep)
    # The agent kept at 500 steps is on the head already: only what changed travels.
    assert "sac_dense_s0/evals/0000500.pt" not in changed and "sac_dense_s0/evals/0001000.pt" in changed
    sync.apply(str(head), "sac_dense_s0", changed, keep2)
    # The checkpoint last: until its rename the head's checkpoint names a buffer it still has.
    assert written[-1] == "sac_dense_s0/checkpoint.pt" and "sac_dense_s0/buffer_0001000.npz" in written
    assert tree(head) == tree(node) and not (head / "sac_dense_s0" / "buffer_0000500.npz").exists()

    # A node starting on the run takes the head's copy as it is, whatever it held before.
    other = tmp_path / "other"
    (other / "sac_dense_s0").mkdir(parents=True)
    (other / "sac_dense_s0" / "stale.csv").write_text("x")
    sync.replace(str(other), "sac_dense_s0", sync.read_all(str(head), "sac_dense_s0"))
    assert tree(other) == tree(head)


def test_a_checkpoint_written_during_the_read_is_read_again(tmp_path, monkeypatch):
    run = tmp_path / "sac_dense_s0"
    run.mkdir()
    checkpoint(run, 500)
    stamps = iter([(1, 1), (1, 2), (1, 2), (1, 2)])  # moved during the first read, still during the second
    monkeypatch.setattr(sync, "checkpoint_stamp", lambda root, name: next(stamps))
    monkeypatch.setattr(sync.time, "sleep", lambda s: None)
    changed, _ = sync.snapshot(str(tmp_path), "sac_dense_s0", {})
    assert "sac_dense_s0/checkpoint.pt" in changed
    monkeypatch.setattr(sync, "checkpoint_stamp", lambda root, name: time.monotonic())  # never still
    with pytest.raises(RuntimeError, match="sac_dense_s0: its checkpoint changed under each of 5 reads; not sent"):
        sync.snapshot(str(tmp_path), "sac_dense_s0", {})


def test_only_the_latest_attempt_writes_and_the_state_file_says_where_each_task_runs(tmp_path):
    store = sync.RunStore(str(tmp_path), head="node-a")
    first = store.claim("td3_dense_s1", "train", "node-b", "10.0.0.2")
    second = store.claim("td3_dense_s1", "train", "node-a", "10.0.0.1")  # Ray ran it again elsewhere
    assert not store.put("td3_dense_s1", first, {"td3_dense_s1/checkpoint.pt": b"old"}, ["td3_dense_s1/checkpoint.pt"])
    assert not (tmp_path / "td3_dense_s1").exists()
    assert store.put("td3_dense_s1", second, {"td3_dense_s1/checkpoint.pt": b"new"}, ["td3_dense_s1/checkpoint.pt"])
    store.finish("td3_dense_s1", first, 1)  # the old attempt's end does not end the new one
    store.progress("grid: 10 of 20 steps trained", 600.0)
    state = sync.read_state(str(tmp_path))
    task = state["tasks"]["td3_dense_s1"]
    assert (state["head"], task["attempt"], task["node_ip"], task["state"]) == ("node-a", 2, "10.0.0.1", "running")
    assert state["progress"]["eta_s"] == 600.0
    store.finish("td3_dense_s1", second, 0)
    assert sync.read_state(str(tmp_path))["tasks"]["td3_dense_s1"]["returncode"] == 0


def rows(path):
    with open(path) as f:
        return [{k: v for k, v in r.items() if k != "wall_s"} for r in csv.DictReader(f)]


def grid(runs, log, *extra):
    return subprocess.Popen(["rosrun", "drl_nav", "experiments", "train", "--runs", str(runs), "--rewards", "sparse",
                             "--steps", str(TINY["steps"]), "--config-file", os.path.abspath(TINY_FILE)]
                            + list(extra), stdout=log, stderr=subprocess.STDOUT, env=loopback_env(free_port()))


# A Ray worker as far as its task's launch can tell: it starts the launch as run_stage does, says the guard's pid
# and waits.
WORKER = """
import sys
from drl_nav.experiments import cluster
from drl_nav.ros.launch import start_launch
launch = start_launch(["sim.launch", "world:=sparse", "rviz:=false"], open(sys.argv[1], "a"),
                      preexec_fn=cluster._child_setup, prefix=cluster.guard_prefix())
print(launch.pid, flush=True)
launch.wait()
"""


def alive(pid):
    try:
        with open("/proc/%d/stat" % pid) as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


@pytest.mark.parametrize("killed", ["worker", "guard"])
def test_a_tasks_launch_stops_its_nodes_when_its_worker_dies(tmp_path, killed):
    """A Ray worker whose raylet has died SIGKILLs its children as it goes (killed == "guard"); one killed itself
    leaves them (killed == "worker"). Either way the launch is stopped as by a Ctrl-C: every node it started ends,
    and roslaunch shuts them down itself, instead of a master, a simulator and a trainer left running with no
    parent."""
    log = tmp_path / "launch.log"
    worker = subprocess.Popen(["/usr/bin/python3", "-c", WORKER, str(log)], stdout=subprocess.PIPE, text=True)
    try:
        guard = int(worker.stdout.readline())
        deadline = time.time() + 60
        while "sim-2]: started" not in (log.read_text() if log.exists() else "") and time.time() < deadline:
            time.sleep(0.2)
        nodes = descendants(guard)
        assert len(nodes) >= 5, log.read_text()  # the guard, roslaunch, rosmaster, rosout, sim_node, ...
        if killed == "guard":
            os.kill(guard, signal.SIGKILL)
        os.kill(worker.pid, signal.SIGKILL)
        worker.wait()
        deadline = time.time() + 45
        while any(alive(p) for p in nodes) and time.time() < deadline:
            time.sleep(0.5)
        left = [p for p in nodes if alive(p)]
        assert not left, (left, log.read_text())
        assert "shutting down processing monitor complete" in log.read_text()
    finally:
        for pid in descendants(worker.pid):
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGKILL)


def test_a_head_starts_on_a_machine_that_has_no_ray_token_and_a_node_joins_it_with_the_token_made(monkeypatch):
    # A fresh machine: no ~/.ray/auth_token, which Ray 2.61's token authentication needs before `ray start`.
    assert os.path.exists(cluster.venv_python()), "no Ray: make venv (make test makes it first)"
    home = tempfile.mkdtemp(prefix="rh", dir="/tmp")
    temp = tempfile.mkdtemp(prefix="rt", dir="/tmp")
    monkeypatch.setenv("HOME", home)
    monkeypatch.delenv("RAY_AUTH_TOKEN", raising=False)
    monkeypatch.delenv("RAY_AUTH_TOKEN_PATH", raising=False)
    try:
        head_port = free_port()
        cluster.start_node(head_port, temp)
        token = os.path.join(home, ".ray", "auth_token")
        assert os.path.getsize(token) > 0 and os.stat(token).st_mode & 0o077 == 0
        node_port = free_port()
        cluster.start_node(head_port, temp, node_manager_port=node_port)
        assert len(cluster.node_processes("--node_manager_port=%d" % node_port)) == 1
    finally:
        cluster.kill_processes(temp)
        shutil.rmtree(temp, ignore_errors=True)
        shutil.rmtree(home, ignore_errors=True)


def test_a_grid_on_two_nodes_completes_when_one_dies_and_its_run_resumes_from_the_heads_checkpoint(tmp_path):
    assert os.path.exists(cluster.venv_python()), "no Ray: make venv (make test makes it first)"
    runs = tmp_path / "runs"
    temp = tempfile.mkdtemp(prefix="rt", dir="/tmp")  # short: Ray's socket paths under it must fit 107 bytes
    head_port, worker_port = free_port(), free_port()
    log = open(tmp_path / "grid.log", "w")
    proc = None
    try:
        cluster.start_node(head_port, temp)
        cluster.start_node(head_port, temp, node_manager_port=worker_port)
        proc = grid(runs, log, "--algorithms", "sac", "td3", "--seeds", "0", "1",
                    "--address", "127.0.0.1:%d" % head_port)
        # The other node's second training, once a checkpoint of it has reached the head: its node dies.
        victim, deadline, finished_there = None, time.time() + 600, set()
        while victim is None and time.time() < deadline and proc.poll() is None:
            state = sync.read_state(str(runs))
            for name, task in state["tasks"].items():
                if task["node_id"] == state["head"]:
                    continue
                if task["state"] == "ended":
                    finished_there.add(name)
                elif finished_there and (runs / name / "checkpoint.pt").exists():
                    victim = name
            time.sleep(0.1)
        assert victim, open(tmp_path / "grid.log").read()
        raylet = cluster.node_processes("--node_manager_port=%d" % worker_port)
        assert len(raylet) == 1
        cluster.kill_processes("--node_manager_port=%d" % worker_port)
        assert proc.wait(timeout=900) == 0, open(tmp_path / "grid.log").read()
    finally:
        if proc and proc.poll() is None:
            proc.kill()
        cluster.kill_processes(temp)
        shutil.rmtree(temp, ignore_errors=True)
        log.close()
    out = open(tmp_path / "grid.log").read()
    for name in ("sac_sparse_s0", "td3_sparse_s0", "sac_sparse_s1", "td3_sparse_s1"):
        assert RunDir(runs / name).trained_steps() == TINY["steps"], out
    state = sync.read_state(str(runs))
    task = state["tasks"][victim]
    assert task["attempt"] == 2 and task["node_id"] == state["head"] and task["returncode"] == 0
    # A run the other node finished was sent whole to the head, and its copy there removed.
    elsewhere = [n for n, t in state["tasks"].items() if t["node_id"] != state["head"]]
    assert elsewhere
    for name in elsewhere:
        assert not os.path.exists(os.path.join(cluster.scratch_folder(str(runs), state["tasks"][name]["node_id"]),
                                               name))
    # The retry took up from the last checkpoint the head had when the node died: that of `resumed` steps.
    train_log = (runs / (victim + ".train.log")).read_text()
    line = next(x for x in train_log.splitlines() if x.endswith("attempt %s#2" % victim))
    assert line.startswith("[experiments] resume from buffer_") and " on 127.0.0.1 " in line
    resumed = int(line.split("buffer_")[1].split(".npz")[0])
    assert 0 < resumed < TINY["steps"]

    # The same run undisturbed, on a local Ray: the same configuration, the same episodes up to the checkpoint
    # it resumed from, the same budget. After it they differ: the episode the death cut was begun again as the
    # next episode (its own seed), and the updates after the checkpoint were redone from the buffer it saved.
    algorithm, _, seed = victim.split("_")
    ref = tmp_path / "ref"
    with open(tmp_path / "ref.log", "w") as ref_log:
        assert grid(ref, ref_log, "--algorithms", algorithm, "--seeds", seed[1:], "--jobs", "1").wait(600) == 0
    killed, undisturbed = runs / victim, ref / victim
    assert yaml.safe_load((killed / "config.yaml").read_text()) == yaml.safe_load(
        (undisturbed / "config.yaml").read_text())
    before = [r for r in rows(undisturbed / "episodes.csv") if int(r["total_steps"]) <= resumed]
    assert before and rows(killed / "episodes.csv")[:len(before)] == before
    assert rows(killed / "evals.csv")[-1]["total_steps"] == rows(undisturbed / "evals.csv")[-1]["total_steps"]


def test_a_log_copied_empty_from_a_node_gets_its_header_on_resume(tmp_path):
    from drl_nav.rl.logs import EVAL_FIELDS, CsvLog
    path = tmp_path / "evals.csv"
    log = CsvLog(str(path), EVAL_FIELDS)
    # The header is on disk before any row: a copy taken now is a log, not an empty file.
    assert path.read_text().strip() == ",".join(EVAL_FIELDS)
    log.close()
    path.write_text("")
    log = CsvLog(str(path), EVAL_FIELDS)
    log.write({"total_steps": 3000, "wall_s": 1.0})
    log.close()
    assert RunDir(tmp_path).trained_steps() == 3000


def test_a_grid_on_the_local_ray_stopped_midway_checkpoints_its_training_and_resumes(tmp_path):
    """Ray's workers run with SIGINT blocked, which their children would inherit: the stop's SIGINT must still
    reach the trainer, which writes its checkpoint, and nothing of the run may be left running."""
    runs = tmp_path / "runs"
    log = open(tmp_path / "grid.log", "w")
    proc = grid(runs, log, "--algorithms", "td3", "--seeds", "0", "--jobs", "1")
    episodes = runs / "td3_sparse_s0" / "episodes.csv"
    deadline = time.time() + 300
    while time.time() < deadline and not (episodes.exists() and len(episodes.read_text().splitlines()) > 20):
        time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    assert proc.wait(timeout=180) == 130
    log.close()
    train_log = (runs / "td3_sparse_s0.train.log").read_text()
    assert "interrupted at step" in train_log and "checkpoint in %s" % (runs / "td3_sparse_s0") in train_log
    assert not cluster.node_processes(str(runs / "td3_sparse_s0")), "a process of the stopped run is left"
    stopped_at = RunDir(runs / "td3_sparse_s0").steps_so_far()
    assert 0 < stopped_at < TINY["steps"]
    with open(tmp_path / "again.log", "w") as again:
        assert grid(runs, again, "--algorithms", "td3", "--seeds", "0", "--jobs", "1").wait(timeout=600) == 0
    assert RunDir(runs / "td3_sparse_s0").trained_steps() == TINY["steps"]
    assert "resume from buffer_" in (runs / "td3_sparse_s0.train.log").read_text()
