"""compare groups runs by algorithm, reward and world and averages over seeds."""
import json
import math
import subprocess

import pytest
import yaml


def summary(tmp_path, algorithm, reward, seed, world, success, steps):
    run = tmp_path / ("%s_%s_s%d" % (algorithm, reward, seed))
    run.mkdir(exist_ok=True)
    (run / "config.yaml").write_text(yaml.safe_dump({"algorithm": algorithm, "reward": reward, "seed": seed}))
    totals = {"success_rate": success, "mean_steps": steps, "mean_path_length": 10.0, "mean_time": steps / 10,
              "mean_linear_jerk": 3.0, "mean_angular_jerk": 80.0, "mean_reward": 250.0}
    path = tmp_path / ("%s_%s_%d_%s.json" % (algorithm, reward, seed, world))
    path.write_text(json.dumps({"bags": [{"bag": "x.bag", "totals": totals, "episodes": [
        {"world": world, "policy": str(run / "best.pt")}]}]}))
    return str(path)


def test_mean_and_ci_across_seeds(tmp_path):
    files = [summary(tmp_path, "sac", "dense", s, "sparse", r, st)
             for s, r, st in ((0, 1.0, 100), (1, 0.9, 120), (2, 0.8, 140))]
    files.append(summary(tmp_path, "td3", "sparse", 0, "sparse", 0.5, 200))
    p = subprocess.run(["rosrun", "drl_nav", "compare"] + files + ["--out", str(tmp_path / "c")],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    rows = json.load(open(tmp_path / "c" / "comparison.json"))
    sac = [r for r in rows if r["label"] == "SAC-Dense"][0]
    assert sac["seeds"] == 3
    assert sac["success_rate"][0] == pytest.approx(90.0)
    assert sac["success_rate"][1] == pytest.approx(4.302653 * 10.0 / math.sqrt(3))
    assert sac["mean_steps"][0] == pytest.approx(120.0)
    assert "| SAC-Dense | sparse | 3 | 90.00 ± 24.84 |" in p.stdout
    assert "| TD3-Sparse | sparse | 1 | 50.00 |" in p.stdout  # one seed: no interval
    assert (tmp_path / "c" / "compare_success_rate.png").exists()
