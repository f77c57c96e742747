"""`rosrun drl_nav bench` runs end to end and prints the contract's keys.
It asserts no speed: timing goals belong to the benchmark, not to tests."""
import json
import subprocess

KEYS = ["core_steps_per_s", "lockstep_steps_per_s", "lockstep_cloud_steps_per_s", "step_latency_ms_mean",
        "step_latency_ms_p99", "mapper_update_ms", "octomap_insert_ms"]


def test_bench_prints_one_json_line_with_the_contract_keys(tmp_path):
    out = subprocess.run(["rosrun", "drl_nav", "bench", "--steps", "300", "--log-dir", str(tmp_path)],
                         check=True, capture_output=True, text=True, timeout=300).stdout
    lines = [l for l in out.splitlines() if l.strip()]
    assert len(lines) == 1, out
    figures = json.loads(lines[0])
    for key in KEYS:
        assert figures[key] > 0, key
    assert figures["clouds_received"] > 0
    assert figures["train_env_steps_per_s"] > 0 and figures["plan_ms"] > 0
    assert set(figures["updates_per_s"]) == {"sac", "td3", "ddpg"}
    assert figures["step_latency_ms_p99"] >= figures["step_latency_ms_mean"] * 0.5
