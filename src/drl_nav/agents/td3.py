"""TD3 (Fujimoto et al. 2018) and DDPG (Lillicrap et al. 2016), thesis §3.2.1–3.2.2.

DDPG is TD3 without its three changes: one critic instead of clipped double Q,
no target policy smoothing, and an actor updated at every step.
"""
import copy

import numpy as np
import torch
from torch import nn

from drl_nav.agents.base import Agent
from drl_nav.agents.networks import Critic, DeterministicActor, adam, frozen, soft_update


class TD3(Agent):
    name = "td3"
    twin = True

    def __init__(self, obs_dim, act_dim, hidden=(256, 256), gamma=0.99, tau=0.005, lr=3e-4, seed=0,
                 policy_delay=2, target_noise=0.2, noise_clip=0.5, exploration_noise=0.1):
        super().__init__(obs_dim, act_dim, hidden, gamma, tau, lr, seed)
        self.policy_delay, self.target_noise = int(policy_delay), float(target_noise)
        self.noise_clip, self.exploration_noise = float(noise_clip), float(exploration_noise)
        self.actor = DeterministicActor(obs_dim, act_dim, hidden)
        self.critic = Critic(obs_dim, act_dim, hidden, twin=self.twin)
        self.actor_target, self.critic_target = copy.deepcopy(self.actor), copy.deepcopy(self.critic)
        self.modules = {"actor": self.actor, "critic": self.critic, "actor_target": self.actor_target,
                        "critic_target": self.critic_target}
        self.optimizers = {"actor": adam(self.actor.parameters(), lr),
                           "critic": adam(self.critic.parameters(), lr)}

    def hyperparameters(self):
        return dict(super().hyperparameters(), policy_delay=self.policy_delay, target_noise=self.target_noise,
                    noise_clip=self.noise_clip, exploration_noise=self.exploration_noise)

    def act(self, obs, deterministic=False):
        with torch.no_grad():
            a = self.actor(self.tensor(obs))[0].cpu().numpy()
        if not deterministic:
            a = a + self.rng.normal(0.0, self.exploration_noise, size=a.shape)
        return np.clip(a, -1.0, 1.0).astype(np.float32)

    def update(self, b):
        with torch.no_grad():
            next_act = self.next_action(b)
            if self.target_noise > 0:  # target policy smoothing
                noise = (torch.randn_like(next_act) * self.target_noise).clamp(-self.noise_clip, self.noise_clip)
                next_act = (next_act + noise).clamp(-1.0, 1.0)
            next_q = torch.min(torch.stack(self.target_q(b, next_act)), dim=0).values
            target = b["rew"] + self.gamma * (1.0 - b["terminal"]) * next_q
        qs, context = self.q_values(b)
        critic_loss = sum(self.squared_error(b, q, target) for q in qs)
        self.optimizers["critic"].zero_grad()
        critic_loss.backward()
        self.optimizers["critic"].step()
        self.updates += 1
        out = {"critic_loss": float(critic_loss), "q_mean": float(self.batch_mean(b, qs[0]))}
        if self.updates % self.policy_delay == 0:
            with frozen(self.critic):
                actor_loss = -self.batch_mean(b, self.policy_q(b, context))
                self.optimizers["actor"].zero_grad()
                actor_loss.backward()
                self.optimizers["actor"].step()
            soft_update(self.actor_target, self.actor, self.tau)
            soft_update(self.critic_target, self.critic, self.tau)
            out["actor_loss"] = float(actor_loss)
        return out

    # How the networks read a batch and how its losses average: what an agent with memory changes
    # (drl_nav.agents.memory.RecurrentTD3), the update above staying TD3's.
    def next_action(self, b):
        return self.actor_target(b["next_obs"])

    def target_q(self, b, next_act):
        return self.critic_target(b["next_obs"], next_act)

    def q_values(self, b):
        """The critics' values of the batch's actions, and what policy_q may reuse of their computation."""
        return self.critic(b["obs"], b["act"]), None

    def policy_q(self, b, context):
        return self.critic(b["obs"], self.actor(b["obs"]))[0]

    def squared_error(self, b, q, target):
        return nn.functional.mse_loss(q, target)

    def batch_mean(self, b, x):
        return x.mean()


class DDPG(TD3):
    name = "ddpg"
    twin = False

    def __init__(self, obs_dim, act_dim, hidden=(256, 256), gamma=0.99, tau=0.005, lr=3e-4, seed=0,
                 exploration_noise=0.1, **ignored_td3_only):
        super().__init__(obs_dim, act_dim, hidden, gamma, tau, lr, seed, policy_delay=1, target_noise=0.0,
                         noise_clip=0.0, exploration_noise=exploration_noise)

    def hyperparameters(self):
        hp = super().hyperparameters()
        for k in ("policy_delay", "target_noise", "noise_clip"):
            hp.pop(k)
        return hp
