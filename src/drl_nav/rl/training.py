"""The training loop, free of ROS: any environment with reset(seed) / step(action) returning (obs, reward,
terminated, truncated, info), plus reset_eval(i) and eval_episodes for the fixed evaluation episodes, trains an
agent into a run directory (drl_nav.common.rundir says what it holds).

Ctrl-C or a failing environment leaves a loadable checkpoint; resume=True continues from it. Training episode k
is reset with seed (seed, k). A stop cuts the episode it falls in and the resumed run goes on with the next one,
so it is not the uninterrupted run step for step; a run trained again with the same seed and no stop is.
"""
import os
import sys
import time
from collections import deque

import numpy as np

from drl_nav.agents import ALGORITHMS, MEMORY_AGENTS, ReplayBuffer
from drl_nav.common import rundir as rd
from drl_nav.common.config import as_dict
from drl_nav.common.signals import sigint_held
from drl_nav.rl.config import ConfigError
from drl_nav.rl.evaluation import evaluate
from drl_nav.rl.logs import EPISODE_FIELDS, EVAL_FIELDS, UPDATE_FIELDS, CsvLog, Progress, drop_rows, write_curves


def make_agent(algorithm, obs_dim, act_dim, cfg, agent_options=None):
    if algorithm not in ALGORITHMS:
        raise ConfigError("unknown algorithm '%s' (choose from %s)" % (algorithm, ", ".join(sorted(ALGORITHMS))))
    cls, options, memory = ALGORITHMS[algorithm], dict(agent_options or {}), cfg.memory
    if memory.kind != "none":
        cls = MEMORY_AGENTS[(memory.kind, algorithm)]
        options.update(dict(memory=memory.units, length=memory.length, burn_in=memory.burn_in)
                       if memory.kind == "gru" else dict(frames=memory.frames))
    return cls(obs_dim, act_dim, hidden=cfg.hidden, gamma=cfg.gamma, tau=cfg.tau, lr=cfg.lr, seed=cfg.seed, **options)


def episode_seed(seed, episode):
    return (int(seed) * 1000003 + int(episode)) % (2 ** 63)


class Trainer:
    def __init__(self, env, agent, cfg, run_dir, resume=False, term_names=(), resolved=None):
        self.env, self.agent, self.cfg, self.run_dir = env, agent, cfg, run_dir
        self.term_names = list(term_names)
        self.buffer = ReplayBuffer(agent.obs_dim, agent.act_dim, cfg.buffer_size)
        self.rng = np.random.default_rng(cfg.seed + 17)
        self.total_steps, self.episode, self.best_eval = 0, 0, -1.0
        # Training wall time summed over resumed sessions: evals.csv's wall_s is the run's, not the process's.
        self.wall_before, self.wall_start = 0.0, time.time()
        self.last_eval, self.last_eval_step = None, -1
        self.resumed_eval_step = None  # the last evaluation before a resume, if any
        self.recent = deque(maxlen=50)
        self.rundir = rd.RunDir(run_dir)
        self.ckpt = self.rundir.file(rd.CHECKPOINT)
        if resume:
            extra = agent.load(self.ckpt)
            self.total_steps, self.episode = extra["total_steps"], extra["episode"]
            self.best_eval = extra.get("best_eval", -1.0)
            self.wall_before = float(extra.get("wall_s", 0.0))
            self.resumed_eval_step = extra.get("last_eval_step", -1)
            self.recent.extend(extra.get("recent", []))
            self.rng.bit_generator.state = extra["trainer_rng"]
            self._load_buffer(extra)
            self._record_budget(cfg.steps)
            self._drop_rows_past_checkpoint(extra.get("last_eval_step", self.total_steps))
        else:
            if not self.rundir.is_empty():
                raise ConfigError("run directory %s exists and is not empty: pass resume:=%s to go on with it (one "
                                  "stopped before its first checkpoint starts again from step 0), or another run_dir"
                                  % (run_dir, run_dir))
            os.makedirs(run_dir, exist_ok=True)
            self.rundir.write_config(resolved or as_dict(cfg))
        os.makedirs(os.path.dirname(self.rundir.eval_checkpoint(0)), exist_ok=True)
        self.episodes_log = CsvLog(self.rundir.file(rd.EPISODES),
                                   EPISODE_FIELDS + ["reward/" + t for t in self.term_names])
        self.updates_log = CsvLog(self.rundir.file(rd.UPDATES), UPDATE_FIELDS)
        self.evals_log = CsvLog(self.rundir.file(rd.EVALS), EVAL_FIELDS)

    def _drop_rows_past_checkpoint(self, last_eval_step):
        """A trainer killed outright (a session's end) has logged past its last checkpoint, and the resume trains
        those steps again: their rows go, so that each log reads as the one run the agent went through."""
        drop_rows(self.rundir.file(rd.EPISODES), lambda r: int(r["episode"]) < self.episode)
        drop_rows(self.rundir.file(rd.UPDATES), lambda r: int(r["total_steps"]) <= self.total_steps)
        drop_rows(self.rundir.file(rd.EVALS), lambda r: int(r["total_steps"]) <= last_eval_step)

    def _record_budget(self, steps):
        """A run resumed with a larger budget says so in its config.yaml, which reports and the grid read."""
        stored = self.rundir.config()
        if stored and stored.get("steps") != steps:
            self.rundir.write_config(dict(stored, steps=steps))

    def _load_buffer(self, extra):
        """The buffer the checkpoint names (buffer.npz for a checkpoint from before they were named); then what a
        kill left behind goes: temporaries, and the buffer of a checkpoint that was never written."""
        path = self.rundir.file(extra.get("buffer", rd.BUFFER))
        if os.path.exists(path):
            self.buffer.load(path)
        elif "buffer" in extra:
            raise ConfigError("%s names its replay buffer %s, which is missing: the run cannot resume as it was"
                              % (self.ckpt, path))
        for stale in self.rundir.stale_files(keep=path):
            sys.stderr.write("resume: removing %s, left by a trainer stopped mid-write\n" % stale)
            os.remove(stale)

    def save(self):
        # The buffer first, under a name of its own: the checkpoint's atomic rename is what switches the pair.
        buffer_path = self.rundir.buffer_file(self.total_steps)
        self.buffer.save(buffer_path)
        extra = {"total_steps": self.total_steps, "episode": self.episode, "best_eval": self.best_eval,
                 "recent": list(self.recent), "trainer_rng": self.rng.bit_generator.state,
                 "wall_s": self.wall_s(), "last_eval_step": self.last_eval_step,
                 "buffer": os.path.basename(buffer_path)}
        self.agent.save(self.ckpt, extra)
        for old in self.rundir.old_buffers(keep=buffer_path):
            os.remove(old)

    def wall_s(self):
        return self.wall_before + time.time() - self.wall_start

    def _evaluate(self):
        result = evaluate(self.env, self.agent)
        self.last_eval, self.last_eval_step = result, self.total_steps
        row = dict(result, total_steps=self.total_steps, wall_s=round(self.wall_s(), 1))
        self.evals_log.write(row)
        extra = {"total_steps": self.total_steps, "wall_s": row["wall_s"],
                 "eval": {k: v for k, v in result.items() if k != "episodes"}}
        self.agent.save(self.rundir.eval_checkpoint(self.total_steps), extra)
        if result["eval/success_rate"] >= self.best_eval:
            self.best_eval = result["eval/success_rate"]
            self.agent.save(self.rundir.file(rd.BEST), extra)
        return result

    def run(self, progress=True):
        cfg, env, agent = self.cfg, self.env, self.agent
        bar = Progress(cfg.steps, self.total_steps) if progress else None
        wall0, sums, n_sums = time.time(), {}, 0
        self.wall_start = wall0
        steps0 = self.total_steps
        t_updates, n_updates = time.time(), 0
        try:
            # Interrupted during an evaluation: the checkpoint holds its step, not its result.
            if (self.resumed_eval_step is not None and cfg.eval_every and 0 < self.total_steps < cfg.steps
                    and self.total_steps % cfg.eval_every == 0 and self.resumed_eval_step != self.total_steps):
                self._evaluate()
            while self.total_steps < cfg.steps:
                obs = env.reset(seed=episode_seed(cfg.seed, self.episode))
                agent.reset()
                ret, steps, done, info, terms = 0.0, 0, False, {}, {t: 0.0 for t in self.term_names}
                t_episode = time.time()
                while not done and self.total_steps < cfg.steps:
                    if self.total_steps < cfg.start_steps:
                        action = self.rng.uniform(-1.0, 1.0, agent.act_dim).astype(np.float32)
                    else:
                        action = agent.act(obs)
                    next_obs, reward, terminated, truncated, info = env.step(action)
                    # A time limit is not a terminal state: only goal and collision stop the bootstrap.
                    self.buffer.add(obs, action, reward, next_obs, float(terminated), first=steps == 0)
                    obs, ret, steps = next_obs, ret + reward, steps + 1
                    for t, v in info.get("terms", {}).items():
                        terms[t] = terms.get(t, 0.0) + v
                    self.total_steps += 1
                    done = terminated or truncated
                    if (self.total_steps >= cfg.start_steps and len(self.buffer) >= cfg.batch_size
                            and self.total_steps % cfg.update_every == 0):
                        for _ in range(cfg.updates_per_step):
                            out = agent.update(agent.sample(self.buffer, cfg.batch_size, self.rng))
                            n_updates += 1
                            for k, v in out.items():
                                sums[k] = sums.get(k, 0.0) + v
                            n_sums += 1
                            if n_sums >= cfg.log_every_updates:
                                now = time.time()
                                row = {"train/" + k: v / n_sums for k, v in sums.items()}
                                row.update(update=agent.updates, total_steps=self.total_steps,
                                           **{"time/sps": round((self.total_steps - steps0) / max(now - wall0, 1e-9), 1),
                                              "time/updates_per_s": round(n_updates / max(now - t_updates, 1e-9), 1)})
                                self.updates_log.write(row)
                                sums, n_sums, t_updates, n_updates = {}, 0, now, 0
                    if cfg.checkpoint_every and self.total_steps % cfg.checkpoint_every == 0:
                        self.save()
                    if cfg.eval_every and self.total_steps % cfg.eval_every == 0:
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
            with sigint_held():
                self.save()
            raise
        finally:
            with sigint_held():
                for log in (self.episodes_log, self.updates_log, self.evals_log):
                    log.close()
                write_curves(self.run_dir)


