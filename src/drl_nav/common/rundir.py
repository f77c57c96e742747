"""A run directory: the one owner of its file names, of how each is read and written (atomically), and of the
fallbacks for runs written by older versions.

A trainer's run directory holds config.yaml (everything resolved), episodes.csv, updates.csv, evals.csv,
checkpoint.pt with the replay buffer it names, buffer_<steps>.npz (buffer.npz before; to resume), best.pt (the
best evaluation on the training world), curves.png, and evals/<steps>.pt, the agent at every evaluation. The
validator adds validation/<world>.csv (and its .partial.csv while it runs), validation.csv and selected.pt, the
pick; the grid adds eval_<world>.json, each test world's scored evaluation, and validate.log.
A published run keeps the small files of these."""
import glob
import hashlib
import json
import os
import re
import shutil

import yaml

from drl_nav.common import files
from drl_nav.common.episodes import episode_count

CONFIG, EPISODES, UPDATES, EVALS = "config.yaml", "episodes.csv", "updates.csv", "evals.csv"
CHECKPOINT, BUFFER, BEST, SELECTED, CURVES = "checkpoint.pt", "buffer.npz", "best.pt", "selected.pt", "curves.png"
VALIDATION, VALIDATE_LOG = "validation.csv", "validate.log"
# What publish copies of a finished run, besides its evaluated agent and its test worlds' evaluations.
PUBLISHED = (SELECTED, VALIDATION, CONFIG, EVALS, EPISODES, CURVES)


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()[:16]


def cut_short(totals, world):
    """Why an evaluation's totals on a world fall short of a whole one (all of the world's fixed episodes), in
    words; None where they do not."""
    whole = episode_count(world)
    if totals["episodes"] == whole:
        return None
    return "eval_%s.json holds %d of the %d episodes: an evaluation cut short" % (world, totals["episodes"], whole)


class RunDir:
    def __init__(self, path):
        self.path = os.fspath(path)

    @classmethod
    def of_policy(cls, policy):
        """The run a policy comes from: its directory, or the directory of a checkpoint in it."""
        return cls(policy if os.path.isdir(policy) else os.path.dirname(policy))

    @staticmethod
    def resolve_policy(policy):
        """The checkpoint a policy argument names: a run directory's policy(), or the path itself."""
        return RunDir(policy).policy() if os.path.isdir(policy) else policy

    def __fspath__(self):
        return self.path

    @property
    def name(self):
        return os.path.basename(self.path.rstrip("/"))

    def file(self, *parts):
        return os.path.join(self.path, *parts)

    def exists(self, *parts):
        return os.path.exists(self.file(*parts))

    def is_empty(self):
        return not (os.path.isdir(self.path) and os.listdir(self.path))

    # config.yaml -----------------------------------------------------------------------------------------------
    def config(self):
        """The run's resolved configuration; {} without one (a bare checkpoint's folder)."""
        if not self.exists(CONFIG):
            return {}
        with open(self.file(CONFIG)) as f:
            return yaml.safe_load(f) or {}

    def write_config(self, config):
        with files.atomic_open(self.file(CONFIG)) as f:
            yaml.safe_dump(config, f, sort_keys=False)

    def guidance(self):
        """The guidance the run was trained with; direct for a run from before guidance existed."""
        return self.config().get("guidance", "direct")

    def initial_action(self):
        """The state's previous action at a reset the run was trained with; zero for a run from before the
        choice existed, which is what those were trained with."""
        return (self.config().get("env") or {}).get("initial_action", "zero")

    def state_source(self):
        """Where the run's state took its sectors from (scan, cloud); scan for a run from before the choice."""
        return (self.config().get("env") or {}).get("state_source", "scan")

    # The agents ------------------------------------------------------------------------------------------------
    def policy(self):
        """The agent to evaluate: the one the validation worlds picked, else the training world's best, else the
        last; the path itself where none of them exists (to be refused by the loader with its name)."""
        for name in (SELECTED, BEST, CHECKPOINT):
            if self.exists(name):
                return self.file(name)
        return self.path

    def buffer_file(self, steps):
        """The replay buffer saved with the checkpoint of `steps`. Each checkpoint names its own buffer file, and
        the buffer is written first: a trainer killed between the two writes leaves the last checkpoint with
        the buffer it names, never a pair from two different steps."""
        return self.file("buffer_%07d.npz" % steps)

    def checkpoint_steps(self):
        """The step of the checkpoint, from the one buffer beside it (the trainer deletes the others once the
        checkpoint is written); None where that does not say it (two buffers after a kill mid-save, or none).
        The checkpoint itself holds the step, but reading it takes torch and the whole file."""
        buffers = self.old_buffers(keep=None)
        match = re.match(r"buffer_(\d+)\.npz$", os.path.basename(buffers[0])) if len(buffers) == 1 else None
        return int(match.group(1)) if match else None

    def old_buffers(self, keep):
        """The replay buffers in the directory other than `keep`, the one the checkpoint names."""
        names = os.listdir(self.path) if os.path.isdir(self.path) else ()
        return [self.file(n) for n in sorted(names) if (n == BUFFER or (n.startswith("buffer_") and n.endswith(".npz")))
                and ".tmp" not in n and self.file(n) != keep]

    def stale_files(self, keep):
        """What a trainer killed outright leaves behind: temporary files of interrupted writes, and buffers that
        no checkpoint names (keep: the one that does)."""
        temporaries = [os.path.join(folder, name) for folder in (self.path, self.file("evals"), self.file("validation"))
                       if os.path.isdir(folder) for name in sorted(os.listdir(folder)) if ".tmp" in name]
        return temporaries + self.old_buffers(keep)

    def eval_checkpoint(self, steps):
        """Where the trainer keeps the agent of the evaluation at `steps`."""
        return self.file("evals", "%07d.pt" % steps)

    def candidates(self, from_step):
        """(steps, path) of the agents kept at evaluations at or after from_step, oldest first."""
        out = []
        for path in glob.glob(self.file("evals", "*.pt")):
            try:
                steps = int(os.path.splitext(os.path.basename(path))[0])
            except ValueError:
                continue
            if steps >= from_step:
                out.append((steps, path))
        return sorted(out)

    def keeps_candidates(self):
        return os.path.isdir(self.file("evals"))

    def carried_files(self, steps):
        """The files a copy of this run needs to go on from where it stands, relative to the run directory: all of
        them but temporaries, the replay buffers once it has trained `steps` (nothing resumes it then), and the
        evaluations' agents once the validation worlds have picked one (selected.pt is its copy). What moves a
        grid between machines through git, where the rest would be hundreds of MB per grid."""
        dropped = set(self.old_buffers(keep=None)) if self.trained_steps() >= steps else set()
        picked = self.exists(SELECTED) and self.exists(VALIDATION)
        out = []
        for folder, _, names in os.walk(self.path):
            rel = os.path.relpath(folder, self.path)
            for name in names:
                path = os.path.normpath(os.path.join(rel, name))
                if ".tmp" in name or self.file(path) in dropped or (
                        picked and rel == "evals" and name.endswith(".pt")):
                    continue
                out.append(path)
        return sorted(out)

    # Training logs ---------------------------------------------------------------------------------------------
    def evals(self):
        """evals.csv, one row per evaluation. A run killed after the evaluation that followed a checkpoint redoes
        it on resume (the checkpoint came first): the same agent, the same scores, a second row; the last one
        stands."""
        rows = {}
        for r in files.read_csv(self.file(EVALS)):
            rows.pop(r["total_steps"], None)
            rows[r["total_steps"]] = r
        return list(rows.values())

    def episodes(self):
        return files.read_csv(self.file(EPISODES))

    def trained_steps(self):
        return max((int(r["total_steps"]) for r in self.evals()), default=0)

    def steps_so_far(self):
        """Steps the run has trained: between its evaluations, the episodes log tells how far it has got."""
        episodes, done = self.episodes(), self.trained_steps()
        return max(done, int(episodes[-1]["total_steps"])) if episodes else done

    # Validation ------------------------------------------------------------------------------------------------
    def validation_pick(self):
        """The row of validation.csv that validate.launch selected, or None."""
        return next((r for r in files.read_csv(self.file(VALIDATION)) if r.get("selected") == "1"), None)

    def validated_steps(self):
        return {int(r["total_steps"]) for r in files.read_csv(self.file(VALIDATION))}

    def world_validation(self, world, partial=False):
        """A world's validation rows: the finished ones, or with partial those of a run so far, which an
        interrupted validation leaves for the next to go on from."""
        return self.file("validation", world + (".partial.csv" if partial else ".csv"))

    def write_pick(self, rows, fields, best):
        """selected.pt (a copy of the pick's checkpoint) and validation.csv (one row per candidate)."""
        files.copy(best["path"], self.file(SELECTED))
        files.write_csv(self.file(VALIDATION), fields + ["selected"],
                        [dict({k: r[k] for k in fields}, selected=int(r is best)) for r in rows])

    def clear(self):
        """Empties the directory (a run that starts again in place)."""
        for name in os.listdir(self.path):
            path = self.file(name)
            if os.path.isdir(path) and not os.path.islink(path):
                shutil.rmtree(path)
            else:
                os.remove(path)

    def remove_world_validations(self):
        shutil.rmtree(self.file("validation"), ignore_errors=True)

    def remove_pick(self):
        for name in (VALIDATION, SELECTED):
            if self.exists(name):
                os.remove(self.file(name))

    # Test-world evaluations ------------------------------------------------------------------------------------
    def evaluation_path(self, world):
        return self.file("eval_%s.json" % world)

    def evaluated_worlds(self):
        """The worlds the run has an evaluation of (eval_<world>.json), in name order."""
        names = os.listdir(self.path) if os.path.isdir(self.path) else ()
        return sorted(n[len("eval_"):-len(".json")] for n in names
                      if n.startswith("eval_") and n.endswith(".json") and ".tmp" not in n)

    def evaluation_summary(self, world):
        """evaluate_bag's summary of the run's evaluation on a test world (eval_<world>.json), or None before it."""
        if not self.exists("eval_%s.json" % world):
            return None
        with open(self.evaluation_path(world)) as f:
            return json.load(f)

    def evaluation(self, world):
        """The totals of the run's evaluation on a test world, or None before it."""
        summary = self.evaluation_summary(world)
        return None if summary is None else summary["bags"][0]["totals"]

    def evaluation_shortfall(self, world):
        """Why the run's evaluation on a test world does not count, in words; None where it does."""
        totals = self.evaluation(world)
        return "not evaluated on %s" % world if totals is None else cut_short(totals, world)
