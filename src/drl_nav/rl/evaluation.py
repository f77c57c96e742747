"""The deterministic policy on an environment's fixed episodes: what the trainer's evaluations, the validator and
the thesis's test scripts report."""
import numpy as np


def evaluate(env, agent, episodes=None):
    """env: reset_eval(i), step(action) and eval_episodes; agent: act(obs, deterministic=True)."""
    n = env.eval_episodes if episodes is None else episodes
    results = []
    for i in range(n):
        obs, done, ret, steps, info = env.reset_eval(i), False, 0.0, 0, {}
        agent.reset()
        while not done:
            obs, r, terminated, truncated, info = env.step(agent.act(obs, deterministic=True))
            ret += r
            steps += 1
            done = terminated or truncated
        results.append({"index": i, "return": ret, "steps": steps, "outcome": info.get("outcome", "")})
    return {"eval/success_rate": float(np.mean([r["outcome"] == "goal" for r in results])),
            "eval/collision_rate": float(np.mean([r["outcome"] == "collision" for r in results])),
            "eval/mean_return": float(np.mean([r["return"] for r in results])),
            "eval/mean_steps": float(np.mean([r["steps"] for r in results])), "episodes": results}
