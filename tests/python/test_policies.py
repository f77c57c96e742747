"""The shipped policies load with the safe loader and fit the environment."""
import os

import numpy as np
import pytest
import yaml

from drl_nav.agents import load_agent
from drl_nav.rl.env import ACT_DIM, OBS_DIM
from drl_nav.common.names import ALGORITHMS, REWARDS
from drl_nav.common.rundir import RunDir

REPO = os.path.join(os.path.dirname(__file__), "..", "..")
# What tells the shipped grid from the first guided one: the state's previous action at a reset.
INITIAL_ACTION = {"results/grids/rest": "rest", "results/grids/initial_zero": "zero",
                  "results/grids/thesis_method": "zero"}
GRIDS = tuple(INITIAL_ACTION)
LEARNED = sorted(os.path.join(grid, n) for grid in GRIDS for n in os.listdir(os.path.join(REPO, grid))
                 if os.path.exists(os.path.join(REPO, grid, n, "config.yaml")))


@pytest.mark.parametrize("grid", GRIDS)
def test_the_sac_dense_seeds_are_shipped(grid):
    assert {os.path.join(grid, "sac_dense_s%d" % seed) for seed in range(3)} <= set(LEARNED)


@pytest.mark.parametrize("grid", GRIDS)
def test_each_grid_is_whole_and_trained_alike(grid):
    runs = {os.path.basename(r) for r in LEARNED if os.path.dirname(r) == grid}
    assert runs == {"%s_%s_s%d" % (a, r, s) for a in ALGORITHMS for r in REWARDS for s in range(3)}
    assert {RunDir(os.path.join(REPO, grid, run)).initial_action() for run in runs} == {INITIAL_ACTION[grid]}


@pytest.mark.parametrize("run", LEARNED)
def test_policy_loads_and_acts(run):
    with open(os.path.join(REPO, run, "config.yaml")) as f:
        cfg = yaml.safe_load(f)
    agent = load_agent(RunDir(os.path.join(REPO, run)).policy())
    assert agent.name == cfg["algorithm"] and (agent.obs_dim, agent.act_dim) == (OBS_DIM, ACT_DIM)
    obs = np.concatenate([np.full(21, 0.8), [0.5, 0.0], [0.0, 0.0]]).astype(np.float32)
    a = agent.act(obs, deterministic=True)
    assert a.shape == (2,) and np.all(np.abs(a) <= 1.0)
    if (cfg["algorithm"], cfg["reward"]) == ("sac", "dense"):
        assert a[0] > 0.0  # open space, goal straight ahead: it drives faster than half speed
