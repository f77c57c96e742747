"""SAC, TD3 and DDPG with memory, on the thesis's inputs alone (thesis §5.2 names GRU/LSTM memory as future work):

- Recurrent (RecurrentSAC, RecurrentTD3, RecurrentDDPG): a GRU in the actor and one in the critics, trained on
  sequences from the replay buffer with a zero initial state and a burn-in (R2D2, Kapturowski et al. 2019): each
  sequence's first `burn_in` steps only warm the hidden state up, and the losses are taken on the `length` steps
  after them. A sequence may run on into the next episode: the state is zeroed at that episode's first step, as
  reset() zeroes it when acting. DDPG is again TD3's special case (one critic, no smoothing, no delay).
- Stacked (StackedSAC, StackedTD3, StackedDDPG): the cheap baseline, the memoryless agent on the last `frames`
  states side by side (zeros before an episode began).

All keep the Agent interface: act() carries the memory from step to step, reset() clears it at an episode's
start, sample() draws the sequences update() needs, and checkpoints are the base class's.
"""
import collections
import copy

import numpy as np
import torch
from torch import nn

from drl_nav.agents.networks import GaussianActor, adam, frozen, mlp
from drl_nav.agents.sac import SAC
from drl_nav.agents.td3 import DDPG, TD3


def unroll(gru, obs, starts=None, h=None):
    """A one-layer batch-first GRU over [B, T, D] observations, its state zeroed at every episode start inside a
    sequence (starts: [B, T]), as act() zeroes it at reset(): [B, T, units] outputs and the last state.
    The whole batch runs in one fused call; the few sequences that cross into a new episode at step k then run
    again from k with a fresh state, and those outputs replace the first ones (in increasing k, so that a later
    start wins). A loop over the steps cost three times as much."""
    out, last = gru(obs, None if h is None else h.unsqueeze(0))
    if starts is None:
        return out, last[0]
    inside = starts.clone()
    inside[:, 0] = 0.0
    rows, cols = torch.nonzero(inside, as_tuple=True)
    for k in sorted(set(cols.tolist())):
        idx = rows[cols == k]
        again, _ = gru(obs[idx, k:])
        steps = torch.arange(k, obs.shape[1], device=obs.device)
        out = out.index_put((idx[:, None], steps[None, :]), again)
    return out, out[:, -1]


class RecurrentActor(nn.Module):
    """A GRU over the observations; the tanh-Gaussian head reads its output beside the current observation."""

    def __init__(self, obs_dim, act_dim, hidden, memory):
        super().__init__()
        self.gru = nn.GRU(obs_dim, memory, batch_first=True)
        self.head = GaussianActor(memory + obs_dim, act_dim, hidden)

    def forward(self, obs, starts=None, h=None, deterministic=False, with_log_prob=True):
        out, h = unroll(self.gru, obs, starts, h)
        act, logp = self.head(torch.cat([out, obs], dim=-1), deterministic, with_log_prob)
        return act, logp, h


class RecurrentDeterministicActor(nn.Module):
    """A GRU over the observations; a tanh head reads its output beside the current observation (TD3, DDPG)."""

    def __init__(self, obs_dim, act_dim, hidden, memory):
        super().__init__()
        self.gru = nn.GRU(obs_dim, memory, batch_first=True)
        self.head = mlp(memory + obs_dim, act_dim, hidden)

    def forward(self, obs, starts=None, h=None):
        out, h = unroll(self.gru, obs, starts, h)
        return torch.tanh(self.head(torch.cat([out, obs], dim=-1))), h


class RecurrentCritic(nn.Module):
    """Q heads (two with `twin`, for clipped double Q) on one GRU's output over the observations, the
    observation and the action."""

    def __init__(self, obs_dim, act_dim, hidden, memory, twin=True):
        super().__init__()
        self.gru = nn.GRU(obs_dim, memory, batch_first=True)
        self.q1 = mlp(memory + obs_dim + act_dim, 1, hidden)
        self.q2 = mlp(memory + obs_dim + act_dim, 1, hidden) if twin else None

    def features(self, obs, starts=None):
        return unroll(self.gru, obs, starts)[0]

    def heads(self, features, obs, act):
        x = torch.cat([features, obs, act], dim=-1)
        q1 = self.q1(x).squeeze(-1)
        return (q1, self.q2(x).squeeze(-1)) if self.q2 is not None else (q1,)

    def forward(self, obs, act, starts=None):
        return self.heads(self.features(obs, starts), obs, act)


TD3_ONLY = ("policy_delay", "target_noise", "noise_clip")  # what DDPG's hyperparameters leave out


class Recurrent:
    """What the recurrent agents share: the sequences' sizes, the acting state, the sequence batches and the
    burn-in's mask."""

    def init_memory(self, memory, length, burn_in):
        self.memory, self.length, self.burn_in = int(memory), int(length), int(burn_in)
        self.h = None

    def hyperparameters(self):
        return dict(super().hyperparameters(), memory=self.memory, length=self.length, burn_in=self.burn_in)

    def reset(self):
        self.h = None

    def sample(self, buffer, batch, rng):
        return self.on_device(buffer.sample_sequences(batch, self.burn_in + self.length, rng))

    def loss_weights(self, b):
        """Per-step weights of a batch of sequences, summing to 1: zero on the burn-in."""
        mask = torch.ones_like(b["rew"])
        mask[:, :self.burn_in] = 0.0
        return mask / mask.sum()


class RecurrentSAC(Recurrent, SAC):
    name = "sac_gru"

    def __init__(self, obs_dim, act_dim, hidden=(256, 256), gamma=0.99, tau=0.005, lr=3e-4, seed=0,
                 init_alpha=0.2, target_entropy=None, memory=64, length=16, burn_in=8):
        super().__init__(obs_dim, act_dim, hidden, gamma, tau, lr, seed, init_alpha, target_entropy)
        self.init_memory(memory, length, burn_in)
        # The memoryless networks SAC built are replaced before any optimiser step.
        self.actor = RecurrentActor(obs_dim, act_dim, hidden, self.memory)
        self.critic = RecurrentCritic(obs_dim, act_dim, hidden, self.memory)
        self.critic_target = RecurrentCritic(obs_dim, act_dim, hidden, self.memory)
        self.critic_target.load_state_dict(self.critic.state_dict())
        self.modules.update(actor=self.actor, critic=self.critic, critic_target=self.critic_target)
        self.optimizers.update(actor=adam(self.actor.parameters(), lr), critic=adam(self.critic.parameters(), lr))

    def act(self, obs, deterministic=False):
        with torch.no_grad():
            a, _, self.h = self.actor(self.tensor(obs).unsqueeze(0), h=self.h, deterministic=deterministic,
                                      with_log_prob=False)
        return a[0, 0].cpu().numpy().astype(np.float32)

    def update(self, b):
        starts = b["starts"]
        weight = self.loss_weights(b)
        alpha = self.temperature.log_alpha.exp().detach()
        with torch.no_grad():
            # next_obs[t] continues obs[t]'s episode: the same starts zero the state.
            next_act, next_logp, _ = self.actor(b["next_obs"], starts)
            next_q = torch.min(*self.critic_target(b["next_obs"], next_act, starts))
            target = b["rew"] + self.gamma * (1.0 - b["terminal"]) * (next_q - alpha * next_logp)
        features = self.critic.features(b["obs"], starts)
        q1, q2 = self.critic.heads(features, b["obs"], b["act"])
        critic_loss = (weight * ((q1 - target) ** 2 + (q2 - target) ** 2)).sum()
        self.optimizers["critic"].zero_grad()
        critic_loss.backward()
        self.optimizers["critic"].step()

        with frozen(self.critic):
            # The critic's memory does not depend on the action: its unroll above serves the actor's loss too
            # (from the weights before the critic's step, as the twin heads' are here after it).
            act, logp, _ = self.actor(b["obs"], starts)
            q = torch.min(*self.critic.heads(features.detach(), b["obs"], act))
            actor_loss = (weight * (alpha * logp - q)).sum()
            self.optimizers["actor"].zero_grad()
            actor_loss.backward()
            self.optimizers["actor"].step()

        return self.finish_update(critic_loss, actor_loss, q1, logp, weight)


class RecurrentTD3(Recurrent, TD3):
    name = "td3_gru"

    def __init__(self, obs_dim, act_dim, hidden=(256, 256), gamma=0.99, tau=0.005, lr=3e-4, seed=0,
                 policy_delay=2, target_noise=0.2, noise_clip=0.5, exploration_noise=0.1, memory=64, length=16,
                 burn_in=8):
        super().__init__(obs_dim, act_dim, hidden, gamma, tau, lr, seed, policy_delay, target_noise, noise_clip,
                         exploration_noise)
        self.init_memory(memory, length, burn_in)
        self.actor = RecurrentDeterministicActor(obs_dim, act_dim, hidden, self.memory)
        self.critic = RecurrentCritic(obs_dim, act_dim, hidden, self.memory, twin=self.twin)
        self.actor_target, self.critic_target = copy.deepcopy(self.actor), copy.deepcopy(self.critic)
        self.modules = {"actor": self.actor, "critic": self.critic, "actor_target": self.actor_target,
                        "critic_target": self.critic_target}
        self.optimizers = {"actor": adam(self.actor.parameters(), lr), "critic": adam(self.critic.parameters(), lr)}

    def act(self, obs, deterministic=False):
        with torch.no_grad():
            a, self.h = self.actor(self.tensor(obs).unsqueeze(0), h=self.h)
        a = a[0, 0].cpu().numpy()
        if not deterministic:
            a = a + self.rng.normal(0.0, self.exploration_noise, size=a.shape)
        return np.clip(a, -1.0, 1.0).astype(np.float32)

    def update(self, b):
        return super().update(dict(b, weight=self.loss_weights(b)))

    def next_action(self, b):
        return self.actor_target(b["next_obs"], b["starts"])[0]

    def target_q(self, b, next_act):
        return self.critic_target(b["next_obs"], next_act, b["starts"])

    def q_values(self, b):
        features = self.critic.features(b["obs"], b["starts"])
        return self.critic.heads(features, b["obs"], b["act"]), features

    def policy_q(self, b, features):
        # As in RecurrentSAC: the critic's memory from its unroll in q_values, which the action does not enter.
        return self.critic.heads(features.detach(), b["obs"], self.actor(b["obs"], b["starts"])[0])[0]

    def squared_error(self, b, q, target):
        return (b["weight"] * (q - target) ** 2).sum()

    def batch_mean(self, b, x):
        return (b["weight"] * x).sum()


class RecurrentDDPG(RecurrentTD3):
    """DDPG is TD3 without its three changes, here as there."""
    name = "ddpg_gru"
    twin = False

    def __init__(self, obs_dim, act_dim, hidden=(256, 256), gamma=0.99, tau=0.005, lr=3e-4, seed=0,
                 exploration_noise=0.1, memory=64, length=16, burn_in=8, **ignored_td3_only):
        super().__init__(obs_dim, act_dim, hidden, gamma, tau, lr, seed, policy_delay=1, target_noise=0.0,
                         noise_clip=0.0, exploration_noise=exploration_noise, memory=memory, length=length,
                         burn_in=burn_in)

    def hyperparameters(self):
        return {k: v for k, v in super().hyperparameters().items() if k not in TD3_ONLY}


class Stacked:
    """The memoryless agent on the last `frames` states side by side: the networks read obs_dim * frames."""

    def __init__(self, obs_dim, act_dim, frames=4, **options):
        self.frames = int(frames)
        super().__init__(obs_dim * self.frames, act_dim, **options)
        self.obs_dim = int(obs_dim)  # the environment's; the networks read `frames` of them
        self.stack = collections.deque(maxlen=self.frames)

    def hyperparameters(self):
        return dict(super().hyperparameters(), frames=self.frames)

    def reset(self):
        self.stack.clear()

    def act(self, obs, deterministic=False):
        self.stack.append(np.asarray(obs, np.float32))
        frames = [np.zeros(self.obs_dim, np.float32)] * (self.frames - len(self.stack)) + list(self.stack)
        return super().act(np.concatenate(frames), deterministic)

    def sample(self, buffer, batch, rng):
        return self.on_device(buffer.sample_sequences(batch, self.frames, rng))

    def update(self, b):
        # Frame j of a window is part of its last step's episode when no episode starts after it: the others read
        # as zeros, as act() has them before an episode's first frames.
        starts = b["starts"]
        after = torch.flip(torch.cumsum(torch.flip(starts, [1]), dim=1), [1]) - starts  # starts after frame j
        keep = (after == 0).float().unsqueeze(-1)
        obs = (b["obs"] * keep).flatten(1)
        next_frames = torch.cat([b["obs"][:, 1:], b["next_obs"][:, -1:]], dim=1)
        next_keep = torch.cat([keep[:, 1:], torch.ones_like(keep[:, -1:])], dim=1)
        next_obs = (next_frames * next_keep).flatten(1)
        return super().update({"obs": obs, "act": b["act"][:, -1], "rew": b["rew"][:, -1], "next_obs": next_obs,
                               "terminal": b["terminal"][:, -1]})


class StackedSAC(Stacked, SAC):
    name = "sac_stack"


class StackedTD3(Stacked, TD3):
    name = "td3_stack"


class StackedDDPG(Stacked, DDPG):
    name = "ddpg_stack"
