"""Policies with memory, without ROS: on a task that needs memory (the goal's side shown only at the first
step) the memoryless SAC fails and the recurrent one, and the stacked-state one, pass, and so does the recurrent
TD3; DDPG with memory is its special case; the sequences they learn from; their checkpoints; and their place in
the training configuration."""
import numpy as np
import pytest
import torch

from drl_nav.agents import ReplayBuffer, load_agent
from drl_nav.agents.memory import (RecurrentDDPG, RecurrentSAC, RecurrentTD3, StackedDDPG, StackedSAC, StackedTD3,
                                   unroll)
from drl_nav.rl.config import ConfigError, resolve_config
from drl_nav.rl.evaluation import evaluate
from drl_nav.rl.tasks import CueTask
from drl_nav.rl.training import Trainer, make_agent

torch.set_num_threads(1)
SMALL = {"start_steps": 300, "batch_size": 32, "hidden": [32, 32], "eval_every": 0, "checkpoint_every": 0,
         "buffer_size": 20000, "lr": 3.0e-3, "gamma": 0.9}


def train(memory, run_dir, steps=2400, seed=0, algorithm="sac"):
    cfg = resolve_config(dict(SMALL, steps=steps, seed=seed, memory=memory))
    env = CueTask(seed)
    agent = make_agent(algorithm, env.obs_dim, env.act_dim, cfg)
    return agent, Trainer(env, agent, cfg, str(run_dir)).run(progress=False)


def test_the_cue_task_needs_memory_and_the_recurrent_sac_has_it(tmp_path):
    _, memoryless = train({"kind": "none"}, tmp_path / "none")
    assert memoryless["eval/success_rate"] <= 0.5  # the same observation after either cue: one side at best
    agent, recurrent = train({"kind": "gru", "units": 16, "length": 6, "burn_in": 6}, tmp_path / "gru")
    assert isinstance(agent, RecurrentSAC)
    assert recurrent["eval/success_rate"] >= 0.9, recurrent
    # Its checkpoint rebuilds the same agent, memory included, and it acts the same.
    loaded = load_agent(str(tmp_path / "gru" / "checkpoint.pt"))
    assert isinstance(loaded, RecurrentSAC) and (loaded.memory, loaded.length, loaded.burn_in) == (16, 6, 6)
    assert evaluate(CueTask(0), loaded)["eval/success_rate"] == recurrent["eval/success_rate"]


def test_the_stacked_states_remember_as_far_as_their_frames_reach(tmp_path):
    agent, stacked = train({"kind": "stack", "frames": 6}, tmp_path / "stack")
    assert isinstance(agent, StackedSAC) and agent.obs_dim == CueTask.obs_dim
    assert stacked["eval/success_rate"] >= 0.9, stacked


def test_sequences_never_span_the_buffer_seam_and_the_state_restarts_with_each_episode():
    buf = ReplayBuffer(1, 1, 10)
    for i in range(13):  # wraps: transitions 3..12 are kept, 12 the newest at index 2
        buf.add([i], [0.0], 0.0, [i + 1], 0.0, first=i % 4 == 0)
    batch = buf.sample_sequences(200, 4, np.random.default_rng(0))
    obs = batch["obs"][..., 0].numpy()
    assert (np.diff(obs, axis=1) == 1).all()  # consecutive, never 12 -> 3
    assert ((obs % 4 == 0) == (batch["starts"].numpy() == 1)).all()
    # The GRU's state after an episode start depends on nothing before it.
    cell = torch.nn.GRU(1, 3, batch_first=True)
    x = torch.randn(1, 5, 1).repeat(2, 1, 1)
    starts = torch.tensor([[0, 0, 1, 0, 0], [0, 0, 1, 0, 0]], dtype=torch.float32)
    x[1, :2] = torch.randn(2, 1)  # another past before the start
    out, last = unroll(cell, x, starts)
    assert torch.allclose(out[0, 2:], out[1, 2:]) and not torch.allclose(out[0, :2], out[1, :2])
    # As the same GRU stepped one observation at a time, its state zeroed at the start, as act() steps it.
    h, stepped = None, []
    for t in range(5):
        if t == 2:
            h = None
        o, h = cell(x[:1, t:t + 1], h)
        stepped.append(o[0, 0])
    assert torch.allclose(torch.stack(stepped), out[0], atol=1e-6) and torch.allclose(last[0], out[0, -1])


def test_the_recurrent_td3_remembers_the_cue_too(tmp_path):
    agent, recurrent = train({"kind": "gru", "units": 16, "length": 6, "burn_in": 6}, tmp_path / "gru",
                             algorithm="td3")
    assert isinstance(agent, RecurrentTD3) and len(agent.critic.heads(
        torch.zeros(1, 1, 16), torch.zeros(1, 1, CueTask.obs_dim), torch.zeros(1, 1, CueTask.act_dim))) == 2
    assert recurrent["eval/success_rate"] >= 0.9, recurrent
    loaded = load_agent(str(tmp_path / "gru" / "checkpoint.pt"))
    assert isinstance(loaded, RecurrentTD3) and loaded.policy_delay == 2
    assert evaluate(CueTask(0), loaded)["eval/success_rate"] == recurrent["eval/success_rate"]


def test_ddpg_with_memory_is_td3s_special_case_and_every_algorithm_has_both_memories():
    for kind, expected in (("gru", {"sac": RecurrentSAC, "td3": RecurrentTD3, "ddpg": RecurrentDDPG}),
                           ("stack", {"sac": StackedSAC, "td3": StackedTD3, "ddpg": StackedDDPG})):
        for algorithm, cls in expected.items():
            agent = make_agent(algorithm, 3, 2, resolve_config({"memory": {"kind": kind}}))
            assert type(agent) is cls and agent.name == "%s_%s" % (algorithm, kind)
    ddpg = make_agent("ddpg", 3, 2, resolve_config({"memory": {"kind": "gru", "units": 8}}))
    assert ddpg.critic.q2 is None and (ddpg.policy_delay, ddpg.target_noise) == (1, 0.0)
    assert not {"policy_delay", "target_noise", "noise_clip"} & set(ddpg.hyperparameters())
    assert ddpg.hyperparameters()["memory"] == 8
    # One update on sequences moves the actor at every step (no delay), and the targets with it.
    buf = ReplayBuffer(3, 2, 200)
    rng = np.random.default_rng(0)
    for i in range(200):
        buf.add(rng.random(3), rng.uniform(-1, 1, 2), rng.random(), rng.random(3), 0.0, first=i % 20 == 0)
    before = [p.clone() for p in ddpg.actor_target.parameters()]
    out = ddpg.update(ddpg.sample(buf, 8, rng))
    assert "actor_loss" in out and any(not torch.equal(a, b) for a, b in zip(before, ddpg.actor_target.parameters()))
    stacked = make_agent("td3", 3, 2, resolve_config({"memory": {"kind": "stack", "frames": 3}}))
    assert stacked.obs_dim == 3 and stacked.actor.net[0].in_features == 9


def test_memory_settings_are_checked(tmp_path):
    with pytest.raises(ConfigError, match="memory.kind"):
        resolve_config({"memory": {"kind": "lstm"}})
    with pytest.raises(ConfigError, match="'length' must be >= 1"):
        resolve_config({"memory": {"kind": "gru", "length": 0}})
    # A buffer saved before episodes were marked still loads, with no starts.
    buf = ReplayBuffer(1, 1, 10)
    buf.add([0], [0], 0, [1], 0, first=True)
    path = tmp_path / "old.npz"
    np.savez(path, obs=buf.obs[:1], act=buf.act[:1], rew=buf.rew[:1], next_obs=buf.next_obs[:1],
             terminal=buf.terminal[:1], pos=np.array(1), capacity=np.array(10))
    other = ReplayBuffer(1, 1, 10)
    other.load(str(path))
    assert len(other) == 1 and other.starts[0] == 0
