"""The validation pick, free of ROS, as validate.launch's node (drl_nav.nodes.validate) makes it: a run's
policy among the agents its trainer kept at every evaluation (evals/<steps>.pt), by the deterministic
policy's success on the fixed episodes of the validation worlds: `validation`
(a partition with doors, a pocket, clutter) and `validation_open` (open space
with isolated obstacles), so that the pick sees both kinds of driving. The test
worlds (sparse, cluttered) never choose a checkpoint; the training world's own
evaluations (best.pt) proved a poor guide to them.

The simulator loads one world, so validate.launch runs once per world (world:=)
and writes <run>/validation/<world>.csv. The run that finds every world of
worlds:= judged on the same agents pools their episodes and writes
<run>/validation.csv (one row per candidate) and <run>/selected.pt (a copy of
the chosen checkpoint), both atomically; evaluate.launch evaluates selected.pt
when given the run directory."""
import csv
import os

from drl_nav.common import files
from drl_nav.common.rundir import RunDir

FIELDS = ["total_steps", "eval/success_rate", "eval/collision_rate", "eval/mean_return", "eval/mean_steps"]
RATES = FIELDS[1:]
# A world's rows name the agent they judged by its digest: results from before a retrain or resume are stale.
WORLD_FIELDS = FIELDS + ["episodes", "checkpoint"]
DEFAULT_WORLDS = ("validation", "validation_open")
FROM_STEP = 50000  # validate.launch's from_step: earlier agents are not candidates


class StaleValidation(ValueError):
    """A world's results judged other agents than the run keeps now."""


def candidates(run_dir, from_step):
    """(steps, path) of the kept agents at or after from_step, oldest first."""
    return RunDir(run_dir).candidates(from_step)


def world_results_path(run_dir, world):
    return RunDir(run_dir).world_validation(world)


def partial_results_path(run_dir, world):
    """The rows of a world's run so far: what an interrupted run leaves for the next to go on from."""
    return RunDir(run_dir).world_validation(world, partial=True)


def write_world_results(run_dir, world, rows, partial=False):
    """rows: one per candidate, with its evaluation, episodes and checkpoint digest."""
    os.makedirs(os.path.dirname(world_results_path(run_dir, world)), exist_ok=True)
    files.write_csv((partial_results_path if partial else world_results_path)(run_dir, world), WORLD_FIELDS, rows)
    if not partial and os.path.exists(partial_results_path(run_dir, world)):
        os.remove(partial_results_path(run_dir, world))


def read_rows(path):
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return [dict({k: float(r[k]) for k in RATES}, total_steps=int(r["total_steps"]), episodes=int(r["episodes"]),
                 checkpoint=r["checkpoint"]) for r in rows]


def read_world_results(run_dir, world):
    """The world's rows (numbers parsed), or None if it has not been run to the end."""
    return read_rows(world_results_path(run_dir, world))


def judged_before(run_dir, world, episodes):
    """{(steps, checkpoint digest): row} of the agents this world has judged already over `episodes` episodes,
    in a finished or an interrupted run: the deterministic policy on the seeded episodes scores the same
    again, so a validation cut short (a session's end) goes on where it stopped."""
    out = {}
    for path in (world_results_path(run_dir, world), partial_results_path(run_dir, world)):
        for r in read_rows(path) or []:
            if r["episodes"] == episodes:
                out[(r["total_steps"], r["checkpoint"])] = r
    return out


def combine(found, per_world):
    """One row per candidate of found [(steps, path, digest)], each world's rates pooled over all the worlds'
    episodes, with the world's own success as "<world>/success_rate". Raises StaleValidation naming the world
    whose results judged other agents."""
    agents = [(steps, dig) for steps, _, dig in found]
    for world, rows in per_world.items():
        if [(r["total_steps"], r["checkpoint"]) for r in rows] != agents:
            raise StaleValidation(world)
    combined = []
    for i, (steps, path, _) in enumerate(found):
        group = {world: rows[i] for world, rows in per_world.items()}
        n = sum(r["episodes"] for r in group.values())
        row = {k: sum(r[k] * r["episodes"] for r in group.values()) / n for k in RATES}
        row.update({world + "/success_rate": r["eval/success_rate"] for world, r in group.items()})
        combined.append(dict(row, total_steps=steps, path=path))
    return combined


def pick(rows):
    """The most successful candidate; then the fewest collisions; then the later one."""
    return max(rows, key=lambda r: (r["eval/success_rate"], -r["eval/collision_rate"], r["total_steps"]))


def write_results(run_dir, rows, worlds=()):
    """validation.csv and selected.pt for the pick among rows (each with its checkpoint's path); returns it."""
    best = pick(rows)
    RunDir(run_dir).write_pick(rows, FIELDS + [w + "/success_rate" for w in worlds], best)
    return best


def remove_pick(run_dir):
    """A new world's results make the last pick stale: it must not stand while another world is to run."""
    RunDir(run_dir).remove_pick()


def parse_worlds(value):
    worlds = tuple(str(value).replace(",", " ").split())
    if not worlds or len(set(worlds)) != len(worlds):
        raise ValueError("worlds:=%r: expected distinct world names, e.g. %r" % (value, " ".join(DEFAULT_WORLDS)))
    return worlds
