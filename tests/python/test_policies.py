"""The shipped policies load with the safe loader and fit the environment."""
import os

import numpy as np
import pytest
import yaml

from drl_nav.agents import load_agent
from drl_nav.env import ACT_DIM, OBS_DIM
from drl_nav.evaluate_node import resolve_policy

REPO = os.path.join(os.path.dirname(__file__), "..", "..")
GRIDS = ("policies", "policies_thesis_method", "policies_rest")
LEARNED = sorted(os.path.join(grid, n) for grid in GRIDS for n in os.listdir(os.path.join(REPO, grid))
                 if os.path.exists(os.path.join(REPO, grid, n, "config.yaml")))


@pytest.mark.parametrize("grid", GRIDS)
def test_the_sac_dense_seeds_are_shipped(grid):
    assert {os.path.join(grid, "sac_dense_s%d" % seed) for seed in range(3)} <= set(LEARNED)


@pytest.mark.parametrize("run", LEARNED)
def test_policy_loads_and_acts(run):
    with open(os.path.join(REPO, run, "config.yaml")) as f:
        cfg = yaml.safe_load(f)
    agent = load_agent(resolve_policy(os.path.join(REPO, run)))
    assert agent.name == cfg["algorithm"] and (agent.obs_dim, agent.act_dim) == (OBS_DIM, ACT_DIM)
    obs = np.concatenate([np.full(21, 0.8), [0.5, 0.0], [0.0, 0.0]]).astype(np.float32)
    a = agent.act(obs, deterministic=True)
    assert a.shape == (2,) and np.all(np.abs(a) <= 1.0)
    if (cfg["algorithm"], cfg["reward"]) == ("sac", "dense"):
        assert a[0] > 0.0  # open space, goal straight ahead: it drives faster than half speed
