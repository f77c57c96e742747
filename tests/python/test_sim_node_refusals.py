"""The simulator node refuses bad parameters and worlds at start-up with a
message naming the parameter or the file, and exits non-zero."""
import os
import subprocess

import pytest

from drl_nav.ros import launch as rosenv


@pytest.fixture(scope="module")
def master():
    with rosenv.ros_master() as port:
        yield port


def run_sim(name, *args):
    # `_param:=value` stays on the parameter server: a fresh node name per case keeps cases apart.
    proc = subprocess.run(["rosrun", "drl_nav", "sim_node", "__name:=" + name] + list(args),
                          env=rosenv.loopback_env(int(os.environ["ROS_MASTER_URI"].rsplit(":", 1)[1])),
                          capture_output=True, text=True, timeout=60)
    return proc.returncode, proc.stdout + proc.stderr


@pytest.mark.parametrize("args, fragments", [
    (["_lidar/max_range:=-1"], ["lidar/max_range", "> 0"]),
    (["_physics/step_size:=0.03"], ["physics/step_size", "whole number"]),
    (["_lidar/rings:=oops"], ["lidar/rings", "expected an integer, got the string 'oops'"]),
    (["_real_time_factor:=-2"], ["real_time_factor"]),
    (["_world:=atlantis"], ["unknown world 'atlantis'", "cluttered", "sparse", "train"]),
    (["_world:=/nonexistent/x.sdf"], ["/nonexistent/x.sdf", "does not exist"]),
])
def test_refused_at_start(master, args, fragments):
    code, out = run_sim("sim_refusal_%d" % abs(hash(tuple(args))), *args)
    assert code == 2, out
    for f in fragments:
        assert f in out, out


SKIPS = ("<?xml version='1.0'?><sdf version='1.6'><world name='w'>"
         "<model name='hydrant'><static>true</static><link name='l'><collision name='c'><geometry><mesh>"
         "<uri>file:///nowhere/hydrant.dae</uri></mesh></geometry></collision></link></model>"
         "<model name='crate'><pose>2 0 0.25 0 0 0</pose><link name='l'><collision name='c'><geometry><box>"
         "<size>0.5 0.5 0.5</size></box></geometry></collision></link></model></world></sdf>")


def test_a_strict_world_refuses_what_the_loader_skips(master, tmp_path):
    world = tmp_path / "skips.sdf"
    world.write_text(SKIPS)
    code, out = run_sim("sim_strict", "_world:=%s" % world, "_world_strict:=true")
    assert code == 2, out
    assert "/sim_strict/world_strict is true, and the world has elements the simulator skips" in out
    assert "mesh collision 'hydrant::l::c' (file:///nowhere/hydrant.dae) skipped: no such file" in out
    assert "model 'crate' is not <static>" in out


@pytest.mark.parametrize("launch", ["sim", "train", "evaluate", "validate", "navigate"])
def test_every_launch_that_starts_the_simulator_takes_world_strict(launch):
    p = subprocess.run(["roslaunch", "--ros-args", "drl_nav", launch + ".launch"], capture_output=True, text=True,
                       timeout=60)
    assert "world_strict" in p.stdout, p.stdout + p.stderr


def test_sim_launch_with_world_strict_stops_on_a_skipped_element(tmp_path):
    world = tmp_path / "skips.sdf"
    world.write_text(SKIPS)
    port = rosenv.free_port()
    p = subprocess.run(["roslaunch", "-p", str(port), "drl_nav", "sim.launch", "world:=%s" % world,
                        "world_strict:=true"], env=rosenv.loopback_env(port), capture_output=True, text=True,
                       timeout=120)
    out = p.stdout + p.stderr
    assert "/sim/world_strict is true, and the world has elements the simulator skips" in out, out[-3000:]
    assert "model 'crate' is not <static>" in out
