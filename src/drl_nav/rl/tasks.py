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


class CueTask:
    """A task that needs memory, without ROS: PointGoal's question reduced to its core, a goal shown only at the
    first step. The first observation holds a cue, left (-1) or right (+1); the next ones hold none. At each of the
    steps after it the reward is cue x the action's first component, and the episode is a success ("goal") when
    every one of them took the cue's side. A memoryless policy sees the same observation whatever the cue was and
    wins half the episodes at best; one that remembers the cue wins them all. The episode's fixed length is part
    of the task, so its last step is terminal."""
    obs_dim, act_dim = 3, 2
    length = 6
    eval_episodes = 20

    def __init__(self, seed=0):
        self.rng = np.random.default_rng(seed)

    def reset(self, seed=None):
        if seed is not None:
            self.rng = np.random.default_rng(seed)
        self.cue, self.t, self.right = float(self.rng.choice([-1.0, 1.0])), 0, 0
        return self._obs()

    def reset_eval(self, index):
        self.cue, self.t, self.right = (-1.0, 1.0)[index % 2], 0, 0
        return self._obs()

    def _obs(self):
        first = self.t == 0
        return np.array([self.cue if first else 0.0, float(first), self.t / self.length], np.float32)

    def step(self, action):
        a = float(np.clip(action[0], -1.0, 1.0))
        self.t += 1
        self.right += a * self.cue > 0
        done = self.t >= self.length
        outcome = ("goal" if self.right == self.length else "miss") if done else ""
        return self._obs(), a * self.cue, done, False, {"outcome": outcome}
