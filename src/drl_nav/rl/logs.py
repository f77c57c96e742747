"""What a training run shows a researcher: per-row CSV logs with namespaced columns, a progress line with ETA,
and the learning curves as PNG."""
import csv
import math
import os
import sys
import time

import numpy as np

from drl_nav.common import files
from drl_nav.common import rundir as rd
from drl_nav.common.plotting import pyplot

EPISODE_FIELDS = ["episode", "total_steps", "return", "steps", "outcome", "success", "collision", "timeout", "wall_s"]
UPDATE_FIELDS = ["update", "total_steps", "train/critic_loss", "train/actor_loss", "train/alpha", "train/q_mean",
                 "train/entropy", "time/sps", "time/updates_per_s"]
EVAL_FIELDS = ["total_steps", "wall_s", "eval/success_rate", "eval/collision_rate", "eval/mean_return",
               "eval/mean_steps"]


class CsvLog:
    """Rows appended and flushed one at a time: a run killed outright keeps every row written before."""

    def __init__(self, path, fields):
        self.path, self.fields = path, list(fields)
        # Empty: created by a run killed before its header reached the disk, or copied so from its node.
        new = not os.path.exists(path) or os.path.getsize(path) == 0
        self.file = open(path, "a", newline="")
        self.writer = csv.DictWriter(self.file, fieldnames=self.fields, extrasaction="ignore")
        if new:
            self.writer.writeheader()
            self.file.flush()

    def write(self, row):
        self.writer.writerow(row)
        self.file.flush()

    def close(self):
        self.file.close()


def drop_rows(path, kept):
    """Rewrites a log without the rows `kept` refuses (atomically); leaves it alone where it keeps them all. A row
    short of fields (a kill in the middle of its write) goes too."""
    if not os.path.exists(path):
        return
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        rows = list(reader)
    keep = [None not in r.values() and None not in r and kept(r) for r in rows]
    if not all(keep):
        files.write_csv(path, reader.fieldnames, [r for r, k in zip(rows, keep) if k])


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


def write_curves(run_dir):
    """Learning curves as PNG: episode return and success, evaluation success, critic loss."""
    plt = pyplot()

    run = rd.RunDir(run_dir)
    episodes, evals, updates = run.episodes(), files.read_csv(run.file(rd.EVALS)), files.read_csv(run.file(rd.UPDATES))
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
    with files.atomic_path(run.file(rd.CURVES), suffix=".png") as tmp:
        fig.savefig(tmp, dpi=80)
    plt.close(fig)
