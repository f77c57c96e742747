"""`roslaunch drl_nav evaluate.launch` on two fixed episodes with the shipped
policy, then `evaluate_bag` on the bag it recorded; a policy for another state
size is refused."""
import json
import subprocess

from drl_nav import rosenv


def launch(tmp_path, **args):
    port = rosenv.free_port()
    cmd = ["roslaunch", "-p", str(port), "drl_nav", "evaluate.launch"] + ["%s:=%s" % kv for kv in args.items()]
    p = subprocess.run(cmd, env=rosenv.loopback_env(port), capture_output=True, text=True, timeout=300)
    return p.stdout + p.stderr


def test_two_episodes_recorded_and_scored_from_the_bag(tmp_path):
    bag = tmp_path / "sparse.bag"
    launch(tmp_path, world="sparse", episodes=2, bag=bag)
    assert bag.exists()
    p = subprocess.run(["rosrun", "drl_nav", "evaluate_bag", str(bag), "--out", str(tmp_path / "r")],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    s = json.load(open(tmp_path / "r" / "summary.json"))["bags"][0]
    assert [e["index"] for e in s["episodes"]] == [0, 1]
    for e in s["episodes"]:
        assert e["outcome"] in ("goal", "collision", "timeout")
        assert e["path_length"] > 0.5 and e["t_end"] > e["t_start"] and e["steps"] > 0
    assert "sac_dense_s0" in p.stdout


def test_the_classical_baseline_runs_in_the_same_harness(tmp_path):
    bag = tmp_path / "baseline.bag"
    launch(tmp_path, world="sparse", episodes=2, policy="astar_dwa", bag=bag)
    p = subprocess.run(["rosrun", "drl_nav", "evaluate_bag", str(bag), "--out", str(tmp_path / "r")],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    s = json.load(open(tmp_path / "r" / "summary.json"))["bags"][0]
    assert [(e["policy"], e["outcome"]) for e in s["episodes"]] == [("astar_dwa", "goal")] * 2
    assert s["totals"]["mean_angular_jerk"] > 0


def test_a_bad_baseline_config_is_refused_by_name(tmp_path):
    bad = tmp_path / "baseline.yaml"
    bad.write_text("horizon: -1\n")
    out = launch(tmp_path, world="sparse", episodes=1, policy="astar_dwa", bag=tmp_path / "x.bag",
                 baseline_config=bad)
    assert "baseline.yaml: horizon must be positive" in out


def test_a_policy_of_another_state_size_is_refused(tmp_path):
    from drl_nav.agents import TD3

    TD3(5, 2, hidden=(8, 8)).save(str(tmp_path / "small.pt"))
    out = launch(tmp_path, world="sparse", episodes=1, policy=tmp_path / "small.pt", bag=tmp_path / "x.bag")
    assert "a policy for 5 observations" in out
