"""The networks the three algorithms share, and the optimiser plumbing around them."""
import contextlib
import math

import torch
from torch import nn


def mlp(inputs, outputs, hidden):
    layers, last = [], inputs
    for width in hidden:
        layers += [nn.Linear(last, width), nn.ReLU()]
        last = width
    layers.append(nn.Linear(last, outputs))
    return nn.Sequential(*layers)


class Critic(nn.Module):
    """Q(s, a); `twin` adds a second, independent Q for clipped double Q-learning."""

    def __init__(self, obs_dim, act_dim, hidden, twin):
        super().__init__()
        self.q1 = mlp(obs_dim + act_dim, 1, hidden)
        self.q2 = mlp(obs_dim + act_dim, 1, hidden) if twin else None

    def forward(self, obs, act):
        x = torch.cat([obs, act], dim=-1)
        q1 = self.q1(x).squeeze(-1)
        return (q1, self.q2(x).squeeze(-1)) if self.q2 is not None else (q1,)


class DeterministicActor(nn.Module):
    def __init__(self, obs_dim, act_dim, hidden):
        super().__init__()
        self.net = mlp(obs_dim, act_dim, hidden)

    def forward(self, obs):
        return torch.tanh(self.net(obs))


class GaussianActor(nn.Module):
    """A tanh-squashed Gaussian policy (SAC); log-probabilities include the squashing."""

    LOG_STD_MIN, LOG_STD_MAX = -20.0, 2.0

    def __init__(self, obs_dim, act_dim, hidden):
        super().__init__()
        self.net = mlp(obs_dim, 2 * act_dim, hidden)

    def forward(self, obs, deterministic=False, with_log_prob=True):
        mean, log_std = self.net(obs).chunk(2, dim=-1)
        if deterministic:
            return torch.tanh(mean), None
        log_std = log_std.clamp(self.LOG_STD_MIN, self.LOG_STD_MAX)
        std = log_std.exp()
        noise = torch.randn_like(mean)
        pre = mean + std * noise
        act = torch.tanh(pre)
        if not with_log_prob:
            return act, None
        log_prob = (-0.5 * noise.pow(2) - log_std - 0.5 * math.log(2 * math.pi)).sum(-1)
        # d tanh(u)/du = 1 - tanh(u)^2, written stably: 2 (log 2 - u - softplus(-2u)).
        log_prob -= (2 * (math.log(2) - pre - nn.functional.softplus(-2 * pre))).sum(-1)
        return act, log_prob


def soft_update(target, source, tau):
    with torch.no_grad():
        targets = list(target.parameters())
        torch._foreach_mul_(targets, 1 - tau)
        torch._foreach_add_(targets, list(source.parameters()), alpha=tau)


def adam(params, lr):
    # One multi-tensor kernel per step instead of a loop of small ones, the same arithmetic
    # (torch 1.13 leaves it off on the CPU). With frozen() below: 3-5 % less time per update here.
    return torch.optim.Adam(params, lr, foreach=True)


@contextlib.contextmanager
def frozen(module):
    """The actor's loss goes through the critic: without this, backward also computes critic weight
    gradients that the next critic step throws away."""
    module.requires_grad_(False)
    try:
        yield
    finally:
        module.requires_grad_(True)
