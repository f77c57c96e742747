"""Run directories as the grid leaves them, written by hand for the tests of the grid's driver and report."""
import csv
import json

import yaml

from drl_nav.common import names
from drl_nav.common.episodes import episode_count


def make_run(root, algorithm, reward, seed, goals, jerk=(3.0, 80.0), steps=110000, wall=(600.0, 1500.0),
             success=(0.5, 0.95), picked=None, validation_worlds=(), evaluations=True, worlds=names.WORLDS):
    """picked: (steps, validation success) of the agent validate.launch picked; None: no validation.
    validation_worlds: the worlds whose per-world success columns validation.csv has (none: the one-world pick).
    evaluations: whether the test worlds' evaluations are written too."""
    d = root / names.run_name(algorithm, reward, seed)
    d.mkdir(parents=True)
    (d / "config.yaml").write_text(yaml.safe_dump({"algorithm": algorithm, "reward": reward, "seed": seed,
                                                   "steps": steps, "hidden": [128, 128], "world": "train"}))
    with open(d / "evals.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["total_steps", "wall_s", "eval/success_rate"])
        w.writerow([steps // 2, wall[0], success[0]])
        w.writerow([steps, wall[1], success[1]])
    (d / "best.pt").write_bytes(b"x")
    if picked:
        (d / "selected.pt").write_bytes(b"x")
        with open(d / "validation.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["total_steps", "eval/success_rate"] + [v + "/success_rate" for v in validation_worlds] +
                       ["selected"])
            for at in (steps // 2, steps):
                rate = picked[1] if at == picked[0] else 0.1
                w.writerow([at, rate] + [rate] * len(validation_worlds) + [int(at == picked[0])])
    (d / "buffer_0110000.npz").write_bytes(b"big")
    if evaluations:
        write_evaluations(d, goals, jerk, worlds)
    return d


def write_evaluations(d, goals, jerk=(3.0, 80.0), worlds=names.WORLDS):
    """eval_<world>.json of each world, as experiments.evaluate writes them, with goals[i] of its episodes (a test
    world's 64, a validation world's 32). A world whose name ends in _dynamic or is crowd has movers: its totals say
    how the episodes met them (every collision one with a mover)."""
    d.mkdir(parents=True, exist_ok=True)
    for world, goal in zip(worlds, goals):
        n = episode_count(world)
        totals = {"episodes": n, "goal": goal, "collision": n - goal, "timeout": 0, "success_rate": goal / n,
                  "mean_steps": 150.0, "mean_path_length": 12.0, "mean_time": 15.0, "mean_linear_jerk": jerk[0],
                  "mean_angular_jerk": jerk[1], "mean_reward": 250.0}
        if world.endswith("_dynamic") or world == "crowd":
            totals.update(collision_moving=n - goal, collision_static=0, mean_min_mover_distance=0.4,
                          min_mover_distance=-0.05, mean_time_near_mover=1.5)
        (d / ("eval_%s.json" % world)).write_text(json.dumps({"bags": [{"bag": "b", "episodes": [],
                                                                        "totals": totals}]}))
