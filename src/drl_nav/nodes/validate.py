"""The validator node of validate.launch: the deterministic policy of each agent a run kept, on one validation
world's fixed episodes; the pick itself (drl_nav.rl.validation) once every world has judged the same agents."""
import os

import rospy

from drl_nav.agents import CheckpointError, load_agent
from drl_nav.common import threads
from drl_nav.common.paths import package_path, require_episodes
from drl_nav.common.rundir import CONFIG, SELECTED, RunDir, digest
from drl_nav.rl.env import NavEnv
from drl_nav.rl.evaluation import evaluate
from drl_nav.rl.rewards import Reward, load_config
from drl_nav.rl.validation import DEFAULT_WORLDS, FROM_STEP, StaleValidation, candidates, combine, judged_before, \
    parse_worlds, read_world_results, remove_pick, world_results_path, write_results, write_world_results
from drl_nav.ros import params
from drl_nav.ros.guide import make_guide
from drl_nav.ros.mapper_client import MapperClient
from drl_nav.ros.sim_client import SimClient


def main():
    rospy.init_node("validator", disable_signals=True)
    rospy.loginfo("validator: threads: %s", threads.described())

    world = rospy.get_param("~world", DEFAULT_WORLDS[0])
    try:
        run_dir = params.path("run_dir", rospy.get_param("~run_dir", ""))
        from_step = params.whole("from_step", rospy.get_param("~from_step", FROM_STEP))
        episodes = params.whole("episodes", rospy.get_param("~episodes", 0), note=" (0: all of the world's)")
        max_steps = params.whole("max_steps", rospy.get_param("~max_steps", 500), minimum=1)
        worlds = parse_worlds(rospy.get_param("~worlds", " ".join(DEFAULT_WORLDS)))
        episodes_file = require_episodes(world)
    except (OSError, ValueError) as e:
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
    reward = Reward(rospy.get_param("~reward", "dense"), load_config())
    guidance = RunDir(run_dir).guidance()  # the candidates are judged as they were trained
    try:
        guide = make_guide(guidance, package_path("config", "baseline.yaml"))
    except (OSError, ValueError) as e:
        rospy.logfatal("validator: %s: %s", RunDir(run_dir).file(CONFIG), e)
        return 2
    env = NavEnv(SimClient("/sim"), reward, MapperClient("/mapper"), max_steps=max_steps,
                 eval_episodes_file=episodes_file, guide=guide, initial_action=RunDir(run_dir).initial_action(),
                 state_source=RunDir(run_dir).state_source())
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
                  100 * best["eval/success_rate"], " and ".join(worlds), RunDir(run_dir).file(SELECTED))
    return 0
