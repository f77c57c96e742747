"""The trainer node: NavEnv over the lockstep simulator and the mapper, one of
SAC/TD3/DDPG, one of the three rewards. Started by train.launch; the
train_velodyne_<algorithm>.py scripts are thin entry points to main()."""
import os
import sys
import time

import rospkg
import rospy
import yaml

from drl_nav.env import INITIAL_ACTIONS
from drl_nav.rewards import NAMES as REWARDS
from drl_nav.rewards import Reward, RewardError, load_config
from drl_nav.training import GUIDANCE, ConfigError, Trainer, make_agent, resolve_config

ENV_DEFAULTS = {"max_steps": 500, "curriculum_start": 4.0, "curriculum_steps": 60000, "initial_action": "zero"}


def package_path(*parts):
    return os.path.join(rospkg.RosPack().get_path("drl_nav"), *parts)


def build(algorithm, reward_name, seed, steps, run_dir, resume, config_file, rewards_file, world, guidance="direct"):
    """Everything checked before any run directory is touched: names, types, ranges."""
    from drl_nav.agents import ALGORITHMS

    if algorithm not in ALGORITHMS:
        raise ConfigError("algorithm: unknown '%s' (choose from %s)" % (algorithm, ", ".join(sorted(ALGORITHMS))))
    if reward_name not in REWARDS:
        raise ConfigError("reward: unknown '%s' (choose from %s)" % (reward_name, ", ".join(REWARDS)))
    if resume:
        run_dir = resume
        resolved = yaml.safe_load(open(os.path.join(resume, "config.yaml")))
        if resolved.get("algorithm") != algorithm or resolved.get("reward") != reward_name:
            raise ConfigError("resume: %s was a %s-%s run, not %s-%s" % (
                resume, resolved.get("algorithm"), resolved.get("reward"), algorithm, reward_name))
        train_cfg = {k: resolved[k] for k in resolve_config({}) if k in resolved}
        if steps:
            train_cfg["steps"] = int(steps)
        # A run from before env/initial_action existed was trained with its default.
        env_cfg, rewards_cfg = dict(ENV_DEFAULTS, **resolved["env"]), resolved["rewards"]
        # The launch has already started the simulator in its world, and the mapper the path guide
        # reads only for guidance:=path: a run resumes only as it began.
        for arg, given, default, how in (("world", world, "train", "in world"),
                                         ("guidance", guidance, "direct", "with guidance")):
            trained = resolved.get(arg, default)
            if trained != given:
                raise ConfigError("resume: %s was trained %s %s, not %s (pass %s:=%s)" % (
                    resume, how, trained, given, arg, trained))
    else:
        with open(config_file) as f:
            user = yaml.safe_load(f) or {}
        env_cfg = dict(ENV_DEFAULTS)
        for k, v in (user.pop("env", None) or {}).items():
            if k not in ENV_DEFAULTS:
                raise ConfigError("%s: env: unknown field '%s'" % (config_file, k))
            if k == "initial_action":
                if v not in INITIAL_ACTIONS:
                    raise ConfigError("%s: env: initial_action: unknown %r (choose from %s)" % (
                        config_file, v, ", ".join(INITIAL_ACTIONS)))
            elif isinstance(v, bool) or not isinstance(v, (int, float)) or v < 0:
                raise ConfigError("%s: env: '%s' must be a number >= 0, got %r" % (config_file, k, v))
            env_cfg[k] = v
        user["seed"] = int(seed)
        if steps:
            user["steps"] = int(steps)
        train_cfg = user
        rewards_cfg = load_config(rewards_file)
    cfg = resolve_config(train_cfg, source=config_file)
    reward = Reward(reward_name, rewards_cfg, source=rewards_file)
    if not run_dir:
        run_dir = os.path.join(os.getcwd(), "runs", "%s_%s_s%d_%s" % (algorithm, reward_name, cfg["seed"],
                                                                      time.strftime("%Y%m%d-%H%M%S")))
    if guidance not in GUIDANCE:
        raise ConfigError("guidance: unknown '%s' (choose from %s)" % (guidance, ", ".join(GUIDANCE)))
    resolved = dict(cfg, algorithm=algorithm, reward=reward_name, world=world, env=env_cfg, rewards=rewards_cfg,
                    guidance=guidance)
    return cfg, env_cfg, reward, run_dir, resolved


def main(algorithm=None):
    rospy.init_node("trainer", disable_signals=True)  # Ctrl-C reaches the loop, which checkpoints
    p = lambda name, default: rospy.get_param("~" + name, default)
    algorithm = algorithm or p("algorithm", "sac")
    try:
        cfg, env_cfg, reward, run_dir, resolved = build(
            algorithm, p("reward", "dense"), p("seed", 0), p("steps", 0), p("run_dir", ""), p("resume", ""),
            p("config", package_path("config", "train.yaml")), p("rewards", package_path("config", "rewards.yaml")),
            p("world", "train"), p("guidance", "direct"))
    except (ConfigError, RewardError, OSError, KeyError, yaml.YAMLError) as e:
        rospy.logfatal("trainer: %s", e)
        return 2

    from drl_nav.env import ACT_DIM, OBS_DIM, NavEnv
    from drl_nav.mapper_client import MapperClient
    from drl_nav.sim_client import SimClient

    from drl_nav.evaluate_node import make_guide, world_files

    world = resolved["world"]
    episodes = world_files(world)[1]
    sim = SimClient("/sim")
    guided = resolved["guidance"] == "path"
    mapper = MapperClient("/mapper") if reward.needs_gain or guided else None
    resolution = rospy.get_param("/mapper/resolution", 0.05)
    try:
        guide = make_guide(resolved["guidance"], p("baseline_config", package_path("config", "baseline.yaml")))
    except (OSError, ValueError) as e:
        rospy.logfatal("trainer: %s", e)
        return 2
    env = NavEnv(sim, reward, mapper, max_steps=env_cfg["max_steps"], eval_episodes_file=episodes,
                 curriculum_start=env_cfg["curriculum_start"], curriculum_steps=env_cfg["curriculum_steps"],
                 cell_area=resolution ** 2, guide=guide, initial_action=env_cfg["initial_action"])
    agent = make_agent(algorithm, OBS_DIM, ACT_DIM, cfg)
    try:
        trainer = Trainer(env, agent, cfg, run_dir, resume=bool(p("resume", "")), term_names=reward.terms,
                          resolved=resolved)
    except Exception as e:  # a run directory in the way, or a checkpoint that does not fit
        rospy.logfatal("trainer: %s", e)
        return 2
    env.total_steps = trainer.total_steps
    rospy.loginfo("trainer: %s with the %s reward, seed %d, %d steps -> %s", algorithm, reward.name, cfg["seed"],
                  cfg["steps"], run_dir)
    t0 = time.time()
    try:
        result = trainer.run(progress=True)
    except KeyboardInterrupt:
        sys.stderr.write("\ninterrupted at step %d: checkpoint in %s (resume:=%s)\n" % (
            trainer.total_steps, run_dir, run_dir))
        return 130
    except (rospy.ServiceException, rospy.ROSException, TimeoutError, ConnectionError) as e:
        sys.stderr.write("\nthe simulator or the mapper stopped answering (%s) at step %d: checkpoint in %s "
                         "(resume:=%s)\n" % (e, trainer.total_steps, run_dir, run_dir))
        return 1
    rospy.loginfo("trainer: done in %.0f s: success %.0f%% on %d fixed episodes of %s; %s",
                  time.time() - t0, 100 * result["eval/success_rate"], env.eval_episodes, world, run_dir)
    return 0
