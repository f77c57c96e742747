"""The agents, without ROS, on the built-in PointGoal task: each learns it,
the same seed gives the same result, checkpoints round-trip and refuse what
does not fit, and the training loop keeps time limits out of the terminals."""
import os
import shutil

import numpy as np
import pytest
import torch
import yaml

from drl_nav.agents import CheckpointError, load_agent
from drl_nav.rl.tasks import PointGoal
from drl_nav.rl.config import ConfigError, resolve_config
from drl_nav.rl.evaluation import evaluate
from drl_nav.rl.training import Trainer, make_agent

torch.set_num_threads(1)
SMALL = {"start_steps": 500, "batch_size": 64, "hidden": [64, 64], "eval_every": 0, "checkpoint_every": 0,
         "buffer_size": 20000, "lr": 1.0e-3}
# A policy that turns to the goal and drives there scores about 31; an untrained one far less.
THRESHOLD = 25.0


def train(algorithm, run_dir, steps=4000, seed=0, **overrides):
    cfg = resolve_config(dict(SMALL, steps=steps, seed=seed, **overrides))
    env = PointGoal(seed)
    agent = make_agent(algorithm, env.obs_dim, env.act_dim, cfg)
    result = Trainer(env, agent, cfg, str(run_dir)).run(progress=False)
    return agent, result


@pytest.mark.parametrize("algorithm", ["sac", "td3", "ddpg"])
def test_each_agent_learns_point_goal(algorithm, tmp_path):
    env = PointGoal(0)
    untrained = evaluate(env, make_agent(algorithm, env.obs_dim, env.act_dim, resolve_config(SMALL)))
    assert untrained["eval/mean_return"] < THRESHOLD - 10
    agent, result = train(algorithm, tmp_path / "run")
    assert result["eval/mean_return"] >= THRESHOLD, result
    assert result["eval/success_rate"] == 1.0
    for name in ("config.yaml", "episodes.csv", "updates.csv", "evals.csv", "checkpoint.pt", "buffer_0004000.npz",
                 "curves.png"):
        assert os.path.getsize(tmp_path / "run" / name) > 0, name
    # The agent of every evaluation (here only the final one) is kept for the validation world to pick from.
    assert os.listdir(tmp_path / "run" / "evals") == ["0004000.pt"]
    assert load_agent(str(tmp_path / "run" / "evals" / "0004000.pt")).updates == agent.updates


def test_same_seed_same_result(tmp_path):
    a, _ = train("td3", tmp_path / "a", steps=900)
    b, _ = train("td3", tmp_path / "b", steps=900)
    c, _ = train("td3", tmp_path / "c", steps=900, seed=1)
    pa, pb, pc = (torch.cat([p.flatten() for p in x.actor.parameters()]) for x in (a, b, c))
    assert torch.equal(pa, pb)
    assert not torch.equal(pa, pc)


def test_frozen_critic_passes_gradient_to_the_actor_only():
    from drl_nav.agents.networks import Critic, DeterministicActor, frozen

    actor, critic = DeterministicActor(3, 2, (8,)), Critic(3, 2, (8,), twin=True)
    obs = torch.rand(5, 3)
    with frozen(critic):
        critic(obs, actor(obs))[0].mean().backward()
    assert all(p.grad is None for p in critic.parameters())
    assert all(p.grad is not None and p.grad.abs().sum() > 0 for p in actor.parameters())
    with pytest.raises(RuntimeError), frozen(critic):
        raise RuntimeError("an update that fails halfway")
    assert all(p.requires_grad for p in critic.parameters())


@pytest.mark.parametrize("algorithm", ["sac", "td3", "ddpg"])
def test_checkpoint_round_trip(algorithm, tmp_path):
    agent, _ = train(algorithm, tmp_path / "run", steps=700)
    path = str(tmp_path / "run" / "checkpoint.pt")
    # The file holds tensors only: torch's safe loader reads it.
    raw = torch.load(path, weights_only=True)
    assert all(isinstance(v, torch.Tensor) for v in raw.values())
    back = load_agent(path)
    obs = PointGoal(3).reset()
    assert np.array_equal(back.act(obs, deterministic=True), agent.act(obs, deterministic=True))
    assert back.updates == agent.updates
    opt_state = back.optimizers["critic"].state_dict()
    assert opt_state["param_groups"][0]["lr"] == pytest.approx(1e-3)
    assert len(opt_state["state"]) > 0  # Adam's moments came back too


def test_checkpoints_that_do_not_fit_are_refused(tmp_path):
    train("sac", tmp_path / "run", steps=600)
    path = str(tmp_path / "run" / "checkpoint.pt")
    with pytest.raises(CheckpointError, match="a sac checkpoint, not td3"):
        make_agent("td3", 5, 2, resolve_config(SMALL)).load(path)
    with pytest.raises(CheckpointError, match="obs_dim is 5 in the checkpoint but 25 here"):
        make_agent("sac", 25, 2, resolve_config(SMALL)).load(path)
    broken = tmp_path / "broken.pt"
    broken.write_bytes(open(path, "rb").read()[:1000])
    with pytest.raises(CheckpointError, match="broken.pt"):
        load_agent(str(broken))
    with pytest.raises(CheckpointError, match="no such checkpoint"):
        load_agent(str(tmp_path / "missing.pt"))
    (tmp_path / "empty.pt").write_bytes(b"")
    with pytest.raises(CheckpointError, match=r"empty.pt: not a readable drl_nav checkpoint \(EOFError: the file is "
                                              r"empty or cut short\)"):
        load_agent(str(tmp_path / "empty.pt"))
    # A pickle that would run code is refused, and the user is not told to load it with weights_only=False.
    torch.save({"meta": os.system}, str(tmp_path / "evil.pt"))
    with pytest.raises(CheckpointError, match="evil.pt: .*holds more than tensors") as refused:
        load_agent(str(tmp_path / "evil.pt"))
    assert "weights_only" not in str(refused.value)


def test_resume_continues_the_run(tmp_path):
    train("td3", tmp_path / "run", steps=600)
    cfg = resolve_config(dict(SMALL, steps=1200))
    env = PointGoal(0)
    agent = make_agent("td3", env.obs_dim, env.act_dim, cfg)
    trainer = Trainer(env, agent, cfg, str(tmp_path / "run"), resume=True)
    assert trainer.total_steps == 600 and len(trainer.buffer) == 600
    trainer.run(progress=False)
    rows = open(tmp_path / "run" / "episodes.csv").read().splitlines()
    assert rows[0].startswith("episode,") and rows.count(rows[0]) == 1  # appended, one header
    assert int(rows[-1].split(",")[1]) == 1200
    assert yaml.safe_load(open(tmp_path / "run" / "config.yaml"))["steps"] == 1200  # the budget it now has


def test_update_every_spaces_the_rounds_of_updates(tmp_path):
    cfg = resolve_config(dict(SMALL, steps=400, start_steps=100, update_every=4, updates_per_step=3))
    env = PointGoal(0)
    agent = make_agent("sac", env.obs_dim, env.act_dim, cfg)
    Trainer(env, agent, cfg, str(tmp_path / "run")).run(progress=False)
    assert agent.updates == 3 * len(range(100, 401, 4))  # a round at steps 100, 104, ..., 400
    with pytest.raises(ConfigError, match="'update_every' must be >= 1"):
        resolve_config({"update_every": 0})


def test_an_evaluation_cut_short_is_run_again_on_resume(tmp_path):
    class CutDuringEvaluation(PointGoal):
        def reset_eval(self, i):
            raise KeyboardInterrupt

    cfg = resolve_config(dict(SMALL, steps=1200, eval_every=600))
    env = CutDuringEvaluation(0)
    with pytest.raises(KeyboardInterrupt):
        Trainer(env, make_agent("td3", env.obs_dim, env.act_dim, cfg), cfg, str(tmp_path / "run")).run(progress=False)
    env = PointGoal(0)
    trainer = Trainer(env, make_agent("td3", env.obs_dim, env.act_dim, cfg), cfg, str(tmp_path / "run"), resume=True)
    assert trainer.total_steps == 600
    trainer.run(progress=False)
    steps = [line.split(",")[0] for line in open(tmp_path / "run" / "evals.csv").read().splitlines()[1:]]
    assert steps == ["600", "1200"]
    assert sorted(os.listdir(tmp_path / "run" / "evals")) == ["0000600.pt", "0001200.pt"]


def test_a_resume_after_a_hard_kill_drops_what_was_logged_past_the_checkpoint(tmp_path, monkeypatch):
    """SIGKILL at a session's end: the logs ran on past the last checkpoint, which the resume goes on from."""
    run, kept = tmp_path / "run", tmp_path / "at_600"
    cfg = resolve_config(dict(SMALL, steps=1200, eval_every=600, checkpoint_every=600))
    save = Trainer.save

    def save_and_keep_the_first(trainer):  # the checkpoint at 600 comes before that step's evaluation
        save(trainer)
        if not kept.exists():
            kept.mkdir()
            for name in ("checkpoint.pt", "buffer_0000600.npz"):
                shutil.copy(run / name, kept / name)
    monkeypatch.setattr(Trainer, "save", save_and_keep_the_first)
    env = PointGoal(0)
    Trainer(env, make_agent("td3", env.obs_dim, env.act_dim, cfg), cfg, str(run)).run(progress=False)
    monkeypatch.setattr(Trainer, "save", save)
    before = open(run / "episodes.csv").read().splitlines()
    for name in ("checkpoint.pt", "buffer_0000600.npz"):  # killed: all past step 600 is in the logs only
        shutil.copy(kept / name, run / name)

    trainer = Trainer(env, make_agent("td3", env.obs_dim, env.act_dim, cfg), cfg, str(run), resume=True)
    assert trainer.total_steps == 600
    kept_rows = open(run / "episodes.csv").read().splitlines()
    assert 1 < len(kept_rows) < len(before) and kept_rows == before[:len(kept_rows)]
    assert int(kept_rows[-1].split(",")[1]) <= 600 and not os.path.exists(str(run / "episodes.csv.tmp"))
    trainer.run(progress=False)
    episodes = [line.split(",") for line in open(run / "episodes.csv").read().splitlines()[1:]]
    assert [int(e[0]) for e in episodes] == list(range(len(episodes)))
    assert all(int(a[1]) < int(b[1]) for a, b in zip(episodes, episodes[1:])) and episodes[-1][1] == "1200"
    assert [line.split(",")[0] for line in open(run / "evals.csv").read().splitlines()[1:]] == ["600", "1200"]
    updates = [int(line.split(",")[1]) for line in open(run / "updates.csv").read().splitlines()[1:]]
    assert updates == sorted(updates) and updates[-1] <= 1200


def test_time_limit_is_not_terminal(tmp_path):
    cfg = resolve_config(dict(SMALL, steps=300, start_steps=10000))  # random actions: mostly timeouts
    env = PointGoal(0)
    trainer = Trainer(env, make_agent("td3", 5, 2, cfg), cfg, str(tmp_path / "run"))
    trainer.run(progress=False)
    outcomes = [l.split(",")[4] for l in open(tmp_path / "run" / "episodes.csv").read().splitlines()[1:]]
    assert "timeout" in outcomes
    steps = np.cumsum([int(l.split(",")[3]) for l in open(tmp_path / "run" / "episodes.csv").read().splitlines()[1:]])
    for end, outcome in zip(steps, outcomes):
        assert trainer.buffer.terminal[end - 1] == (1.0 if outcome == "goal" else 0.0)


def test_bad_configuration_names_the_file_and_the_field(tmp_path, caplog):
    with pytest.raises(ConfigError, match="config: batch_size must be a whole number, got 'big'"):
        resolve_config({"batch_size": "big"})
    with pytest.raises(ConfigError, match=r"train.yaml: env.initial_action: unknown 'moving' \(choose from zero, rest\)"):
        resolve_config({"env": {"initial_action": "moving"}}, source="train.yaml")
    # An unknown field is warned about and ignored, as the C++ ParamReader does: a typo does not pass in silence.
    with caplog.at_level("WARNING"):
        assert resolve_config({"learning_rate": 0.1}) == resolve_config({})
    assert "config: unknown field 'learning_rate' ignored" in caplog.text
    with pytest.raises(ConfigError, match="'steps' must be >= 1"):
        resolve_config({"steps": 0})
    with pytest.raises(ConfigError, match="unknown algorithm 'ppo'"):
        make_agent("ppo", 5, 2, resolve_config({}))
    (tmp_path / "run").mkdir()
    (tmp_path / "run" / "episodes.csv").write_text("precious\n")
    with pytest.raises(ConfigError, match="not empty"):
        train("td3", tmp_path / "run", steps=10)
    assert (tmp_path / "run" / "episodes.csv").read_text() == "precious\n"


def test_the_shipped_training_config_holds_the_defaults_and_the_guided_one_only_its_changes(caplog):
    """TrainConfig's defaults are the one place they live: config/train.yaml says the same with the reasons,
    field for field, and config/train_guided.yaml over them gives the shipped grid's configuration."""
    import dataclasses
    import os

    import yaml

    from drl_nav.rl.config import TRAIN_FIELDS, load_train_file

    config = os.path.join(os.path.dirname(__file__), "..", "..", "config")
    with open(os.path.join(config, "train.yaml")) as f:
        shipped = yaml.safe_load(f)
    with caplog.at_level("WARNING"):
        assert resolve_config(shipped, "train.yaml") == resolve_config({})
    assert "unknown field" not in caplog.text and set(shipped) == set(TRAIN_FIELDS) | {"env"}
    guided = load_train_file(os.path.join(config, "train_guided.yaml"), seed=2)
    assert (guided.steps, guided.seed, guided.env.initial_action) == (150000, 2, "rest")
    assert dataclasses.replace(guided, steps=110000, seed=0, env=dataclasses.replace(guided.env, initial_action="zero")) \
        == resolve_config({})
    with pytest.raises(ConfigError, match="train_guided.yaml: 'steps' must be >= 1"):
        load_train_file(os.path.join(config, "train_guided.yaml"), steps=0)


def test_a_kill_between_the_buffer_and_the_checkpoint_leaves_a_consistent_pair(tmp_path, monkeypatch):
    """kill -9 after the buffer of step 600 is written but before its checkpoint: the checkpoint of step 300
    and the buffer it names stand, the resume takes that pair, and what the kill left behind goes."""
    run = tmp_path / "run"
    cfg = resolve_config(dict(SMALL, steps=900, start_steps=100, eval_every=0, checkpoint_every=300))
    save, saves = Trainer.save, []

    class Killed(BaseException):
        pass

    def killed_at_the_second(trainer):
        saves.append(trainer.total_steps)
        if len(saves) == 2:
            trainer.buffer.save(trainer.rundir.buffer_file(trainer.total_steps))  # the first of the two writes
            (run / "checkpoint.pt.tmp").write_bytes(b"half a checkpoint")
        if len(saves) >= 2:  # dead: not even the trainer's last-gasp save on the way out runs
            raise Killed()
        save(trainer)
    monkeypatch.setattr(Trainer, "save", killed_at_the_second)
    env = PointGoal(0)
    with pytest.raises(Killed):
        Trainer(env, make_agent("sac", env.obs_dim, env.act_dim, cfg), cfg, str(run)).run(progress=False)
    assert saves[:2] == [300, 600] and (run / "buffer_0000600.npz").exists()
    monkeypatch.setattr(Trainer, "save", save)
    trainer = Trainer(env, make_agent("sac", env.obs_dim, env.act_dim, cfg), cfg, str(run), resume=True)
    assert trainer.total_steps == 300 and len(trainer.buffer) == 300
    assert sorted(f for f in os.listdir(run) if "buffer" in f or ".tmp" in f) == ["buffer_0000300.npz"]
    trainer.run(progress=False)
    assert sorted(f for f in os.listdir(run) if "buffer" in f) == ["buffer_0000900.npz"]
    # A checkpoint whose buffer has gone is refused with both names, not resumed with an empty buffer.
    os.remove(run / "buffer_0000900.npz")
    with pytest.raises(ConfigError, match="checkpoint.pt names its replay buffer .*buffer_0000900.npz, which is "
                                          "missing"):
        Trainer(env, make_agent("sac", env.obs_dim, env.act_dim, cfg), cfg, str(run), resume=True)
    (run / "buffer_0000900.npz").write_bytes(b"not a buffer")
    with pytest.raises(ValueError, match="buffer_0000900.npz: not a readable replay buffer"):
        Trainer(env, make_agent("sac", env.obs_dim, env.act_dim, cfg), cfg, str(run), resume=True)


def test_the_learner_runs_on_the_device_it_is_given_and_checkpoints_load_without_it(tmp_path):
    from drl_nav.agents.base import torch_device

    with pytest.raises(ValueError, match="'gpu': not a torch device"):
        torch_device("gpu")
    devices = [torch_device("cpu")]
    if torch.cuda.is_available():
        devices.append(torch_device("cuda"))
    else:  # asked for a GPU this machine lacks: refused, not trained on the CPU unawares
        with pytest.raises(ValueError, match="'cuda': torch .* here sees 0 CUDA device"):
            torch_device("cuda")
    env = PointGoal(0)
    for device in devices:
        for algorithm, memory in (("sac", "none"), ("td3", "none"), ("sac", "gru")):
            cfg = resolve_config(dict(SMALL, steps=300, start_steps=100, batch_size=16,
                                      memory={"kind": memory, "length": 4, "burn_in": 2}))
            agent = make_agent(algorithm, env.obs_dim, env.act_dim, cfg).to(device)
            run = tmp_path / ("%s_%s_%s" % (algorithm, memory, device.type))
            Trainer(env, agent, cfg, str(run)).run(progress=False)
            assert all(p.device.type == device.type for m in agent.modules.values() for p in m.parameters())
            # Written from CPU copies: it loads (and acts alike) where there is no GPU.
            back = load_agent(str(run / "checkpoint.pt"))
            obs = PointGoal(3).reset()
            agent.reset()
            back.reset()
            assert np.allclose(back.act(obs, deterministic=True), agent.act(obs, deterministic=True), atol=1e-5)
