"""The experiment grid's names and what its run directories hold, which the grid's driver
(drl_nav.experiments) and its report (drl_nav.results) both read."""
import csv
import json
import os

ALGORITHMS = ("sac", "td3", "ddpg")
REWARDS = ("sparse", "slam", "dense")
WORLDS = ("sparse", "cluttered")
BASELINE = "astar_dwa"
# Each test world's fixed episodes (worlds/<world>.episodes.yaml), all of which the grid evaluates: a summary of
# fewer is an evaluation that was stopped, whose bag was scored as far as it went.
TEST_EPISODES = 64

# Thesis Tables 4.2 and 4.3: successful episodes of 64, one run each. Table 4.2 prints DDPG-Sparse
# as "53/6"; its 82.81 % is 53/64.
THESIS = {
    "sparse": {"SAC-Dense": 64, "SAC-Slam": 63, "SAC-Sparse": 63, "TD3-Slam": 63, "TD3-Sparse": 63,
               "TD3-Dense": 58, "DDPG-Dense": 55, "DDPG-Slam": 22, "DDPG-Sparse": 53},
    "cluttered": {"SAC-Dense": 56, "SAC-Slam": 48, "SAC-Sparse": 55, "TD3-Slam": 46, "TD3-Sparse": 40,
                  "TD3-Dense": 30, "DDPG-Dense": 10, "DDPG-Slam": 29, "DDPG-Sparse": 50},
}


def run_name(algorithm, reward, seed):
    return "%s_%s_s%d" % (algorithm, reward, seed)


def label(algorithm, reward):
    return "%s-%s" % (algorithm.upper(), reward.capitalize())


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def atomic_csv(path, fields, rows):
    """rows (dicts) under a header of fields, through a temporary file: a reader never sees half a table."""
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, path)


def read_evals(run_dir):
    """evals.csv, one row per evaluation. A run killed after the evaluation that followed a checkpoint redoes it
    on resume (the checkpoint came first): the same agent, the same scores, a second row; the last one stands."""
    rows = {}
    for r in read_csv(os.path.join(run_dir, "evals.csv")):
        rows.pop(r["total_steps"], None)
        rows[r["total_steps"]] = r
    return list(rows.values())


def validation_pick(run_dir):
    """The row of validation.csv that validate.launch selected, or None."""
    return next((r for r in read_csv(os.path.join(run_dir, "validation.csv")) if r.get("selected") == "1"), None)


def evaluation_path(run_dir, world):
    return os.path.join(run_dir, "eval_%s.json" % world)


def read_evaluation(run_dir, world):
    """The totals of a run's evaluation on a test world (eval_<world>.json), or None before it."""
    path = evaluation_path(run_dir, world)
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)["bags"][0]["totals"]


def cut_short(totals, world):
    """Why an evaluation's totals on a test world fall short of a whole one, in words; None where they do not."""
    if totals["episodes"] == TEST_EPISODES:
        return None
    return "eval_%s.json holds %d of the %d episodes: an evaluation cut short" % (
        world, totals["episodes"], TEST_EPISODES)


def evaluation_shortfall(run_dir, world):
    """Why a run's evaluation on a test world does not count, in words; None where it does."""
    totals = read_evaluation(run_dir, world)
    return "not evaluated on %s" % world if totals is None else cut_short(totals, world)


def trained_steps(run_dir):
    rows = read_evals(run_dir)
    return max((int(r["total_steps"]) for r in rows), default=0)


LABEL_ORDER = [label(a, r) for a in ALGORITHMS for r in reversed(REWARDS)] + ["A*+DWA"]
