"""NavEnv and the rewards with a stand-in simulator: the state of thesis §3.1,
its goal moved by a path guide, episode ends, the reward terms, and refused
observations."""
import math
from types import SimpleNamespace

import numpy as np
import pytest
import yaml

from drl_nav.rl.actions import to_velocity
from drl_nav.rl.env import OBS_DIM, NavEnv, ObservationError
from drl_nav.rl.state import heading_eq3
from drl_nav.rl.rewards import Reward, RewardError, load_config
from drl_nav.common.paths import package_path
from drl_nav.common.rundir import RunDir

REWARDS = load_config(package_path("config", "rewards.yaml"))


class FakeSim:
    """Moves straight towards +x by v * 0.1 per step; the goal is at x = 2.05."""

    def __init__(self, sectors=None, collide_at=None):
        self.sectors, self.collide_at = sectors, collide_at

    def _obs(self, v=0.0, w=0.0):
        d = 2.05 - self.x
        return SimpleNamespace(stamp=self.n, step=self.n, sectors=self.sectors or [5.0] * 21, goal_distance=abs(d),
                               heading_error=0.0 if d > 0 else math.pi, collision=self.n == self.collide_at,
                               command_linear=v, command_angular=w, min_range=5.0, collision_with="",
                               collision_moving=False)

    def reset(self, start=None, goal=None, seed=None, max_goal_distance=0.0, **state):
        self.x, self.n, self.last_reset = 0.0, 0, dict(start=start, goal=goal, seed=seed, limit=max_goal_distance,
                                                       **state)
        return self._obs()

    def step(self, v, w):
        self.x += v * 0.1
        self.n += 1
        return self._obs(v, w)


class FakeMapper:
    def reset(self):
        return 0.1

    def gain(self, stamp):
        return SimpleNamespace(gain=400, pose=SimpleNamespace(x=0.0, y=0.0, theta=0.0))  # 1 m^2 at 5 cm


def test_state_layout_and_heading_normalisation():
    env = NavEnv(FakeSim(), Reward("dense", REWARDS), FakeMapper())
    s = env.reset(seed=1)
    assert s.shape == (OBS_DIM,) and OBS_DIM == 25
    assert np.allclose(s[:21], 0.5) and s[21] == pytest.approx(0.205) and s[22] == 0.0
    assert heading_eq3(1.5 * math.pi) == pytest.approx(-0.5)
    assert heading_eq3(-1.5 * math.pi) == pytest.approx(0.5)
    s, *_ = env.step([1.0, 0.0])
    assert list(s[23:]) == [1.0, 0.0]  # the previous action


def test_initial_action_rest_starts_the_state_from_the_action_that_stands_the_robot():
    env = NavEnv(FakeSim(), Reward("dense", REWARDS), FakeMapper(), initial_action="rest")
    s = env.reset(seed=1)
    assert list(s[23:]) == [-1.0, 0.0] and to_velocity(s[23:]) == (0.0, 0.0)
    s, *_ = env.step([0.5, 0.25])
    assert list(s[23:]) == [0.5, 0.25]
    assert list(env.reset(seed=2)[23:]) == [-1.0, 0.0]  # every episode, not the first alone
    # zero, the default (the thesis-method and first guided grids'): 0.5 m/s in action space.
    assert list(NavEnv(FakeSim(), Reward("dense", REWARDS), FakeMapper()).reset(seed=1)[23:]) == [0.0, 0.0]
    with pytest.raises(ValueError, match="env/initial_action: unknown 'moving'"):
        NavEnv(FakeSim(), Reward("dense", REWARDS), FakeMapper(), initial_action="moving")


def test_a_runs_initial_action_is_read_from_its_config_and_is_zero_before_the_choice(tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    (run / "config.yaml").write_text(yaml.safe_dump({"guidance": "path", "env": {"max_steps": 500}}))
    assert RunDir(str(run)).initial_action() == "zero"
    (run / "config.yaml").write_text(yaml.safe_dump({"env": {"initial_action": "rest"}}))
    assert RunDir(str(run)).initial_action() == RunDir.of_policy(str(run / "selected.pt")).initial_action() == "rest"
    assert RunDir.of_policy(str(tmp_path / "bare.pt")).initial_action() == "zero"


class SteeringGuide:
    """A guide that puts the goal 5 m away, 90 deg to the left, from the second step on."""

    def __init__(self):
        self.begun, self.calls = 0, 0

    def begin(self, obs, pose):
        self.begun += 1

    def goal(self, obs, pose):
        self.calls += 1
        return (obs.goal_distance, obs.heading_error) if obs.step == 0 else (5.0, math.pi / 2)


def test_a_guide_replaces_the_goal_in_the_state_but_not_in_the_reward():
    guide = SteeringGuide()
    env = NavEnv(FakeSim(), Reward("dense", REWARDS), FakeMapper(), guide=guide)
    s = env.reset(seed=1)
    assert s[21] == pytest.approx(0.205) and s[22] == 0.0 and guide.begun == 1
    s, r, terminated, truncated, info = env.step([1.0, 0.0])
    assert s[21] == pytest.approx(0.5) and s[22] == pytest.approx(0.5)
    unguided = NavEnv(FakeSim(), Reward("dense", REWARDS), FakeMapper())
    unguided.reset(seed=1)
    assert r == unguided.step([1.0, 0.0])[1] and info["terms"]["progress"] > 0  # the true goal's progress
    with pytest.raises(ValueError, match="mapper"):
        NavEnv(FakeSim(), Reward("sparse", REWARDS), None, guide=guide)


def test_goal_is_terminal_and_the_step_limit_truncates():
    env = NavEnv(FakeSim(), Reward("sparse", REWARDS), max_steps=100)
    env.reset()
    done, n = False, 0
    while not done:
        _, r, terminated, truncated, info = env.step([1.0, 0.0])  # 1 m/s
        done, n = terminated or truncated, n + 1
    assert terminated and not truncated and info["outcome"] == "goal" and r == 200.0
    assert n == 18  # 0.1 m per step: after 18 steps 0.25 m from the goal, inside its 0.3 m radius
    env = NavEnv(FakeSim(), Reward("sparse", REWARDS), max_steps=5)
    env.reset()
    for _ in range(5):
        _, _, terminated, truncated, info = env.step([-1.0, 0.0])  # standing still
    assert truncated and not terminated and info["outcome"] == "timeout"


def test_collision_ends_with_the_penalty():
    env = NavEnv(FakeSim(collide_at=3), Reward("dense", REWARDS), FakeMapper())
    env.reset()
    for _ in range(3):
        _, r, terminated, _, info = env.step([0.0, 0.0])
    assert terminated and info["outcome"] == "collision" and r == -100.0


def test_dense_terms():
    env = NavEnv(FakeSim(), Reward("dense", REWARDS), FakeMapper())
    env.reset()
    _, r, _, _, info = env.step([1.0, 0.0])  # v = 1, w = 0: 0.1 m closer of 2.05 m
    t = info["terms"]
    assert t["progress"] == pytest.approx(100.0 * 0.1 / 2.05)
    assert t["smooth"] == pytest.approx(-0.05 * 1.0)
    assert t["velocity"] == pytest.approx(0.1)
    assert t["map"] == pytest.approx(0.2 * 1.0 / 1.95)
    assert t["laser"] == 0.0 and r == pytest.approx(sum(t.values()))


@pytest.mark.parametrize("name", ["sparse", "slam", "dense"])
def test_the_goal_is_worth_more_than_driving_in_circles_for_ever(name):
    # A time limit is no terminal, so the critic values a loop at full speed, far from walls and with
    # nothing new mapped, as that step's reward for ever: r / (1 - gamma). The goal must pay more.
    with open(package_path("config", "train.yaml")) as f:
        gamma = yaml.safe_load(f)["gamma"]
    reward = Reward(name, REWARDS)
    loop, _ = reward("", 1.0, 0.0, 1.0, 0.0, 3.0, 3.0, 5.0, 5.0, 0.0)
    goal, _ = reward("goal", 1.0, 0.0, 1.0, 0.0, 0.3, 0.2, 5.0, 5.0, 0.0)
    assert goal > 1.5 * loop / (1.0 - gamma), (name, goal, loop)


def test_slam_gain_term_and_sparse_velocity():
    env = NavEnv(FakeSim(), Reward("slam", REWARDS), FakeMapper())
    env.reset()
    _, _, _, _, info = env.step([-1.0, 0.5])  # v = 0: the goal stays 2.05 m away
    assert info["terms"]["gain"] == pytest.approx(1.0 * 1.0 / 2.05)
    r, terms = Reward("sparse", REWARDS)("", 0.6, -0.4, 0, 0, 2, 2, 2, 5, 0)
    assert r == pytest.approx(0.6 - 0.4) and set(terms) == {"terminal", "velocity"}


def test_bad_input_is_refused_with_the_field():
    env = NavEnv(FakeSim(sectors=[float("nan")] * 21), Reward("sparse", REWARDS))
    with pytest.raises(ObservationError, match="non-finite sectors"):
        env.reset()
    env = NavEnv(FakeSim(sectors=[1.0] * 20), Reward("sparse", REWARDS))
    with pytest.raises(ObservationError, match="20 sectors"):
        env.reset()
    env = NavEnv(FakeSim(), Reward("sparse", REWARDS))
    env.reset()
    with pytest.raises(ObservationError, match="non-finite action"):
        env.step([float("nan"), 0.0])
    with pytest.raises(ValueError, match="needs the mapper"):
        NavEnv(FakeSim(), Reward("dense", REWARDS))
    with pytest.raises(RewardError, match="unknown reward 'shaped'"):
        Reward("shaped", REWARDS)
    with pytest.raises(RewardError, match="sparse.goal must be a number, got 'lots'"):
        Reward("sparse", dict(REWARDS, sparse=dict(REWARDS["sparse"], goal="lots")))


def test_curriculum_widens_the_goal_draw():
    sim = FakeSim()
    env = NavEnv(sim, Reward("sparse", REWARDS), curriculum_start=4.0, curriculum_steps=100)
    env.reset()
    assert sim.last_reset["limit"] == pytest.approx(4.0)
    env.total_steps = 50
    env.reset()
    assert sim.last_reset["limit"] == pytest.approx(17.0)
    env.total_steps = 100
    env.reset()
    assert sim.last_reset["limit"] == 0.0  # the whole world


def test_the_state_source_goes_to_the_simulator_at_every_reset():
    sim = FakeSim()
    env = NavEnv(sim, Reward("dense", REWARDS), FakeMapper(), state_source="cloud")
    env.reset(seed=1)
    assert sim.last_reset["state_source"] == "cloud"
    env.eval_episodes, env.fixed = 1, [((0.0, 0.0, 0.0), (2.05, 0.0))]
    env.reset_eval(0)
    assert sim.last_reset["state_source"] == "cloud"
    NavEnv(sim, Reward("dense", REWARDS), FakeMapper()).reset(seed=1)
    assert "state_source" not in sim.last_reset  # "": the simulator as it is


def test_extra_rewards_are_summed_beside_the_reward_from_the_same_steps():
    # A sparse run evaluated on the dense yardstick: the sparse reward, computed from the same inputs, beside it.
    own = Reward("sparse", REWARDS)
    env = NavEnv(FakeSim(), Reward("dense", REWARDS), FakeMapper(), extra_rewards={"own": own})
    env.reset(seed=0)
    seen = []
    for _ in range(5):
        _, r, _, _, info = env.step(np.array([0.5, 0.2], np.float32))
        seen.append((r, info["extra_rewards"]["own"]))
    v, w = to_velocity(np.array([0.5, 0.2]))
    sparse = REWARDS["sparse"]
    for r, o in seen:
        assert o == pytest.approx(sparse["linear"] * v - sparse["angular"] * abs(w), rel=1e-5)
        assert r != pytest.approx(o)
    with pytest.raises(ValueError, match="the slam reward needs the mapper's gain"):
        NavEnv(FakeSim(), Reward("sparse", REWARDS), None, extra_rewards={"own": Reward("slam", REWARDS)})


def test_a_runs_own_reward_comes_from_its_config():
    from drl_nav.rl.rewards import run_reward
    config = {"reward": "dense", "rewards": dict(REWARDS, dense=dict(REWARDS["dense"], smooth=0.5))}
    own = run_reward(config)
    assert own.name == "dense" and own.c["smooth"] == 0.5
    assert run_reward({}) is None and run_reward({"reward": "dense"}) is None
    with pytest.raises(RewardError, match="the run's config.yaml"):
        run_reward({"reward": "dense", "rewards": {"goal_radius": 0.3}})
