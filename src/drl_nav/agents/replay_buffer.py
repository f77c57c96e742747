"""A uniform replay buffer in numpy arrays, saved and restored with the run."""

import numpy as np
import torch

from drl_nav.common.files import atomic_path


class BufferMismatch(ValueError):
    """A saved buffer of another size or observation than this one."""


class ReplayBuffer:
    def __init__(self, obs_dim, act_dim, capacity):
        self.capacity = int(capacity)
        self.obs = np.zeros((self.capacity, obs_dim), np.float32)
        self.act = np.zeros((self.capacity, act_dim), np.float32)
        self.rew = np.zeros(self.capacity, np.float32)
        self.next_obs = np.zeros((self.capacity, obs_dim), np.float32)
        # 1 only for true terminal states (goal, collision); a time-limit truncation bootstraps.
        self.terminal = np.zeros(self.capacity, np.float32)
        # 1 for the first transition of an episode: where the sequences of an agent with memory must not reach back.
        self.starts = np.zeros(self.capacity, np.float32)
        self.size = 0
        self.pos = 0

    def add(self, obs, act, rew, next_obs, terminal, first=False):
        i = self.pos
        self.obs[i], self.act[i], self.rew[i], self.next_obs[i], self.terminal[i] = obs, act, rew, next_obs, terminal
        self.starts[i] = float(first)
        self.pos = (self.pos + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)

    def sample_sequences(self, batch, length, rng):
        """`batch` windows of `length` consecutive transitions, as [batch, length, ...] tensors with their `starts`;
        a window never spans the seam between the newest and the oldest transition. A window may cross from one
        episode into the next: its `starts` say where, for the agent to mask."""
        if self.size < length:
            raise ValueError("%d transitions in the buffer, fewer than one sequence of %d" % (self.size, length))
        if self.size < self.capacity:
            first = rng.integers(0, self.size - length + 1, size=batch)
        else:
            first = (self.pos + rng.integers(0, self.capacity - length + 1, size=batch)) % self.capacity
        idx = (first[:, None] + np.arange(length)[None, :]) % self.capacity
        return {k: torch.from_numpy(getattr(self, k)[idx])
                for k in ("obs", "act", "rew", "next_obs", "terminal", "starts")}

    def sample(self, batch, rng):
        idx = rng.integers(0, self.size, size=batch)
        return {k: torch.from_numpy(getattr(self, k)[idx])
                for k in ("obs", "act", "rew", "next_obs", "terminal")}

    def __len__(self):
        return self.size

    def save(self, path):
        n = self.size
        with atomic_path(path, suffix=".npz") as tmp:  # np.savez adds .npz to a name without it
            np.savez(tmp, obs=self.obs[:n], act=self.act[:n], rew=self.rew[:n], next_obs=self.next_obs[:n],
                     terminal=self.terminal[:n], starts=self.starts[:n], pos=np.array(self.pos),
                     capacity=np.array(self.capacity))

    def load(self, path):
        try:
            with np.load(path) as d:
                if int(d["capacity"]) != self.capacity or d["obs"].shape[1] != self.obs.shape[1]:
                    raise BufferMismatch("%s: a buffer of capacity %d and %d-dim observations, not %d and %d" % (
                        path, int(d["capacity"]), d["obs"].shape[1], self.capacity, self.obs.shape[1]))
                n = len(d["rew"])
                for k in ("obs", "act", "rew", "next_obs", "terminal"):
                    getattr(self, k)[:n] = d[k]
                # A buffer saved before episodes were marked: no starts (a memoryless agent never reads them).
                self.starts[:n] = d["starts"] if "starts" in d.files else 0.0
                self.size, self.pos = n, int(d["pos"])
        except BufferMismatch:
            raise
        except Exception as e:  # numpy raises several kinds for a truncated or foreign file
            raise ValueError("%s: not a readable replay buffer (%s: %s)" % (path, type(e).__name__, e)) from e
