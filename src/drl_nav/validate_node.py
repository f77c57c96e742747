"""The validator node of validate.launch: picks a run's policy among the agents
its trainer kept at every evaluation (evals/<steps>.pt), by the deterministic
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
import glob
import hashlib
import os
import shutil

import rospy

from drl_nav.grid import atomic_csv
from drl_nav.train_node import package_path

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
    out = []
    for path in glob.glob(os.path.join(run_dir, "evals", "*.pt")):
        try:
            steps = int(os.path.splitext(os.path.basename(path))[0])
        except ValueError:
            continue
        if steps >= from_step:
            out.append((steps, path))
    return sorted(out)


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()[:16]


def world_results_path(run_dir, world):
    return os.path.join(run_dir, "validation", world + ".csv")


def partial_results_path(run_dir, world):
    """The rows of a world's run so far: what an interrupted run leaves for the next to go on from."""
    return os.path.join(run_dir, "validation", world + ".partial.csv")


def write_world_results(run_dir, world, rows, partial=False):
    """rows: one per candidate, with its evaluation, episodes and checkpoint digest."""
    os.makedirs(os.path.join(run_dir, "validation"), exist_ok=True)
    atomic_csv((partial_results_path if partial else world_results_path)(run_dir, world), WORLD_FIELDS, rows)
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
    fields = FIELDS + [w + "/success_rate" for w in worlds]
    shutil.copyfile(best["path"], os.path.join(run_dir, "selected.pt.tmp"))
    os.replace(os.path.join(run_dir, "selected.pt.tmp"), os.path.join(run_dir, "selected.pt"))
    atomic_csv(os.path.join(run_dir, "validation.csv"), fields + ["selected"],
               [dict({k: r[k] for k in fields}, selected=int(r is best)) for r in rows])
    return best


def remove_pick(run_dir):
    """A new world's results make the last pick stale: it must not stand while another world is to run."""
    for name in ("validation.csv", "selected.pt"):
        if os.path.exists(os.path.join(run_dir, name)):
            os.remove(os.path.join(run_dir, name))


def parse_worlds(value):
    worlds = tuple(str(value).replace(",", " ").split())
    if not worlds or len(set(worlds)) != len(worlds):
        raise ValueError("worlds:=%r: expected distinct world names, e.g. %r" % (value, " ".join(DEFAULT_WORLDS)))
    return worlds


def main():
    rospy.init_node("validator", disable_signals=True)
    from drl_nav.agents import CheckpointError, load_agent
    from drl_nav.env import NavEnv
    from drl_nav.evaluate_node import make_guide, world_files
    from drl_nav.mapper_client import MapperClient
    from drl_nav.rewards import Reward, load_config
    from drl_nav.sim_client import SimClient
    from drl_nav.training import evaluate, run_guidance, run_initial_action

    run_dir = rospy.get_param("~run_dir", "")
    world = rospy.get_param("~world", DEFAULT_WORLDS[0])
    from_step = int(rospy.get_param("~from_step", FROM_STEP))
    episodes = int(rospy.get_param("~episodes", 0))  # 0: all of the world's fixed episodes
    try:
        worlds = parse_worlds(rospy.get_param("~worlds", " ".join(DEFAULT_WORLDS)))
    except ValueError as e:
        rospy.logfatal("validator: %s", e)
        return 2
    if world not in worlds:
        rospy.logfatal("validator: world:=%s is not one of the worlds the pick pools (worlds:=%s)", world,
                       " ".join(worlds))
        return 2
    found = candidates(run_dir, from_step) if run_dir else []
    if not found:
        rospy.logfatal("validator: no agents kept at or after %d steps in %s/evals (run_dir:=a run directory of "
                       "this trainer)", from_step, run_dir or "<run_dir unset>")
        return 2
    reward = Reward(rospy.get_param("~reward", "dense"), load_config(package_path("config", "rewards.yaml")))
    guidance = run_guidance(run_dir)  # the candidates are judged as they were trained
    try:
        guide = make_guide(guidance, package_path("config", "baseline.yaml"))
    except (OSError, ValueError) as e:
        rospy.logfatal("validator: %s: %s", os.path.join(run_dir, "config.yaml"), e)
        return 2
    env = NavEnv(SimClient("/sim"), reward, MapperClient("/mapper"), max_steps=rospy.get_param("~max_steps", 500),
                 eval_episodes_file=world_files(world)[1], guide=guide, initial_action=run_initial_action(run_dir))
    remove_pick(run_dir)
    name = os.path.basename(run_dir.rstrip("/"))
    rows, agents = [], []
    n_episodes = episodes or env.eval_episodes
    before = judged_before(run_dir, world, n_episodes)
    for steps, path in found:
        agents.append((steps, path, digest(path)))
        row = before.get((steps, agents[-1][2]))
        reused = row is not None
        if not reused:
            try:
                agent = load_agent(path)
            except CheckpointError as e:
                rospy.logfatal("validator: %s", e)
                return 2
            result = evaluate(env, agent, n_episodes)
            row = dict({k: v for k, v in result.items() if k != "episodes"}, total_steps=steps,
                       episodes=len(result["episodes"]), checkpoint=agents[-1][2])
        rows.append(row)
        write_world_results(run_dir, world, rows, partial=True)
        rospy.loginfo("validator: %s at %d steps: %.0f%% goals, %.0f%% collisions on %d episodes of %s%s", name,
                      steps, 100 * row["eval/success_rate"], 100 * row["eval/collision_rate"], row["episodes"],
                      world, " (judged before)" if reused else "")
    write_world_results(run_dir, world, rows)
    per_world = {w: rows if w == world else read_world_results(run_dir, w) for w in worlds}
    missing = [w for w, r in per_world.items() if r is None]
    if missing:
        rospy.loginfo("validator: %s written; the pick waits for %s: roslaunch drl_nav validate.launch run_dir:=%s "
                      "world:=%s", world_results_path(run_dir, world), " and ".join(missing), run_dir, missing[0])
        return 0
    try:
        combined = combine(agents, per_world)
    except StaleValidation as e:
        rospy.logwarn("validator: %s judged other agents than %s/evals holds now; no pick until it is run again: "
                      "roslaunch drl_nav validate.launch run_dir:=%s world:=%s", world_results_path(run_dir, str(e)),
                      run_dir, run_dir, e)
        return 0
    best = write_results(run_dir, combined, worlds)
    rospy.loginfo("validator: picked the agent at %d steps (%.0f%% on %s) -> %s", best["total_steps"],
                  100 * best["eval/success_rate"], " and ".join(worlds), os.path.join(run_dir, "selected.pt"))
    return 0
