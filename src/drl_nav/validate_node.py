"""The validator node of validate.launch: picks a run's policy among the agents
its trainer kept at every evaluation (evals/<steps>.pt), by the deterministic
policy's success on the validation world's fixed episodes. The test worlds
(sparse, cluttered) never choose a checkpoint; the training world's own
evaluations (best.pt) proved a poor guide to them.

Writes <run>/validation.csv (one row per candidate) and <run>/selected.pt (a
copy of the chosen checkpoint), both atomically; evaluate.launch evaluates
selected.pt when given the run directory."""
import csv
import glob
import os
import shutil

import rospy

from drl_nav.train_node import package_path

FIELDS = ["total_steps", "eval/success_rate", "eval/collision_rate", "eval/mean_return", "eval/mean_steps"]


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


def pick(rows):
    """The most successful candidate; then the fewest collisions; then the later one."""
    return max(rows, key=lambda r: (r["eval/success_rate"], -r["eval/collision_rate"], r["total_steps"]))


def write_results(run_dir, rows):
    """validation.csv and selected.pt for the pick among rows (each with its checkpoint's path); returns it."""
    best = pick(rows)
    tmp = os.path.join(run_dir, "validation.csv.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, FIELDS + ["selected"])
        w.writeheader()
        for r in rows:
            w.writerow(dict({k: r[k] for k in FIELDS}, selected=int(r is best)))
    shutil.copyfile(best["path"], os.path.join(run_dir, "selected.pt.tmp"))
    os.replace(os.path.join(run_dir, "selected.pt.tmp"), os.path.join(run_dir, "selected.pt"))
    os.replace(tmp, os.path.join(run_dir, "validation.csv"))
    return best


def main():
    rospy.init_node("validator", disable_signals=True)
    from drl_nav.agents import CheckpointError, load_agent
    from drl_nav.env import NavEnv
    from drl_nav.evaluate_node import make_guide, world_files
    from drl_nav.mapper_client import MapperClient
    from drl_nav.rewards import Reward, load_config
    from drl_nav.sim_client import SimClient
    from drl_nav.training import evaluate, run_guidance

    run_dir = rospy.get_param("~run_dir", "")
    world = rospy.get_param("~world", "validation")
    from_step = int(rospy.get_param("~from_step", 50000))
    episodes = int(rospy.get_param("~episodes", 0))  # 0: all of the world's fixed episodes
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
                 eval_episodes_file=world_files(world)[1], guide=guide)
    rows = []
    for steps, path in found:
        try:
            agent = load_agent(path)
        except CheckpointError as e:
            rospy.logfatal("validator: %s", e)
            return 2
        result = evaluate(env, agent, episodes or None)
        rows.append(dict({k: v for k, v in result.items() if k != "episodes"}, total_steps=steps, path=path))
        rospy.loginfo("validator: %s at %d steps: %.0f%% goals, %.0f%% collisions on %d episodes of %s",
                      os.path.basename(run_dir.rstrip("/")), steps, 100 * result["eval/success_rate"],
                      100 * result["eval/collision_rate"], episodes or env.eval_episodes, world)
    best = write_results(run_dir, rows)
    rospy.loginfo("validator: picked the agent at %d steps (%.0f%% on %s) -> %s", best["total_steps"],
                  100 * best["eval/success_rate"], world, os.path.join(run_dir, "selected.pt"))
    return 0
