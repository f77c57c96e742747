"""`catkin_make install`: a package that runs from its install space alone. The install target of the build that
`make test` made puts it in catkin_ws/install; every launch file starts its nodes from there in a clean
environment (no devel space, no source tree on any path), evaluate.launch runs an episode to its end, and every
entry point answers --help."""
import os
import re
import signal
import subprocess
import time

import pytest

from drl_nav.ros import launch as rosenv

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
WS = os.path.join(ROOT, "catkin_ws")
INSTALL = os.path.join(WS, "install")
TOOLS = ["bench", "compare", "demo", "demo_drive", "evaluate_bag", "experiments", "navigate_check", "screenshot"]


@pytest.fixture(scope="module")
def installed():
    p = subprocess.run(["cmake", "--build", os.path.join(WS, "build"), "--target", "install", "--", "-j2"],
                       capture_output=True, text=True, timeout=1800)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    return INSTALL


def clean_env(port):
    env = {"HOME": os.environ.get("HOME", "/root"), "PATH": "/usr/bin:/bin", "LANG": "C.UTF-8",
           "OPENBLAS_NUM_THREADS": "1"}
    env.update({k: v for k, v in rosenv.loopback_env(port).items()
                if k in ("ROS_MASTER_URI", "ROS_HOSTNAME")})
    return env


def in_install(command, port, **kwargs):
    # The loopback library is preloaded once the install space's lib is on the library path.
    return subprocess.Popen(["bash", "-c", "source %s/setup.bash && export LD_PRELOAD=%s && %s" % (
                                INSTALL, rosenv.LOOPBACK_LIBRARY, command)], env=clean_env(port),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True,
                            **kwargs)


def test_the_install_space_stands_alone(installed):
    port = rosenv.free_port()
    p = in_install("rospack find drl_nav && python3 -c 'import drl_nav, drl_nav.planning.core as c; "
                   "print(drl_nav.__file__); c.planner_core()'", port)
    out, _ = p.communicate(timeout=60)
    assert p.returncode == 0, out
    assert all(line.startswith(INSTALL) for line in out.split()[:2]), out
    assert ROOT + "/src" not in out and "devel" not in out


@pytest.mark.parametrize("tool", TOOLS)
def test_every_tool_runs_from_the_install_space(installed, tool):
    p = in_install("rosrun drl_nav %s --help" % tool, rosenv.free_port())
    out, _ = p.communicate(timeout=120)
    assert p.returncode == 0 and "usage" in out.lower(), out


LAUNCHES = {
    "sim.launch": ["world:=cluttered"],
    "mapping.launch": [],
    "train.launch": ["steps:=100000", "run_dir:=%s"],
    "validate.launch": ["run_dir:=%s"],  # an empty run: the validator starts and refuses it, naming it
    "navigate.launch": ["sim:=true"],
}


@pytest.mark.parametrize("name", sorted(LAUNCHES))
def test_every_launch_starts_its_nodes_from_the_install_space(installed, name, tmp_path):
    args = [a % (tmp_path / "run") if "%s" in a else a for a in LAUNCHES[name]]
    port = rosenv.free_port()
    p = in_install("exec roslaunch -p %d drl_nav %s %s" % (port, name, " ".join(args)), port)
    time.sleep(25)
    os.killpg(p.pid, signal.SIGINT)
    out, _ = p.communicate(timeout=60)
    assert re.findall(r"process\[([^\]]+)\]: started", out), out
    for problem in ("cannot launch node", "not found", "No module named", "Traceback", "cannot open shared object"):
        assert problem not in out, out
    if name != "validate.launch":
        assert "has died" not in out, out


def test_an_evaluation_runs_to_its_end_from_the_install_space(installed, tmp_path):
    port = rosenv.free_port()
    bag = tmp_path / "one.bag"
    p = in_install("roslaunch -p %d drl_nav evaluate.launch episodes:=1 bag:=%s" % (port, bag), port)
    out, _ = p.communicate(timeout=300)
    assert "evaluator: 1/1 goals" in out or "evaluator: 0/1 goals" in out, out
    assert bag.exists()
