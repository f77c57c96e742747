"""The shipped policies load with the safe loader and fit the environment."""
import os

import numpy as np
import pytest
import yaml

from drl_nav.agents import load_agent
from drl_nav.env import ACT_DIM, OBS_DIM
from drl_nav.evaluate_node import resolve_policy

POLICIES = os.path.join(os.path.dirname(__file__), "..", "..", "policies")
LEARNED = sorted(n for n in os.listdir(POLICIES) if os.path.exists(os.path.join(POLICIES, n, "config.yaml")))


def test_the_sac_dense_seeds_are_shipped():
    assert {"sac_dense_s0", "sac_dense_s1", "sac_dense_s2"} <= set(LEARNED)


@pytest.mark.parametrize("run", LEARNED)
def test_policy_loads_and_acts(run):
    with open(os.path.join(POLICIES, run, "config.yaml")) as f:
        cfg = yaml.safe_load(f)
    agent = load_agent(resolve_policy(os.path.join(POLICIES, run)))
    assert agent.name == cfg["algorithm"] and (agent.obs_dim, agent.act_dim) == (OBS_DIM, ACT_DIM)
    obs = np.concatenate([np.full(21, 0.8), [0.5, 0.0], [0.0, 0.0]]).astype(np.float32)
    a = agent.act(obs, deterministic=True)
    assert a.shape == (2,) and np.all(np.abs(a) <= 1.0)
    if (cfg["algorithm"], cfg["reward"]) == ("sac", "dense"):
        assert a[0] > 0.0  # open space, goal straight ahead: it drives faster than half speed
