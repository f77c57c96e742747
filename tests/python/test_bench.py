"""`rosrun drl_nav bench` runs end to end and prints the contract's keys.
It asserts no speed: timing goals belong to the benchmark, not to tests."""
import json
import subprocess

from drl_nav.rl.config import resolve_config

KEYS = ["core_steps_per_s", "lockstep_steps_per_s", "lockstep_cloud_steps_per_s", "step_latency_ms_mean",
        "step_latency_ms_p99", "mapper_update_ms", "octomap_insert_ms"]


def test_bench_prints_one_json_line_with_the_contract_keys(tmp_path):
    out = subprocess.run(["rosrun", "drl_nav", "bench", "--steps", "300", "--updates", "5", "--log-dir", str(tmp_path)],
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
    assert figures["train_launch_steps_per_s"] > 0 and 0 < figures["lockstep_share_of_core"]
    # Among 20 movers, beside the static run (the >= 0.8 goal is the bench's to show, not this test's). The shares
    # are bounded only against a wrong unit (a share of 100): on a machine busy with two trainings a 300-step
    # run beside another gave 2.1, where these bounds were 2.
    assert figures["lockstep_movers20_steps_per_s"] > 0 and figures["core_movers20_steps_per_s"] > 0
    assert 0 < figures["movers20_share_of_static"] < 10
    # Meshes beside the same boxes (the >= 0.7 goal, likewise, is the bench's).
    assert figures["mesh_triangles"] > 10000 and figures["mesh_walls_triangles"] > figures["mesh_triangles"]
    assert 0 < figures["meshes_share_of_boxes"] < 10 and 0 < figures["mesh_walls_share_of_boxes"] < 10
    assert figures["core_meshes_steps_per_s"] > 0
    assert figures["lockstep_cloud_state_steps_per_s"] > 0 and figures["core_cloud_state_steps_per_s"] > 0
    assert 0 < figures["map_f1_movers10"] <= 1 and figures["map_precision_movers10"] <= figures["map_precision"]
    learner = figures["learner"]
    assert learner["matmul_gflops"] > 0 and learner["torch_threads"] == 1
    configured, large = learner["updates_configured"], learner["updates_256x256_batch256"]
    shipped = resolve_config({})
    assert (configured["hidden"], configured["batch"]) == (shipped.hidden, shipped.batch_size)
    # The multiply-adds of a layer of m x n weights on a batch of b: m n b, forward and backward alike.
    scale = 256 ** 3 / (shipped.hidden[0] ** 2 * shipped.batch_size)
    for algorithm in ("sac", "td3", "ddpg"):
        ratio = large[algorithm]["mflop_per_update"] / configured[algorithm]["mflop_per_update"]
        assert 0.75 * scale < ratio <= scale  # the input and output layers scale less than the square one
        assert 0 < large[algorithm]["share_of_matmul"]
