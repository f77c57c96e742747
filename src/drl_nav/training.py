"""The training loop, free of ROS: any environment with reset(seed) / step(action)
returning (obs, reward, terminated, truncated, info), plus reset_eval(i) and
eval_episodes for the fixed evaluation episodes.

A run directory holds the resolved config, episodes.csv, updates.csv,
evals.csv, checkpoint.pt (agent and optimisers), buffer.npz, curves.png,
best.pt (the best evaluation on the training world) and evals/<steps>.pt, the
agent at every evaluation, from which a validation world picks the policy
(drl_nav.validate_node).
Ctrl-C or a failing environment leaves a loadable checkpoint; resume=True
continues from it. Training episode k is reset with seed (seed, k). A stop
cuts the episode it falls in and the resumed run goes on with the next one,
so it is not the uninterrupted run step for step; a run trained again with
the same seed and no stop is.
"""
import csv
import math
import os
import sys
import time
from collections import deque

import numpy as np
import yaml

from drl_nav.agents import ALGORITHMS, ReplayBuffer
from drl_nav.grid import atomic_csv

DEFAULTS = {
    "steps": 110000,          # environment steps in total
    "start_steps": 2000,      # uniform random actions first, to fill the buffer
    "batch_size": 128,
    "updates_per_step": 1,
    "buffer_size": 300000,
    "hidden": [128, 128],
    "lr": 3.0e-4,
    "gamma": 0.99,
    "tau": 0.005,
    "eval_every": 10000,      # steps between deterministic evaluations (0: only at the end)
    "checkpoint_every": 5000,
    "log_every_updates": 100,
    "seed": 0,
}
TYPES = {"hidden": list}


# The goal in the state: as it is (the thesis's), or along the plan on the mapper's grid (NavEnv's guide).
GUIDANCE = ("direct", "path")


def run_config(policy):
    """The config.yaml of the run a policy (its directory or a checkpoint in it) comes from; {} without one
    (a bare checkpoint)."""
    path = os.path.join(policy if os.path.isdir(policy) else os.path.dirname(policy), "config.yaml")
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        return yaml.safe_load(f) or {}


def run_guidance(policy):
    """The guidance a run was trained with; direct for a run from before guidance existed."""
    return run_config(policy).get("guidance", "direct")


def run_initial_action(policy):
    """The state's previous action at a reset the run was trained with (NavEnv's initial_action); zero for a
    run from before the choice existed, which is what those were trained with."""
    return (run_config(policy).get("env") or {}).get("initial_action", "zero")


class ConfigError(ValueError):
    """A configuration value of the wrong type or range; the message names the field."""


def resolve_config(user, defaults=DEFAULTS, source="config"):
    cfg = dict(defaults)
    for key, value in (user or {}).items():
        if key not in defaults:
            raise ConfigError("%s: unknown field '%s' (known: %s)" % (source, key, ", ".join(sorted(defaults))))
        want = TYPES.get(key, type(defaults[key]))
        if want is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if not isinstance(value, want) or isinstance(value, bool) != (want is bool):
            raise ConfigError("%s: '%s' must be a %s, got %r" % (source, key, want.__name__, value))
        cfg[key] = value
    for key in ("steps", "batch_size", "updates_per_step", "buffer_size", "log_every_updates"):
        if cfg[key] < 1:
            raise ConfigError("%s: '%s' must be >= 1, got %r" % (source, key, cfg[key]))
    for key in ("start_steps", "eval_every", "checkpoint_every", "seed"):
        if cfg[key] < 0:
            raise ConfigError("%s: '%s' must be >= 0, got %r" % (source, key, cfg[key]))
    if not (0 < cfg["gamma"] < 1) or not (0 < cfg["tau"] <= 1) or not (cfg["lr"] > 0):
        raise ConfigError("%s: need 0 < gamma < 1, 0 < tau <= 1, lr > 0" % source)
    if not cfg["hidden"] or not all(isinstance(h, int) and h > 0 for h in cfg["hidden"]):
        raise ConfigError("%s: 'hidden' must be a list of positive layer widths" % source)
    return cfg


def make_agent(algorithm, obs_dim, act_dim, cfg, agent_options=None):
    if algorithm not in ALGORITHMS:
        raise ConfigError("unknown algorithm '%s' (choose from %s)" % (algorithm, ", ".join(sorted(ALGORITHMS))))
    return ALGORITHMS[algorithm](obs_dim, act_dim, hidden=cfg["hidden"], gamma=cfg["gamma"], tau=cfg["tau"],
                                 lr=cfg["lr"], seed=cfg["seed"], **(agent_options or {}))


def episode_seed(seed, episode):
    return (int(seed) * 1000003 + int(episode)) % (2 ** 63)


def eval_checkpoint(run_dir, steps):
    """Where the trainer keeps the agent of the evaluation at `steps`."""
    return os.path.join(run_dir, "evals", "%07d.pt" % steps)


def evaluate(env, agent, episodes=None):
    """The deterministic policy on the environment's fixed evaluation episodes."""
    n = env.eval_episodes if episodes is None else episodes
    results = []
    for i in range(n):
        obs, done, ret, steps, info = env.reset_eval(i), False, 0.0, 0, {}
        while not done:
            obs, r, terminated, truncated, info = env.step(agent.act(obs, deterministic=True))
            ret += r
            steps += 1
            done = terminated or truncated
        results.append({"index": i, "return": ret, "steps": steps, "outcome": info.get("outcome", "")})
    return {"eval/success_rate": float(np.mean([r["outcome"] == "goal" for r in results])),
            "eval/collision_rate": float(np.mean([r["outcome"] == "collision" for r in results])),
            "eval/mean_return": float(np.mean([r["return"] for r in results])),
            "eval/mean_steps": float(np.mean([r["steps"] for r in results])), "episodes": results}


class CsvLog:
    def __init__(self, path, fields):
        self.path, self.fields = path, list(fields)
        new = not os.path.exists(path)
        self.file = open(path, "a", newline="")
        self.writer = csv.DictWriter(self.file, fieldnames=self.fields, extrasaction="ignore")
        if new:
            self.writer.writeheader()

    def write(self, row):
        self.writer.writerow(row)
        self.file.flush()

    def close(self):
        self.file.close()


class Progress:
    """One status line on stderr: steps, speed, ETA, recent success."""

    def __init__(self, total, start, stream=sys.stderr):
        self.total, self.start_step, self.t0, self.stream, self.last = total, start, time.time(), stream, 0.0

    def show(self, step, success, force=False):
        now = time.time()
        if not force and now - self.last < 1.0:
            return
        self.last = now
        rate = (step - self.start_step) / max(now - self.t0, 1e-9)
        eta = (self.total - step) / rate if rate > 0 else float("inf")
        frac = step / self.total
        bar = "#" * int(30 * frac) + "-" * (30 - int(30 * frac))
        eta_s = "%d:%02d" % divmod(int(eta), 60) if math.isfinite(eta) else "?"
        self.stream.write("\r[%s] %d/%d steps  %.0f steps/s  ETA %s  success(50) %.0f%%  " %
                          (bar, step, self.total, rate, eta_s, 100 * success))
        self.stream.flush()


class Trainer:
    def __init__(self, env, agent, cfg, run_dir, resume=False, term_names=(), resolved=None):
        self.env, self.agent, self.cfg, self.run_dir = env, agent, cfg, run_dir
        self.term_names = list(term_names)
        self.buffer = ReplayBuffer(agent.obs_dim, agent.act_dim, cfg["buffer_size"])
        self.rng = np.random.default_rng(cfg["seed"] + 17)
        self.total_steps, self.episode, self.best_eval = 0, 0, -1.0
        # Training wall time summed over resumed sessions: evals.csv's wall_s is the run's, not the process's.
        self.wall_before, self.wall_start = 0.0, time.time()
        self.last_eval, self.last_eval_step = None, -1
        self.resumed_eval_step = None  # the last evaluation before a resume, if any
        self.recent = deque(maxlen=50)
        self.ckpt = os.path.join(run_dir, "checkpoint.pt")
        self.buffer_path = os.path.join(run_dir, "buffer.npz")
        if resume:
            extra = agent.load(self.ckpt)
            self.total_steps, self.episode = extra["total_steps"], extra["episode"]
            self.best_eval = extra.get("best_eval", -1.0)
            self.wall_before = float(extra.get("wall_s", 0.0))
            self.resumed_eval_step = extra.get("last_eval_step", -1)
            self.recent.extend(extra.get("recent", []))
            self.rng.bit_generator.state = extra["trainer_rng"]
            if os.path.exists(self.buffer_path):
                self.buffer.load(self.buffer_path)
            self._record_budget(cfg["steps"])
            self._drop_rows_past_checkpoint(extra.get("last_eval_step", self.total_steps))
        else:
            if os.path.isdir(run_dir) and os.listdir(run_dir):
                raise ConfigError("run directory %s exists and is not empty: pass resume, or another run_dir" % run_dir)
            os.makedirs(run_dir, exist_ok=True)
            self._write_config(resolved or cfg)
        os.makedirs(os.path.dirname(eval_checkpoint(run_dir, 0)), exist_ok=True)
        self.episodes_log = CsvLog(os.path.join(run_dir, "episodes.csv"),
                                   ["episode", "total_steps", "return", "steps", "outcome", "success", "collision",
                                    "timeout", "wall_s"] + ["reward/" + t for t in self.term_names])
        self.updates_log = CsvLog(os.path.join(run_dir, "updates.csv"),
                                  ["update", "total_steps", "train/critic_loss", "train/actor_loss", "train/alpha",
                                   "train/q_mean", "train/entropy", "time/sps", "time/updates_per_s"])
        self.evals_log = CsvLog(os.path.join(run_dir, "evals.csv"),
                                ["total_steps", "wall_s", "eval/success_rate", "eval/collision_rate",
                                 "eval/mean_return", "eval/mean_steps"])

    def _drop_rows_past_checkpoint(self, last_eval_step):
        """A trainer killed outright (a session's end) has logged past its last checkpoint, and the resume trains
        those steps again: their rows go, so that each log reads as the one run the agent went through."""
        keep = {"episodes.csv": lambda r: int(r["episode"]) < self.episode,
                "updates.csv": lambda r: int(r["total_steps"]) <= self.total_steps,
                "evals.csv": lambda r: int(r["total_steps"]) <= last_eval_step}
        for name, kept in keep.items():
            path = os.path.join(self.run_dir, name)
            if not os.path.exists(path):
                continue
            with open(path, newline="") as f:
                reader = csv.DictReader(f)
                rows = list(reader)
            if not all(kept(r) for r in rows):
                atomic_csv(path, reader.fieldnames, [r for r in rows if kept(r)])

    def _record_budget(self, steps):
        """A run resumed with a larger budget says so in its config.yaml, which reports and the grid read."""
        path = os.path.join(self.run_dir, "config.yaml")
        if not os.path.exists(path):
            return
        with open(path) as f:
            stored = yaml.safe_load(f) or {}
        if stored.get("steps") != steps:
            self._write_config(dict(stored, steps=steps))

    def _write_config(self, config):
        path = os.path.join(self.run_dir, "config.yaml")
        with open(path + ".tmp", "w") as f:
            yaml.safe_dump(config, f, sort_keys=False)
        os.replace(path + ".tmp", path)

    def save(self):
        extra = {"total_steps": self.total_steps, "episode": self.episode, "best_eval": self.best_eval,
                 "recent": list(self.recent), "trainer_rng": self.rng.bit_generator.state,
                 "wall_s": self.wall_s(), "last_eval_step": self.last_eval_step}
        self.agent.save(self.ckpt, extra)
        self.buffer.save(self.buffer_path)

    def wall_s(self):
        return self.wall_before + time.time() - self.wall_start

    def _evaluate(self):
        result = evaluate(self.env, self.agent)
        self.last_eval, self.last_eval_step = result, self.total_steps
        row = dict(result, total_steps=self.total_steps, wall_s=round(self.wall_s(), 1))
        self.evals_log.write(row)
        extra = {"total_steps": self.total_steps, "wall_s": row["wall_s"],
                 "eval": {k: v for k, v in result.items() if k != "episodes"}}
        self.agent.save(eval_checkpoint(self.run_dir, self.total_steps), extra)
        if result["eval/success_rate"] >= self.best_eval:
            self.best_eval = result["eval/success_rate"]
            self.agent.save(os.path.join(self.run_dir, "best.pt"), extra)
        return result

    def run(self, progress=True):
        cfg, env, agent = self.cfg, self.env, self.agent
        bar = Progress(cfg["steps"], self.total_steps) if progress else None
        wall0, sums, n_sums = time.time(), {}, 0
        self.wall_start = wall0
        steps0 = self.total_steps
        t_updates, n_updates = time.time(), 0
        try:
            # Interrupted during an evaluation: the checkpoint holds its step, not its result.
            if (self.resumed_eval_step is not None and cfg["eval_every"] and 0 < self.total_steps < cfg["steps"]
                    and self.total_steps % cfg["eval_every"] == 0 and self.resumed_eval_step != self.total_steps):
                self._evaluate()
            while self.total_steps < cfg["steps"]:
                obs = env.reset(seed=episode_seed(cfg["seed"], self.episode))
                ret, steps, done, info, terms = 0.0, 0, False, {}, {t: 0.0 for t in self.term_names}
                t_episode = time.time()
                while not done and self.total_steps < cfg["steps"]:
                    if self.total_steps < cfg["start_steps"]:
                        action = self.rng.uniform(-1.0, 1.0, agent.act_dim).astype(np.float32)
                    else:
                        action = agent.act(obs)
                    next_obs, reward, terminated, truncated, info = env.step(action)
                    # A time limit is not a terminal state: only goal and collision stop the bootstrap.
                    self.buffer.add(obs, action, reward, next_obs, float(terminated))
                    obs, ret, steps = next_obs, ret + reward, steps + 1
                    for t, v in info.get("terms", {}).items():
                        terms[t] = terms.get(t, 0.0) + v
                    self.total_steps += 1
                    done = terminated or truncated
                    if self.total_steps >= cfg["start_steps"] and len(self.buffer) >= cfg["batch_size"]:
                        for _ in range(cfg["updates_per_step"]):
                            out = agent.update(self.buffer.sample(cfg["batch_size"], self.rng))
                            n_updates += 1
                            for k, v in out.items():
                                sums[k] = sums.get(k, 0.0) + v
                            n_sums += 1
                            if n_sums >= cfg["log_every_updates"]:
                                now = time.time()
                                row = {"train/" + k: v / n_sums for k, v in sums.items()}
                                row.update(update=agent.updates, total_steps=self.total_steps,
                                           **{"time/sps": round((self.total_steps - steps0) / max(now - wall0, 1e-9), 1),
                                              "time/updates_per_s": round(n_updates / max(now - t_updates, 1e-9), 1)})
                                self.updates_log.write(row)
                                sums, n_sums, t_updates, n_updates = {}, 0, now, 0
                    if cfg["checkpoint_every"] and self.total_steps % cfg["checkpoint_every"] == 0:
                        self.save()
                    if cfg["eval_every"] and self.total_steps % cfg["eval_every"] == 0:
                        self._evaluate()
                        break  # the evaluation used the environment: start a fresh training episode
                    if bar:
                        bar.show(self.total_steps, np.mean(self.recent) if self.recent else 0.0)
                # An episode ended by an evaluation, or by the step budget, is "cut": neither goal nor timeout.
                outcome = info.get("outcome", "") or "cut"
                self.recent.append(outcome == "goal")
                self.episodes_log.write(dict(
                    {"reward/" + t: round(v, 4) for t, v in terms.items()}, episode=self.episode,
                    total_steps=self.total_steps, steps=steps, outcome=outcome, success=int(outcome == "goal"),
                    collision=int(outcome == "collision"), timeout=int(outcome == "timeout"),
                    wall_s=round(time.time() - t_episode, 2), **{"return": round(ret, 4)}))
                self.episode += 1
            # The last periodic evaluation may have fallen on the final step already.
            final = self.last_eval if self.last_eval_step == self.total_steps else self._evaluate()
            self.save()
            if bar:
                bar.show(self.total_steps, np.mean(self.recent) if self.recent else 0.0, force=True)
                sys.stderr.write("\n")
            return final
        except BaseException:
            # Ctrl-C, or the simulator gone: keep what was learned, loadable and resumable.
            self.save()
            raise
        finally:
            for log in (self.episodes_log, self.updates_log, self.evals_log):
                log.close()
            write_curves(self.run_dir)


def write_curves(run_dir):
    """Learning curves as PNG: episode return and success, evaluation success, critic loss."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def read(name):
        path = os.path.join(run_dir, name)
        if not os.path.exists(path):
            return []
        with open(path) as f:
            return list(csv.DictReader(f))

    episodes, evals, updates = read("episodes.csv"), read("evals.csv"), read("updates.csv")
    if not episodes:
        return
    fig, ax = plt.subplots(2, 2, figsize=(11, 7))
    steps = [int(r["total_steps"]) for r in episodes]
    returns = np.array([float(r["return"]) for r in episodes])
    success = np.array([float(r["success"]) for r in episodes])
    k = max(1, min(50, len(episodes) // 5))
    smooth = lambda x: np.convolve(x, np.ones(k) / k, mode="valid")
    ax[0, 0].plot(steps, returns, ".", ms=2, alpha=0.3)
    ax[0, 0].plot(steps[k - 1:], smooth(returns))
    ax[0, 0].set(title="episode return", xlabel="env steps")
    ax[0, 1].plot(steps[k - 1:], smooth(success))
    ax[0, 1].set(title="training success (moving mean of %d)" % k, xlabel="env steps", ylim=(0, 1))
    if evals:
        ax[1, 0].plot([int(r["total_steps"]) for r in evals], [float(r["eval/success_rate"]) for r in evals], "o-")
    ax[1, 0].set(title="evaluation success (deterministic, fixed episodes)", xlabel="env steps", ylim=(0, 1.05))
    if updates:
        ax[1, 1].semilogy([int(r["total_steps"]) for r in updates],
                          [max(float(r["train/critic_loss"]), 1e-8) for r in updates])
    ax[1, 1].set(title="critic loss", xlabel="env steps")
    fig.tight_layout()
    tmp = os.path.join(run_dir, "curves.tmp.png")
    fig.savefig(tmp, dpi=80)
    plt.close(fig)
    os.replace(tmp, os.path.join(run_dir, "curves.png"))

