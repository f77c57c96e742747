"""`experiments carry`: stage in git what a fresh clone of the repository needs to go on with a grid where this
machine left it, and unstage what it no longer needs. A grid outlasts the machine that trains it when the machine
is lent for a few hours at a time and only the repository is kept: the next one clones it and runs the same
`experiments all`, which resumes every run from the checkpoint carried here.

What is carried is RunDir.carried_files (a run's checkpoints, records and, while it trains, its replay buffer),
and the runs' logs beside their directories; the runs folder stays ignored by git, so that nothing else in it is
committed by accident. Nothing is committed here: the user commits what is staged."""
import os
import subprocess

from drl_nav.common.rundir import RunDir
from drl_nav.experiments.sync import LOGS

CHUNK = 200  # paths per git call, well inside any command line's limit


def carried(runs, steps):
    """Paths under runs, relative to it, that a clone needs to resume: each run directory's carried files and the
    logs beside them."""
    out = []
    for name in sorted(os.listdir(runs)):
        path = os.path.join(runs, name)
        if os.path.isdir(path):
            out += [os.path.join(name, f) for f in RunDir(path).carried_files(steps)]
        elif name.endswith(LOGS):
            out.append(name)
    return out


def _git(repo, *args):
    p = subprocess.run(["git", "-C", repo] + list(args), capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError("git %s: %s" % (" ".join(args[:2]), p.stderr.strip() or "exit %d" % p.returncode))
    return p.stdout


def carry(runs, steps):
    """Stages the carried files of the grid in `runs` (inside a git work tree), and unstages the tracked files
    under it that are no longer carried (a buffer replaced by the next checkpoint, the evaluations' agents of a
    run now picked). Returns (staged paths, unstaged paths, bytes staged), paths relative to the repository."""
    runs = os.path.abspath(runs)
    if not os.path.isdir(runs):
        raise RuntimeError("%s: no such runs folder" % runs)
    try:
        repo = _git(runs, "rev-parse", "--show-toplevel").strip()
    except RuntimeError as e:
        raise RuntimeError("%s is not inside a git work tree (%s)" % (runs, e)) from None
    rel = os.path.relpath(runs, repo)
    wanted = [os.path.join(rel, p) for p in carried(runs, steps)]
    tracked = [p for p in _git(repo, "ls-files", "-z", "--", rel).split("\0") if p]
    gone = sorted(set(tracked) - set(wanted))
    for i in range(0, len(wanted), CHUNK):
        _git(repo, "add", "-f", "--", *wanted[i:i + CHUNK])
    for i in range(0, len(gone), CHUNK):
        _git(repo, "rm", "--cached", "-q", "--", *gone[i:i + CHUNK])
    return wanted, gone, sum(os.path.getsize(os.path.join(repo, p)) for p in wanted)
