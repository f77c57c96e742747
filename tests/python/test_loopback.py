"""Nothing the project starts is reachable from the network: every socket that the simulator, the mapper, the
trainer and the recorder listen on, TCP and UDP, is bound to loopback (ss, from the kernel's own tables); and a
private master's port is one that no node's own ports can take before roslaunch binds it."""
import os
import socket
import subprocess
import time

import yaml

from drl_nav.ros import launch as rosenv
from processes import descendants

TINY = {"steps": 100000, "start_steps": 100, "batch_size": 16, "hidden": [8, 8], "eval_every": 0,
        "checkpoint_every": 0, "buffer_size": 1000, "env": {"max_steps": 40}}


def listening(pids):
    """(protocol, local address, process) of every listening TCP and bound UDP socket of the processes."""
    out = subprocess.run(["ss", "-H", "-ltunp"], capture_output=True, text=True, check=True).stdout
    rows = []
    for line in out.splitlines():
        parts = line.split()
        owners = [p for p in pids if "pid=%d," % p in line]
        if owners:
            rows.append((parts[0], parts[4], line.split("((")[-1].split(",")[0]))
    return rows


def test_the_training_launch_listens_on_loopback_only(tmp_path):
    config = tmp_path / "tiny.yaml"
    config.write_text(yaml.safe_dump(TINY))
    port = rosenv.free_port()
    with open(tmp_path / "launch.log", "w") as log:
        launch = subprocess.Popen(["roslaunch", "-p", str(port), "drl_nav", "train.launch", "reward:=dense",
                                   "run_dir:=%s" % (tmp_path / "run"), "config:=%s" % config],
                                  env=rosenv.loopback_env(port), stdout=log, stderr=subprocess.STDOUT,
                                  start_new_session=True)
    try:
        deadline, rows = time.time() + 120, []
        while time.time() < deadline and launch.poll() is None:
            rows = listening(descendants(launch.pid))
            names = {r[2] for r in rows}
            if {'"sim_node"', '"mapper_node"'} <= names and len(names) >= 4:
                break
            time.sleep(0.5)
        names = {r[2] for r in rows}
        assert {'"sim_node"', '"mapper_node"', '"rosmaster"'} <= names, (rows, (tmp_path / "launch.log").read_text())
        exposed = [r for r in rows if not r[1].startswith(("127.0.0.1:", "[::1]:", "[::ffff:127.0.0.1]:"))]
        assert not exposed, exposed
    finally:
        rosenv.stop(launch, grace=20)


def test_the_preload_is_what_keeps_roscpps_xmlrpc_off_the_network(tmp_path):
    """Without it (loopback:=false, and nothing preloaded by the caller), roscpp's XML-RPC server listens on every
    interface whatever ROS_HOSTNAME says: the check above can fail."""
    port = rosenv.free_port()
    env = rosenv.loopback_env(port)
    env.pop("LD_PRELOAD")
    with open(tmp_path / "launch.log", "w") as log:
        launch = subprocess.Popen(["roslaunch", "-p", str(port), "drl_nav", "sim.launch", "loopback:=false",
                                   "lockstep:=true"], env=env, stdout=log,
                                  stderr=subprocess.STDOUT, start_new_session=True)
    try:
        deadline, rows = time.time() + 60, []
        while time.time() < deadline and not any(r[2] == '"sim_node"' for r in rows):
            rows = listening(descendants(launch.pid))
            time.sleep(0.5)
        assert [r for r in rows if r[2] == '"sim_node"' and r[1].startswith(("0.0.0.0:", "*:", "[::]:"))], rows
    finally:
        rosenv.stop(launch, grace=20)


def bindable(port):
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        try:
            s.bind(("127.0.0.1", port))
            return True
        except OSError:
            return False


class Draws:
    """A random source that draws the given ports in turn."""
    def __init__(self, ports):
        self.ports = list(ports)

    def randrange(self, low, high):
        port = self.ports.pop(0)
        assert low <= port < high, (low, port, high)
        return port


def test_a_masters_port_lies_below_the_ephemeral_range_and_is_not_one_taken():
    with open("/proc/sys/net/ipv4/ip_local_port_range") as f:
        ephemeral = int(f.read().split()[0])
    for _ in range(50):
        assert rosenv.PORT_FLOOR <= rosenv.free_port() < ephemeral
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as taken:
        taken.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        for port in range(rosenv.PORT_FLOOR + 7, ephemeral):
            try:
                taken.bind(("127.0.0.1", port))
                break
            except OSError:
                continue
        taken.listen(1)
        busy = taken.getsockname()[1]
        other = next(p for p in range(busy + 1, ephemeral) if bindable(p))
        assert rosenv.free_port(Draws([busy, busy, other])) == other
