"""A small built-in continuous-control task, without ROS, for testing the agents:
a unicycle with the Pioneer's velocity limits drives to a goal on an empty plane."""
import math

import numpy as np

from drl_nav.rl.actions import to_velocity


class PointGoal:
    obs_dim, act_dim = 5, 2
    dt, max_steps, goal_radius = 0.1, 60, 0.3
    eval_episodes = 10

    def __init__(self, seed=0):
        self.rng = np.random.default_rng(seed)

    def reset(self, seed=None):
        if seed is not None:
            self.rng = np.random.default_rng(seed)
        self.x = self.y = 0.0
        self.yaw = self.rng.uniform(-math.pi, math.pi)
        d, bearing = self.rng.uniform(1.5, 3.0), self.rng.uniform(-math.pi, math.pi)
        self.gx, self.gy = d * math.cos(bearing), d * math.sin(bearing)
        self.prev = np.zeros(2, np.float32)
        self.steps = 0
        return self._obs()

    def reset_eval(self, index):
        # Fixed evaluation episodes, apart from any training seed.
        return self.reset(seed=10 ** 9 + index)

    def _dist(self):
        return math.hypot(self.gx - self.x, self.gy - self.y)

    def _obs(self):
        err = math.atan2(self.gy - self.y, self.gx - self.x) - self.yaw
        return np.array([self._dist() / 3.0, math.cos(err), math.sin(err), self.prev[0], self.prev[1]], np.float32)

    def step(self, action):
        v, w = to_velocity(action)
        before = self._dist()
        self.yaw += w * self.dt
        self.x += v * math.cos(self.yaw) * self.dt
        self.y += v * math.sin(self.yaw) * self.dt
        self.prev = np.asarray(action, np.float32)
        self.steps += 1
        after = self._dist()
        reached = after < self.goal_radius
        reward = 10.0 * (before - after) - 0.01 + (10.0 if reached else 0.0)
        truncated = not reached and self.steps >= self.max_steps
        return self._obs(), reward, reached, truncated, {"outcome": "goal" if reached else ("timeout" if truncated else "")}
