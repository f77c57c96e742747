"""The trainer node: NavEnv over the lockstep simulator and the mapper, one of SAC/TD3/DDPG, one of the three
rewards. Started by train.launch; the train_velodyne_<algorithm>.py scripts are thin entry points to main()."""
import dataclasses
import os
import signal
import sys
import time

import rospy
import yaml

from drl_nav.agents.base import torch_device
from drl_nav.common import threads
from drl_nav.common.config import ConfigError, as_dict
from drl_nav.common.names import ALGORITHMS, GUIDANCE, REWARDS
from drl_nav.common.paths import package_path, world_files
from drl_nav.common.rundir import CHECKPOINT, CONFIG, RunDir
from drl_nav.rl.config import from_run, load_train_file
from drl_nav.rl.env import ACT_DIM, OBS_DIM, NavEnv
from drl_nav.rl.rewards import Reward, RewardError, load_config
from drl_nav.rl.training import Trainer, make_agent
from drl_nav.ros import params
from drl_nav.ros.guide import make_guide
from drl_nav.ros.mapper_client import MapperClient
from drl_nav.ros.sim_client import SimClient

# The evaluations of a training world without fixed episodes: as many as a validation world has.
DRAWN_EVAL_EPISODES = 32


def build(algorithm, reward_name, seed, steps, run_dir, resume, config_file, rewards_file, world, guidance="direct",
          perturb=None):
    """Everything checked before any run directory is touched: names, types, ranges. Returns the TrainConfig, the
    Reward, the run directory and the resolved configuration its config.yaml records. perturb: the simulator's
    domain randomisation (its /sim/perturb parameters, {} for none)."""
    perturb = perturb or {}
    if algorithm not in ALGORITHMS:
        raise ConfigError("algorithm: unknown '%s' (choose from %s)" % (algorithm, ", ".join(sorted(ALGORITHMS))))
    if reward_name not in REWARDS:
        raise ConfigError("reward: unknown '%s' (choose from %s)" % (reward_name, ", ".join(REWARDS)))
    if guidance not in GUIDANCE:
        raise ConfigError("guidance: unknown '%s' (choose from %s)" % (guidance, ", ".join(GUIDANCE)))
    params.whole("seed", seed)
    params.whole("steps", steps, note=" (0: the training config's)")
    params.path("resume", resume)
    params.path("run_dir", run_dir)
    if resume:
        if not os.path.isdir(resume) or not RunDir(resume).exists(CONFIG):
            raise ConfigError("resume:=%s: not a run directory of this trainer (no %s)" % (resume, CONFIG))
        run_dir = resume
        source = RunDir(resume).file(CONFIG)
        with open(source) as f:
            resolved = yaml.safe_load(f)
        if resolved.get("algorithm") != algorithm or resolved.get("reward") != reward_name:
            raise ConfigError("resume: %s was a %s-%s run, not %s-%s" % (
                resume, resolved.get("algorithm"), resolved.get("reward"), algorithm, reward_name))
        cfg = from_run(resolved, source)
        if steps:
            cfg = dataclasses.replace(cfg, steps=int(steps))
        rewards_cfg = resolved["rewards"]
        # The launch has already started the simulator in its world, and the mapper the path guide
        # reads only for guidance:=path: a run resumes only as it began.
        for arg, given, default, how in (("world", world, "train", "in world"),
                                         ("guidance", guidance, "direct", "with guidance")):
            trained = resolved.get(arg, default)
            if trained != given:
                raise ConfigError("resume: %s was trained %s %s, not %s (pass %s:=%s)" % (
                    resume, how, trained, given, arg, trained))
        # The simulator was started with the launch's perturb:= (or none): a randomised run resumed without it
        # would go on unrandomised, and record that it always had been.
        trained = resolved.get("perturb") or {}
        if trained != perturb:
            raise ConfigError("resume: %s was trained with the domain randomisation %s, not %s (pass perturb:= the "
                              "file it was trained with%s)" % (resume, trained or "none", perturb or "none",
                                                               "" if trained else ": none, for this run"))
        rewards_source = source
    else:
        overrides = dict(seed=int(seed), **({"steps": int(steps)} if steps else {}))
        cfg = load_train_file(config_file, **overrides)
        rewards_cfg, rewards_source = load_config(rewards_file), rewards_file
    reward = Reward(reward_name, rewards_cfg, source=rewards_source)
    if not run_dir:
        run_dir = os.path.join(os.getcwd(), "runs", "%s_%s_s%d_%s" % (algorithm, reward_name, cfg.seed,
                                                                      time.strftime("%Y%m%d-%H%M%S")))
    resolved = dict(cfg.without_env(), algorithm=algorithm, reward=reward_name, world=world, env=as_dict(cfg.env),
                    rewards=rewards_cfg, guidance=guidance, perturb=perturb)
    return cfg, reward, run_dir, resolved


def main(algorithm=None):
    rospy.init_node("trainer", disable_signals=True)  # Ctrl-C reaches the loop, which checkpoints
    rospy.loginfo("trainer: threads: %s (%s=%d)", threads.described(), threads.VARIABLE, threads.wanted())
    p = lambda name, default: rospy.get_param("~" + name, default)
    algorithm = algorithm or p("algorithm", "sac")
    try:
        cfg, reward, run_dir, resolved = build(
            algorithm, p("reward", "dense"), p("seed", 0), p("steps", 0), p("run_dir", ""), p("resume", ""),
            p("config", package_path("config", "train.yaml")), p("rewards", package_path("config", "rewards.yaml")),
            p("world", "train"), p("guidance", "direct"), rospy.get_param("/sim/perturb", {}))
    except (ConfigError, RewardError, OSError, KeyError, yaml.YAMLError) as e:
        rospy.logfatal("trainer: %s", e)
        return 2

    # The domain randomisation the simulator applies (train.launch perturb:=), recorded with the run.
    perturbed = params.perturbation(resolved["perturb"])
    if perturbed:
        rospy.loginfo("trainer: %s", perturbed)
    world = resolved["world"]
    sim = SimClient("/sim")
    guided = resolved["guidance"] == "path"
    mapper = MapperClient("/mapper") if reward.needs_gain or guided else None
    resolution = rospy.get_param("/mapper/resolution", 0.05)
    try:
        guide = make_guide(resolved["guidance"], p("baseline_config", package_path("config", "baseline.yaml")))
    except (OSError, ValueError) as e:
        rospy.logfatal("trainer: %s", e)
        return 2
    episodes_file = world_files(world)[1]
    if not os.path.exists(episodes_file):
        rospy.logwarn("trainer: %s has no fixed episodes (%s): its evaluations run %d episodes the simulator draws "
                      "from fixed seeds; rosrun drl_nav make_episodes %s writes fixed ones", world, episodes_file,
                      DRAWN_EVAL_EPISODES, world_files(world)[0])
        episodes_file = None
    env = NavEnv(sim, reward, mapper, max_steps=cfg.env.max_steps, eval_episodes_file=episodes_file,
                 curriculum_start=cfg.env.curriculum_start, curriculum_steps=cfg.env.curriculum_steps,
                 cell_area=resolution ** 2, guide=guide, initial_action=cfg.env.initial_action,
                 state_source=cfg.env.state_source, drawn_eval_episodes=DRAWN_EVAL_EPISODES)
    agent = make_agent(algorithm, OBS_DIM, ACT_DIM, cfg)
    try:
        agent.to(torch_device(p("device", "cpu")))
    except ValueError as e:
        rospy.logfatal("trainer: %s (train.launch device:=)", e)
        return 2
    resume = bool(p("resume", ""))
    if resume and not RunDir(run_dir).exists(CHECKPOINT):
        # Stopped before its first checkpoint: nothing to go on from, and its logs describe steps no agent
        # kept. It starts again from step 0 in place, with the configuration it began with.
        rospy.logwarn("trainer: %s has no checkpoint yet (stopped at step %d of its logs, before the first): "
                      "starting it again from step 0 in place", run_dir, RunDir(run_dir).steps_so_far())
        RunDir(run_dir).clear()
        resume = False
    try:
        trainer = Trainer(env, agent, cfg, run_dir, resume=resume, term_names=reward.terms, resolved=resolved)
    except Exception as e:  # a run directory in the way, or a checkpoint that does not fit
        rospy.logfatal("trainer: %s", e)
        return 2
    env.total_steps = trainer.total_steps
    rospy.loginfo("trainer: %s with the %s reward, seed %d, %d steps -> %s%s%s", algorithm, reward.name, cfg.seed,
                  cfg.steps, run_dir, " (resumed at step %d)" % trainer.total_steps if resume else "",
                  "" if agent.device.type == "cpu" else ", learner on %s" % agent.device)
    t0 = time.time()
    try:
        try:
            result = trainer.run(progress=True)
        finally:
            # Saved and plotted: a later SIGINT (roslaunch stopping every node) has nothing left to cut, and
            # must not turn the message below into a traceback.
            signal.signal(signal.SIGINT, signal.SIG_IGN)
    except KeyboardInterrupt:
        # roslaunch stops every node with SIGINT when a required one ends (the simulator or the mapper dying):
        # the trainer cannot tell that from a Ctrl-C, and roslaunch's output says which node it was.
        sys.stderr.write("\ninterrupted at step %d (Ctrl-C, or roslaunch stopping because a required node ended: "
                         "its output says which): checkpoint in %s (resume:=%s)\n" % (
                             trainer.total_steps, run_dir, run_dir))
        return 130
    except (rospy.ServiceException, rospy.ROSException, TimeoutError, ConnectionError) as e:
        sys.stderr.write("\nthe simulator or the mapper stopped answering (%s) at step %d: checkpoint in %s "
                         "(resume:=%s)\n" % (e, trainer.total_steps, run_dir, run_dir))
        return 1
    rospy.loginfo("trainer: done in %.0f s: success %.0f%% on %d fixed episodes of %s; %s",
                  time.time() - t0, 100 * result["eval/success_rate"], env.eval_episodes, world, run_dir)
    return 0
