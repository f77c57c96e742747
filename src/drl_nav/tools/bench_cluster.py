"""`rosrun drl_nav bench --cluster`: the same small grid (config/train_tiny.yaml, SAC and TD3 with the sparse
reward, two seeds) on a Ray cluster of one single-CPU node, then of two, both on this machine and on loopback, in
one run; the wall time of each and their ratio (goal >= 1.8)."""
import os
import shutil
import subprocess
import tempfile
import time

from drl_nav.common.paths import package_path
from drl_nav.experiments import cluster
from drl_nav.ros.launch import free_port, loopback_env


def grid_seconds(nodes, folder):
    """Wall time of `experiments train` of the small grid on a fresh cluster of `nodes` single-CPU nodes."""
    temp = tempfile.mkdtemp(prefix="rb", dir="/tmp")  # short: Ray's socket paths under it must fit 107 bytes
    port = free_port()
    try:
        cluster.start_node(port, temp)
        for _ in range(nodes - 1):
            cluster.start_node(port, temp, node_manager_port=free_port())
        runs = os.path.join(folder, "runs_%d" % nodes)
        with open(runs + ".log", "w") as log:
            t0 = time.monotonic()
            subprocess.run(["rosrun", "drl_nav", "experiments", "train", "--address", "127.0.0.1:%d" % port,
                            "--runs", runs, "--algorithms", "sac", "td3", "--rewards", "sparse", "--seeds", "0", "1",
                            "--config-file", package_path("config", "train_tiny.yaml")],
                           stdout=log, stderr=subprocess.STDOUT, env=loopback_env(free_port()), check=True,
                           timeout=1800)
            return time.monotonic() - t0
    finally:
        cluster.kill_processes(temp)
        shutil.rmtree(temp, ignore_errors=True)


def cluster_figures():
    with tempfile.TemporaryDirectory() as folder:
        one = grid_seconds(1, folder)
        two = grid_seconds(2, folder)
    return {"cluster_grid_1node_s": round(one, 1), "cluster_grid_2nodes_s": round(two, 1),
            "cluster_speedup_2nodes": round(one / two, 2)}
