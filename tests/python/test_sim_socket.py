"""The simulator's step socket: the same trajectory as the ~step service, the same refusals, reachable only by
the user that started the node, and gone with it. On the same simulator (one rospy node per test process): the
scan it publishes, brought onto the state's sectors as a robot's scan is (drl_nav.rl.state), gives the sectors
it computes itself."""
import io
import os
import stat
import time

import numpy as np
import pytest
import rospy

from drl_nav.ros import launch as rosenv
from drl_nav.ros.sim_client import SimClient, SimRefused


def sim_node_path():
    for prefix in os.environ.get("CMAKE_PREFIX_PATH", "").split(":"):
        path = os.path.join(prefix, "lib", "drl_nav", "sim_node")
        if os.path.exists(path):
            return path
    raise RuntimeError("sim_node not found: source catkin_ws/devel/setup.bash")


@pytest.fixture(scope="module")
def sim(tmp_path_factory):
    with rosenv.ros_master():
        rospy.init_node("test_sim_socket", anonymous=True, disable_signals=True)
        log = str(tmp_path_factory.mktemp("sim") / "sim.log")
        node = rosenv.start_node([sim_node_path(), "__name:=sim", "_world:=train", "_lockstep:=true",
                                  "_lidar/publish_cloud:=false"], log)
        try:
            rosenv.wait_for_service("/sim/step", node)
            yield node
        finally:
            rosenv.stop(node)


def trajectory(client, actions):
    client.reset(seed=7)
    out = []
    for linear, angular in actions:
        obs = client.step(linear, angular)
        obs.stamp = rospy.Time(0)  # sim time runs on across resets and clients
        buf = io.BytesIO()
        obs.serialize(buf)
        out.append(buf.getvalue())
        if obs.collision or obs.step >= 200:
            client.reset()
    return out


def test_the_socket_steps_as_the_service_does(sim):
    rng = np.random.default_rng(1)
    actions = np.column_stack([rng.uniform(0, 1, 600), rng.uniform(-1.5, 1.5, 600)])
    service, fast = SimClient("/sim", use_socket=False), SimClient("/sim")
    assert fast.via_socket and not service.via_socket
    try:
        assert trajectory(fast, actions) == trajectory(service, actions)
        with pytest.raises(SimRefused, match="not finite"):
            fast.step(float("nan"), 0.0)
        fast.step(0.2, 0.0)  # a refusal leaves the connection usable
    finally:
        service.close()
        fast.close()


def test_a_robots_scan_gives_the_simulators_own_sectors(sim):
    from sensor_msgs.msg import LaserScan
    from drl_nav.rl import state as rules
    scans = {}
    sub = rospy.Subscriber("/scan", LaserScan, lambda m: scans.__setitem__(m.header.stamp, m), queue_size=50)
    client = SimClient("/sim")
    try:
        deadline = time.monotonic() + 10
        while sub.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.01)
        client.reset(seed=3)
        rule, checked = rules.SectorRule(), 0
        for _ in range(40):
            obs = client.step(0.6, 0.3)
            deadline = time.monotonic() + 5
            while obs.stamp not in scans and time.monotonic() < deadline:
                time.sleep(0.005)
            m = scans[obs.stamp]
            pts, _ = rules.scan_points(m.ranges, m.angle_min, m.angle_increment, m.range_min, m.range_max)
            assert rule.minima(*rules.planar(pts)).tolist() == pytest.approx(list(obs.sectors), abs=1e-5)
            checked += 1
        assert checked == 40
    finally:
        sub.unregister()
        client.close()


def test_the_socket_is_private_and_goes_with_the_node(sim, tmp_path):
    path = rospy.get_param("/sim/step_socket_path")
    folder = os.path.dirname(path)
    assert stat.S_ISSOCK(os.stat(path).st_mode) and stat.S_IMODE(os.stat(folder).st_mode) == 0o700
    # A second client after the first has gone gets the socket too.
    again = SimClient("/sim")
    assert again.via_socket
    again.close()
    rosenv.stop(sim)
    assert not os.path.exists(folder)
    # A parameter left behind by a simulator that has gone is no socket: the service is used.
    rospy.set_param("/sim/step_socket_path", str(tmp_path / "gone.sock"))
    assert SimClient._connect(str(tmp_path / "gone.sock")) is None
