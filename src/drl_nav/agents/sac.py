"""Soft Actor-Critic (Haarnoja et al. 2018), thesis §3.2.3: twin critics, a
tanh-Gaussian policy and a learned temperature alpha."""
import copy

import numpy as np
import torch
from torch import nn

from drl_nav.agents.base import Agent
from drl_nav.agents.networks import Critic, GaussianActor, adam, frozen, soft_update


class SAC(Agent):
    name = "sac"

    def __init__(self, obs_dim, act_dim, hidden=(256, 256), gamma=0.99, tau=0.005, lr=3e-4, seed=0,
                 init_alpha=0.2, target_entropy=None):
        super().__init__(obs_dim, act_dim, hidden, gamma, tau, lr, seed)
        self.init_alpha = float(init_alpha)
        self.target_entropy = float(-act_dim if target_entropy is None else target_entropy)
        self.actor = GaussianActor(obs_dim, act_dim, hidden)
        self.critic = Critic(obs_dim, act_dim, hidden, twin=True)
        self.critic_target = copy.deepcopy(self.critic)
        self.temperature = nn.Module()  # holds log_alpha so checkpoints treat it like the networks
        self.temperature.log_alpha = nn.Parameter(torch.tensor(np.log(self.init_alpha), dtype=torch.float32))
        self.modules = {"actor": self.actor, "critic": self.critic, "critic_target": self.critic_target,
                        "temperature": self.temperature}
        self.optimizers = {"actor": adam(self.actor.parameters(), lr),
                           "critic": adam(self.critic.parameters(), lr),
                           "alpha": adam([self.temperature.log_alpha], lr)}

    @property
    def alpha(self):
        return float(self.temperature.log_alpha.exp())

    def hyperparameters(self):
        return dict(super().hyperparameters(), init_alpha=self.init_alpha, target_entropy=self.target_entropy)

    def act(self, obs, deterministic=False):
        with torch.no_grad():
            a, _ = self.actor(self.tensor(obs), deterministic=deterministic, with_log_prob=False)
        return a[0].cpu().numpy().astype(np.float32)

    def update(self, b):
        alpha = self.temperature.log_alpha.exp().detach()
        with torch.no_grad():
            next_act, next_logp = self.actor(b["next_obs"])
            next_q = torch.min(torch.stack(self.critic_target(b["next_obs"], next_act)), dim=0).values
            target = b["rew"] + self.gamma * (1.0 - b["terminal"]) * (next_q - alpha * next_logp)
        q1, q2 = self.critic(b["obs"], b["act"])
        critic_loss = nn.functional.mse_loss(q1, target) + nn.functional.mse_loss(q2, target)
        self.optimizers["critic"].zero_grad()
        critic_loss.backward()
        self.optimizers["critic"].step()

        with frozen(self.critic):
            act, logp = self.actor(b["obs"])
            q = torch.min(torch.stack(self.critic(b["obs"], act)), dim=0).values
            actor_loss = (alpha * logp - q).mean()
            self.optimizers["actor"].zero_grad()
            actor_loss.backward()
            self.optimizers["actor"].step()

        return self.finish_update(critic_loss, actor_loss, q1, logp)

    def finish_update(self, critic_loss, actor_loss, q1, logp, weight=None):
        """The temperature's step, the targets' soft update and the scalars to log, which SAC with memory shares.
        weight: per-sample weights that sum to 1 (a sequence's masked steps); none: the batch mean."""
        mean = (lambda x: x.mean()) if weight is None else (lambda x: (weight * x).sum())
        alpha_loss = -mean(self.temperature.log_alpha * (logp.detach() + self.target_entropy))
        self.optimizers["alpha"].zero_grad()
        alpha_loss.backward()
        self.optimizers["alpha"].step()

        soft_update(self.critic_target, self.critic, self.tau)
        self.updates += 1
        return {"critic_loss": float(critic_loss), "actor_loss": float(actor_loss), "alpha": self.alpha,
                "q_mean": float(mean(q1)), "entropy": float(-mean(logp))}
