"""`roslaunch drl_nav evaluate.launch` on two fixed episodes with the shipped
policy, then `evaluate_bag` on the bag it recorded; the classical baseline and
path guidance in the same harness; a policy for another state size is refused."""
import csv
import json
import os
import shutil
import subprocess
import time
import xml.etree.ElementTree as ET

import pytest
import yaml

from drl_nav.ros import launch as rosenv

LAUNCH = os.path.join(os.path.dirname(__file__), "..", "..", "launch")


def launch(tmp_path, **args):
    port = rosenv.free_port()
    cmd = ["roslaunch", "-p", str(port), "drl_nav", "evaluate.launch"] + ["%s:=%s" % kv for kv in args.items()]
    p = subprocess.run(cmd, env=rosenv.loopback_env(port), capture_output=True, text=True, timeout=300)
    return p.stdout + p.stderr


def test_two_episodes_recorded_and_scored_from_the_bag(tmp_path):
    bag, states = tmp_path / "sparse.bag", tmp_path / "states.csv"
    launch(tmp_path, world="sparse", episodes=2, bag=bag, states=states)
    assert bag.exists()
    p = subprocess.run(["rosrun", "drl_nav", "evaluate_bag", str(bag), "--out", str(tmp_path / "r")],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    s = json.load(open(tmp_path / "r" / "summary.json"))["bags"][0]
    assert [e["index"] for e in s["episodes"]] == [0, 1]
    for e in s["episodes"]:
        assert e["outcome"] in ("goal", "collision", "timeout")
        assert e["path_length"] > 0.5 and e["t_end"] > e["t_start"] and e["steps"] > 0
    default = ET.parse(os.path.join(LAUNCH, "evaluate.launch")).find("arg[@name='policy']").get("default")
    assert os.path.basename(default) in p.stdout
    # Beside the yardstick (the dense reward by config/rewards.yaml), the run's own: the shipped run's dense
    # reward differs from it only in the smoothness weight, so the two differ by the smoothness term scaled.
    run = default.replace("$(find drl_nav)", os.path.join(LAUNCH, ".."))
    own = yaml.safe_load(open(os.path.join(run, "config.yaml")))["rewards"]["dense"]["smooth"]
    yard = yaml.safe_load(open(os.path.join(LAUNCH, "..", "config", "rewards.yaml")))["dense"]["smooth"]
    assert own != yard
    for e in s["episodes"]:
        assert e["own_reward_name"] == "dense"
        assert e["own_reward"] == pytest.approx(e["reward"] + (own / yard - 1) * e["terms"]["smooth"], abs=1e-6)
    # states:= traces every step: the state each action was taken in, whose last two numbers are the action before.
    with open(states) as f:
        rows = list(csv.DictReader(f))
    assert [sum(r["episode"] == str(e["index"]) for r in rows) for e in s["episodes"]] == \
        [e["steps"] for e in s["episodes"]]
    for before, after in zip(rows, rows[1:]):
        if before["episode"] == after["episode"]:
            assert int(after["step"]) == int(before["step"]) + 1
            assert float(after["prev_action_linear"]) == float(before["action_linear"])
            assert float(after["prev_action_angular"]) == float(before["action_angular"])
        else:
            # The shipped runs start every episode from the action that stands the robot (env/initial_action).
            assert (after["step"], after["prev_action_linear"], after["prev_action_angular"]) == ("0", "-1", "0")
    assert all(0.0 <= float(r["command_linear"]) <= 1.0 and 0.0 <= float(r["sector_10"]) <= 1.0 for r in rows)


def test_a_policy_starts_each_episode_from_the_previous_action_its_run_was_trained_with(tmp_path):
    default = ET.parse(os.path.join(LAUNCH, "evaluate.launch")).find("arg[@name='policy']").get("default")
    run = tmp_path / "zero_run"
    shutil.copytree(os.path.join(LAUNCH, "..", "results", "grids", "rest", os.path.basename(default)), run)
    config = yaml.safe_load((run / "config.yaml").read_text())
    assert config["env"].pop("initial_action") == "rest"
    (run / "config.yaml").write_text(yaml.safe_dump(config))  # as a run from before the choice: zero
    states = tmp_path / "states.csv"
    launch(tmp_path, world="sparse", first=3, episodes=1, policy=run, bag=tmp_path / "x.bag", states=states)
    with open(states) as f:
        first = next(csv.DictReader(f))
    assert (first["episode"], first["step"], first["prev_action_linear"], first["prev_action_angular"]) == \
        ("3", "0", "0", "0")


def test_the_classical_baseline_runs_in_the_same_harness(tmp_path):
    bag = tmp_path / "baseline.bag"
    launch(tmp_path, world="sparse", episodes=2, policy="astar_dwa", bag=bag)
    p = subprocess.run(["rosrun", "drl_nav", "evaluate_bag", str(bag), "--out", str(tmp_path / "r")],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    s = json.load(open(tmp_path / "r" / "summary.json"))["bags"][0]
    assert [(e["policy"], e["outcome"]) for e in s["episodes"]] == [("astar_dwa", "goal")] * 2
    assert s["totals"]["mean_angular_jerk"] > 0


def test_the_velocity_aware_baseline_keeps_clear_of_the_mover_that_the_plain_one_meets(tmp_path):
    # sparse_dynamic's episode 2: a mover crosses the plain baseline's way, which sees it only as map cells.
    outcomes = {}
    for policy in ("astar_dwa", "astar_dwa_tracked"):
        bag = tmp_path / (policy + ".bag")
        out = launch(tmp_path, world="sparse_dynamic", first=2, episodes=1, policy=policy, bag=bag)
        assert bag.exists(), out[-3000:]
        p = subprocess.run(["rosrun", "drl_nav", "evaluate_bag", str(bag), "--out", str(tmp_path / policy)],
                           capture_output=True, text=True, timeout=120)
        assert p.returncode == 0, p.stderr
        (e,) = json.load(open(tmp_path / policy / "summary.json"))["bags"][0]["episodes"]
        outcomes[policy] = (e["policy"], e["outcome"], e.get("collision_moving"))
    assert outcomes["astar_dwa"] == ("astar_dwa", "collision", True)
    assert outcomes["astar_dwa_tracked"][:2] == ("astar_dwa_tracked", "goal")


def test_path_guidance_changes_the_way_behind_a_wall_and_bad_guidance_is_refused(tmp_path):
    lengths = {}
    # Cluttered episode 22: the goal lies behind the partition. The thesis-method SAC-Dense policy, trained
    # unguided, finds a door after 22 m unguided, and goes through the nearer one when guided.
    unguided = os.path.join(LAUNCH, "..", "results", "grids", "thesis_method", "sac_dense_s0")
    for guidance in ("direct", "path"):
        bag = tmp_path / ("%s.bag" % guidance)
        out = launch(tmp_path, policy=unguided, world="cluttered", first=22, episodes=1, guidance=guidance, bag=bag)
        assert "guidance %s" % guidance in out
        p = subprocess.run(["rosrun", "drl_nav", "evaluate_bag", str(bag), "--out", str(tmp_path / guidance)],
                           capture_output=True, text=True, timeout=120)
        assert p.returncode == 0, p.stderr
        episode = json.load(open(tmp_path / guidance / "summary.json"))["bags"][0]["episodes"][0]
        lengths[guidance] = episode["path_length"]
    assert lengths["path"] < lengths["direct"] - 3.0, lengths
    out = launch(tmp_path, world="sparse", episodes=1, guidance="maybe", bag=tmp_path / "x.bag")
    assert "guidance:=maybe: expected one of direct, path" in out
    out = launch(tmp_path, world="sparse", episodes=1, policy="astar_dwa", guidance="path", bag=tmp_path / "x.bag")
    assert "the classical baseline plans by itself" in out


def test_a_bad_baseline_config_is_refused_by_name(tmp_path):
    bad = tmp_path / "baseline.yaml"
    bad.write_text("horizon: -1\n")
    out = launch(tmp_path, world="sparse", episodes=1, policy="astar_dwa", bag=tmp_path / "x.bag",
                 baseline_config=bad)
    assert "baseline.yaml: horizon must be positive" in out


def test_a_bag_is_never_replaced_and_one_cut_short_is_kept_beside_it(tmp_path):
    bag = tmp_path / "sparse.bag"
    bag.write_bytes(b"a finished evaluation")
    out = launch(tmp_path, world="sparse", episodes=1, bag=bag)
    assert "bag:=%s exists: an evaluation never replaces a bag" % bag in out
    assert bag.read_bytes() == b"a finished evaluation"
    bag.unlink()
    port = rosenv.free_port()
    proc = subprocess.Popen(["roslaunch", "-p", str(port), "drl_nav", "evaluate.launch", "world:=sparse",
                             "bag:=%s" % bag], env=rosenv.loopback_env(port), stdout=subprocess.DEVNULL,
                            stderr=subprocess.STDOUT, start_new_session=True)
    try:
        deadline = time.time() + 60
        while time.time() < deadline and not list(tmp_path.glob(".recording_*/sparse.bag.active")):
            time.sleep(0.2)
        time.sleep(3.0)  # some episodes in
    finally:
        rosenv.stop(proc, grace=60)  # Ctrl-C
    assert not bag.exists() and not list(tmp_path.glob(".recording_*"))
    cut = tmp_path / "sparse.incomplete.bag"
    p = subprocess.run(["rosrun", "drl_nav", "evaluate_bag", str(cut), "--out", str(tmp_path / "r")],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and "cut short" in p.stdout and "no 'evaluation complete' event" in p.stderr


def test_bad_counts_are_refused_by_name(tmp_path):
    for args, said in ((dict(episodes=-3), "episodes:=-3: expected a whole number >= 1"),
                       (dict(episodes="abc"), "episodes:='abc': expected a whole number >= 1"),
                       (dict(max_steps=-1), "max_steps:=-1: expected a whole number >= 1"),
                       (dict(first=99), "first:=99, but")):
        out = launch(tmp_path, world="sparse", policy="astar_dwa", bag=tmp_path / "x.bag", **args)
        assert said in out and "Traceback" not in out, out


def test_a_policy_of_another_state_size_is_refused(tmp_path):
    from drl_nav.agents import TD3

    TD3(5, 2, hidden=(8, 8)).save(str(tmp_path / "small.pt"))
    out = launch(tmp_path, world="sparse", episodes=1, policy=tmp_path / "small.pt", bag=tmp_path / "x.bag")
    assert "a policy for 5 observations" in out


def test_the_validation_world_picks_among_the_kept_agents(tmp_path):
    from drl_nav.agents import SAC
    from drl_nav.common.rundir import RunDir

    default = ET.parse(os.path.join(LAUNCH, "evaluate.launch")).find("arg[@name='policy']").get("default")
    shipped = RunDir(os.path.join(LAUNCH, "..", "results", "grids", "rest", os.path.basename(default))).policy()
    run = tmp_path / "run"
    (run / "evals").mkdir(parents=True)
    shutil.copy(shipped, run / "evals" / "0060000.pt")
    SAC(25, 2, hidden=(128, 128)).save(str(run / "evals" / "0070000.pt"))  # untrained: drives nowhere useful
    SAC(25, 2, hidden=(128, 128)).save(str(run / "evals" / "0040000.pt"))  # before from_step: no candidate

    def validate(world):
        port = rosenv.free_port()
        return subprocess.run(["roslaunch", "-p", str(port), "drl_nav", "validate.launch", "run_dir:=%s" % run,
                               "world:=" + world, "episodes:=2"],
                              env=rosenv.loopback_env(port), capture_output=True, text=True, timeout=300)

    # One world alone makes no pick: the pick pools both, and says which is still to run.
    p = validate("validation")
    assert "the pick waits for validation_open" in p.stdout, p.stdout[-3000:]
    assert not (run / "validation.csv").exists() and not (run / "selected.pt").exists()
    p = validate("validation_open")
    rows = list(csv.DictReader(open(run / "validation.csv")))
    assert [r["total_steps"] for r in rows] == ["60000", "70000"], p.stdout[-3000:]
    assert [r["selected"] for r in rows] == ["1", "0"]
    assert float(rows[0]["eval/success_rate"]) == 1.0 and float(rows[1]["eval/success_rate"]) < 1.0
    assert float(rows[0]["validation/success_rate"]) == float(rows[0]["validation_open/success_rate"]) == 1.0
    assert (run / "selected.pt").read_bytes() == (run / "evals" / "0060000.pt").read_bytes()
    # A retrained agent makes the other world's results stale: no pick stands until that world runs again.
    SAC(25, 2, hidden=(128, 128), seed=5).save(str(run / "evals" / "0070000.pt"))
    p = validate("validation_open")
    assert "validation/validation.csv judged other agents" in p.stdout + p.stderr, p.stdout[-3000:]
    assert not (run / "selected.pt").exists()
    # Run again, a world judges only the agents it has not judged: the retrained one.
    p = validate("validation")
    assert "run at 60000 steps: 100% goals, 0% collisions on 2 episodes of validation (judged before)" in p.stdout
    retrained = [line for line in p.stdout.splitlines() if "run at 70000 steps:" in line]
    assert retrained and not any("judged before" in line for line in retrained), p.stdout[-3000:]
    assert (run / "selected.pt").exists() and not (run / "validation" / "validation.partial.csv").exists()


def test_validation_without_kept_agents_says_where_it_looked(tmp_path):
    port = rosenv.free_port()
    p = subprocess.run(["roslaunch", "-p", str(port), "drl_nav", "validate.launch", "run_dir:=%s" % tmp_path],
                       env=rosenv.loopback_env(port), capture_output=True, text=True, timeout=300)
    assert "no agents kept at or after 50000 steps in %s/evals" % tmp_path in p.stdout + p.stderr


def test_an_interrupted_validation_keeps_the_agents_it_judged_over_as_many_episodes(tmp_path):
    from drl_nav.rl import validation as vn

    row = {"total_steps": 60000, "eval/success_rate": 0.5, "eval/collision_rate": 0.25, "eval/mean_return": 1 / 3,
           "eval/mean_steps": 123.0, "episodes": 32, "checkpoint": "abc"}
    vn.write_world_results(str(tmp_path), "validation", [row, dict(row, total_steps=70000, episodes=2)], partial=True)
    kept = vn.judged_before(str(tmp_path), "validation", 32)
    assert list(kept) == [(60000, "abc")] and kept[(60000, "abc")] == row  # floats round-trip exactly
    assert vn.read_world_results(str(tmp_path), "validation") is None  # a partial run is no result
    vn.write_world_results(str(tmp_path), "validation", [row])
    assert not os.path.exists(vn.partial_results_path(str(tmp_path), "validation"))
    assert vn.read_world_results(str(tmp_path), "validation") == [row]


def test_the_default_bag_is_named_after_the_world_also_when_world_is_a_path(tmp_path):
    world = os.path.abspath(os.path.join(LAUNCH, "..", "worlds", "sparse.sdf"))
    for arg in ("sparse", world):
        p = subprocess.run(["roslaunch", "--dump-params", "drl_nav", "evaluate.launch", "world:=" + arg],
                           cwd=tmp_path, env=dict(os.environ, PWD=str(tmp_path)), capture_output=True, text=True,
                           timeout=60)
        assert p.returncode == 0, p.stderr
        assert yaml.safe_load(p.stdout)["/evaluator/bag"] == str(tmp_path / "evaluation_sparse.bag")


def test_a_world_without_fixed_episodes_is_told_how_to_make_them_and_then_runs(tmp_path):
    shutil.copy(os.path.join(LAUNCH, "..", "worlds", "sparse.sdf"), tmp_path / "plain.sdf")
    out = launch(tmp_path, world=tmp_path / "plain.sdf", episodes=1, bag=tmp_path / "a.bag")
    assert "rosrun drl_nav make_episodes %s --count 64 writes them" % (tmp_path / "plain.sdf") in out, out
    assert "Traceback" not in out and not (tmp_path / "a.bag").exists()
    p = subprocess.run(["rosrun", "drl_nav", "make_episodes", str(tmp_path / "plain.sdf"), "--count", "3",
                        "--max-path", "30"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and "3 episodes" in p.stdout, p.stdout + p.stderr
    assert len(yaml.safe_load((tmp_path / "plain.episodes.yaml").read_text())) == 3
    out = launch(tmp_path, world=tmp_path / "plain.sdf", episodes=1, bag=tmp_path / "b.bag")
    assert "evaluator: " in out and (tmp_path / "b.bag").exists(), out


def test_a_perturbed_evaluation_perturbs_each_episode_the_same_way_every_time(tmp_path):
    perturb = os.path.join(LAUNCH, "..", "config", "perturb.yaml")
    traces = []
    for k, extra in enumerate(({"perturb": perturb}, {"perturb": perturb}, {})):
        states = tmp_path / ("states_%d.csv" % k)
        out = launch(tmp_path, world="sparse", first=5, episodes=1, bag=tmp_path / ("p%d.bag" % k), states=states,
                     **extra)
        assert ("every episode perturbed within" in out) == bool(extra), out
        traces.append(states.read_text())
    assert traces[0] == traces[1] and traces[0] != traces[2]
