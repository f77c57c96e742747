"""The learner's figures for `rosrun drl_nav bench`: gradient updates per second of each agent at a network size
and batch, the floating-point operations one update costs (counted by torch's profiler), this machine's
matrix-multiply rate with the same library and thread count, so that an update rate reads as a share of what
the hardware allows, and (with --peers) Stable-Baselines3's SAC update timed beside ours in the same process."""
import time

import numpy as np
import torch
from torch.profiler import ProfilerActivity, profile

from drl_nav.agents import ALGORITHMS, MEMORY_AGENTS, ReplayBuffer
from drl_nav.rl.config import MemoryConfig
from drl_nav.rl.env import ACT_DIM, OBS_DIM

BUFFER = 10000


def filled_buffer(rng):
    buf = ReplayBuffer(OBS_DIM, ACT_DIM, BUFFER)
    for i in range(BUFFER):  # episodes of 200 steps, for the sequences of the agents with memory
        buf.add(rng.random(OBS_DIM), rng.uniform(-1, 1, ACT_DIM), rng.random(), rng.random(OBS_DIM), 0.0,
                first=i % 200 == 0)
    return buf


def memory_agent(kind, hidden):
    """SAC with memory (TrainConfig.memory's defaults) at these layer widths."""
    m = MemoryConfig(kind=kind)
    options = dict(memory=m.units, length=m.length, burn_in=m.burn_in) if kind == "gru" else dict(frames=m.frames)
    return MEMORY_AGENTS[(kind, "sac")](OBS_DIM, ACT_DIM, hidden=hidden, **options)


def agent_updates(algorithm, hidden, batch, n):
    """(updates per second, FLOPs per update) of one agent on random transitions."""
    rng = np.random.default_rng(0)
    agent = ALGORITHMS[algorithm](OBS_DIM, ACT_DIM, hidden=hidden) if algorithm in ALGORITHMS else \
        memory_agent(algorithm.split("_")[1], hidden)
    buf = filled_buffer(rng)
    for _ in range(5):  # the first updates allocate
        agent.update(agent.sample(buf, batch, rng))
    # TD3 and DDPG update the actor every other step (policy delay): count over an even number of updates.
    with profile(activities=[ProfilerActivity.CPU], with_flops=True) as prof:
        for _ in range(4):
            agent.update(agent.sample(buf, batch, rng))
    flops = sum(e.flops for e in prof.key_averages()) / 4
    t0 = time.perf_counter()
    for _ in range(n):
        agent.update(agent.sample(buf, batch, rng))
    return n / (time.perf_counter() - t0), flops


def matmul_flops(size=512, seconds=1.0):
    """FLOP/s of float32 square matrix products with this torch, its BLAS and its threads."""
    a, b = torch.randn(size, size), torch.randn(size, size)
    torch.mm(a, b)
    n, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        torch.mm(a, b)
        n += 1
    return 2.0 * size ** 3 * n / (time.perf_counter() - t0)


def sb3_sac(hidden, batch):
    """Stable-Baselines3's SAC at the same sizes, its buffer filled, ready to time; ImportError without it."""
    import gymnasium
    from stable_baselines3 import SAC
    from stable_baselines3.common.logger import configure

    class Env(gymnasium.Env):
        observation_space = gymnasium.spaces.Box(-1.0, 1.0, (OBS_DIM,), np.float32)
        action_space = gymnasium.spaces.Box(-1.0, 1.0, (ACT_DIM,), np.float32)

        def reset(self, seed=None, options=None):
            return np.zeros(OBS_DIM, np.float32), {}

        def step(self, action):
            return np.zeros(OBS_DIM, np.float32), 0.0, False, False, {}

    model = SAC("MlpPolicy", Env(), buffer_size=BUFFER, batch_size=batch, learning_starts=0, device="cpu",
                policy_kwargs={"net_arch": list(hidden)}, seed=0)
    model.set_logger(configure(folder=None, format_strings=[]))
    rng = np.random.default_rng(0)
    for _ in range(BUFFER):
        model.replay_buffer.add(rng.random((1, OBS_DIM)), rng.random((1, OBS_DIM)), rng.uniform(-1, 1, (1, ACT_DIM)),
                                rng.random(1), np.zeros(1), [{}])
    model.train(gradient_steps=5, batch_size=batch)
    return model


def timed(update, n):
    t0 = time.perf_counter()
    update(n)
    return n / (time.perf_counter() - t0)


def peer_ratio(hidden, batch, n, rounds=3):
    """Our SAC update against Stable-Baselines3's at the same sizes, timed in turns in this process (the
    machine's speed drifts over a run: each round times both), as medians over the rounds."""
    theirs = sb3_sac(hidden, batch)
    rng = np.random.default_rng(0)
    agent, buf = ALGORITHMS["sac"](OBS_DIM, ACT_DIM, hidden=hidden), filled_buffer(rng)

    def ours(k):
        for _ in range(k):
            agent.update(buf.sample(batch, rng))
    ours(5)
    rates = [(timed(ours, n), timed(lambda k: theirs.train(gradient_steps=k, batch_size=batch), n))
             for _ in range(rounds)]
    mine, sb3 = (float(np.median([r[i] for r in rates])) for i in (0, 1))
    return {"drl_nav_sac_updates_per_s": round(mine, 1), "sb3_sac_updates_per_s": round(sb3, 1),
            "ratio": round(mine / sb3, 2), "hidden": list(hidden), "batch": batch, "rounds": rounds}


def learner_figures(configured, n, peers=False):
    """configured: (hidden, batch) of the training config. Every figure with one torch thread, as training runs."""
    torch.set_num_threads(1)
    peak = matmul_flops()
    out = {"matmul_gflops": round(peak / 1e9, 2), "torch_threads": torch.get_num_threads()}
    for name, (hidden, batch) in (("configured", configured), ("256x256_batch256", ((256, 256), 256))):
        figures = {}
        for algorithm in ALGORITHMS:
            rate, flops = agent_updates(algorithm, hidden, batch, n)
            figures[algorithm] = {"updates_per_s": round(rate, 1), "mflop_per_update": round(flops / 1e6, 2),
                                  "share_of_matmul": round(rate * flops / peak, 3)}
        out["updates_%s" % name] = dict(figures, hidden=list(hidden), batch=batch)
    # The cost of memory, at the configured sizes: a GRU update sees batch sequences of burn-in + length steps.
    hidden, batch = configured
    out["updates_memory"] = {}
    # And at 16 sequences a batch (384 transitions with the default 8 + 16 steps), the batch a recurrent run wants.
    for name, kind, size in (("sac_gru", "sac_gru", batch), ("sac_gru_batch16", "sac_gru", 16),
                             ("sac_stack", "sac_stack", batch)):
        rate, flops = agent_updates(kind, hidden, size, max(3, n // 10) if size > 16 and kind == "sac_gru" else n)
        out["updates_memory"][name] = {"updates_per_s": round(rate, 1), "mflop_per_update": round(flops / 1e6, 2),
                                       "of_sac": round(rate / out["updates_configured"]["sac"]["updates_per_s"], 3),
                                       "batch": size}
    if peers:
        try:
            out["peers"] = peer_ratio((256, 256), 256, n)
        except ImportError as e:
            out["peers"] = "Stable-Baselines3 not importable (%s): see rosrun drl_nav bench --help" % e
    return out
