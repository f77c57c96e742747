"""The report from run folders: its tables, confidence intervals, thesis column, findings, the grid beside,
goals behind walls and figures; and that the committed report is what the committed runs give."""
import csv
import json
import os
import shutil
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import yaml

from drl_nav.analysis import collect, findings, heights, tables, walls
from drl_nav.analysis import report as rep
from drl_nav.analysis.compare import METRICS
from drl_nav.common import names
from drl_nav.common.rundir import RunDir
from drl_nav.experiments.recipes import load_recipe
from drl_nav.rl.rewards import load_config
from grid_runs import make_run

REPO = os.path.join(os.path.dirname(__file__), "..", "..")


def test_an_evaluation_redone_after_a_resume_counts_once(tmp_path):
    d = make_run(tmp_path, "sac", "dense", 0, (64, 56))
    with open(d / "evals.csv", "a", newline="") as f:
        csv.writer(f).writerow([110000, 1400.0, 0.95])  # the final evaluation again, with the resumed wall time
    _, runs = collect.collect(str(tmp_path))
    assert [r["total_steps"] for r in RunDir(str(d)).evals()] == ["55000", "110000"]
    assert runs[0]["wall_min"] == pytest.approx(1400.0 / 60)


def test_a_run_stopped_before_its_budget_reports_the_steps_it_trained(tmp_path):
    d = make_run(tmp_path, "sac", "dense", 0, (61, 58), steps=70000, picked=(70000, 0.97))
    config = yaml.safe_load((d / "config.yaml").read_text())
    (d / "config.yaml").write_text(yaml.safe_dump(dict(config, steps=110000)))  # Ctrl-C at 70,000 of 110,000
    table = tables.runs_table(collect.collect(str(tmp_path))[1])
    assert "| sac_dense_s0 | 70000 |" in table


def test_report_tables_hold_means_intervals_thesis_figures_and_findings(tmp_path):
    pol = tmp_path / "policies"
    for seed, goals in enumerate([(64, 58), (64, 56), (63, 57)]):
        make_run(pol, "sac", "dense", seed, goals, jerk=(2.0, 60.0))
    make_run(pol, "td3", "sparse", 0, (50, 20), jerk=(5.0, 150.0), success=(0.2, 0.6), picked=(55000, 0.8))
    base = pol / names.BASELINE
    base.mkdir()
    for world, goal in zip(names.WORLDS, (64, 62)):
        totals = {"episodes": 64, "goal": goal, "success_rate": goal / 64, "mean_steps": 120.0,
                  "mean_path_length": 11.0, "mean_time": 12.0, "mean_linear_jerk": 1.0, "mean_angular_jerk": 9.0,
                  "mean_reward": 300.0}
        (base / ("eval_%s.json" % world)).write_text(json.dumps({"bags": [{"totals": totals}]}))
    notes = tmp_path / "notes.md"
    notes.write_text("## Notes\nhand-written\n")
    out = tmp_path / "docs" / "results.md"
    text = rep.report(str(pol), str(out), str(notes))
    assert out.read_text() == text
    sparse = text.split("## Sparse world")[1].split("## Cluttered world")[0]
    cluttered = text.split("## Cluttered world")[1].split("## Runs")[0]
    # 64, 64, 63: mean 63.67, t(2) = 4.303, sd 0.577 -> half-width 1.43
    assert "| SAC-Dense | 3 | 63.67 ± 1.43 (64, 64, 63) |" in sparse and "| 64/64 |" in sparse
    assert "| TD3-Sparse | 1 | 50.00 (50) |" in sparse and "| 63/64 |" in sparse
    assert "| A*+DWA | 1 | 62.00 (62) |" in cluttered
    assert sparse.index("SAC-Dense") < sparse.index("TD3-Sparse") < sparse.index("A*+DWA")
    endings = text.split("## How the episodes end")[1].split("## Runs")[0]
    assert "| SAC-Dense | 63.7 / 0.3 / 0.0 | 57.0 / 7.0 / 0.0 |" in endings
    assert "| A*+DWA | — | — |" in endings  # its summaries here lack the outcome counts
    assert "| sac_dense_s1 | 110000 | 25.0 | 25.0 min (110k steps) | 95 % | 25.0 min (110k steps) | training world " \
           "| 64/64 | 56/64 |" in text
    assert "| td3_sparse_s0 | 110000 | 25.0 | never | 60 % | 10.0 min (55k steps) | validation (80 %) |" in text
    assert "SAC-Dense, sparse: 63.7/64 in the mean over 3 seeds (thesis 64/64): the goal is **not** met" in text
    assert "SAC-Dense, cluttered: 57.0/64 in the mean over 3 seeds (thesis 56/64): the goal is met" in text
    sparse_findings = text.split("- Sparse: highest success SAC-Dense")[1].split("- Sparse, classical")[0]
    assert sparse_findings.count("SAC-Dense is the smoothest holds.") == 2
    # 63.67 ± 1.43 holds 64; 57.0 ± 2.5 (58, 56, 57) holds 56 too; TD3-Sparse's single run makes no interval.
    assert "at or above it in 0 of 2; below in 2 (SAC-Dense 63.7 vs 64, TD3-Sparse 50.0 vs 63)." in sparse_findings
    assert "outside our 95 % interval (our mean differs from it at the 5 % level) for none; inside it (no evidence " \
           "of a difference) for SAC-Dense (63.7 ± 1.4 vs 64)." in sparse_findings
    cluttered_findings = text.split("- Cluttered: highest success")[1].split("- Cluttered, classical")[0]
    assert "at or above it in 1 of 2 (SAC-Dense 57.0 vs 56); below in 1 (TD3-Sparse 20.0 vs 40)." in cluttered_findings
    assert text.rstrip().endswith("hand-written")
    for key, _, _ in METRICS:
        if key == "mean_own_reward":  # these summaries are from before the evaluator summed it: no figure
            assert not (tmp_path / "docs" / "results" / ("results_%s.png" % key)).exists()
            assert "results_%s.png" % key not in text
            continue
        assert (tmp_path / "docs" / "results" / ("results_%s.png" % key)).stat().st_size > 1000
        assert "(results/results_%s.png)" % key in text


def test_a_thesis_figure_outside_our_interval_is_named_as_a_difference():
    rows = [{"label": "SAC-Dense", "goal": (61.33, 1.43)}, {"label": "TD3-Dense", "goal": (61.0, float("nan"))},
            {"label": "A*+DWA", "goal": (64.0, float("nan"))}]
    lines = findings.against_thesis(rows, "sparse")
    assert lines[0].endswith("at or above it in 1 of 2 (TD3-Dense 61.0 vs 58); below in 1 (SAC-Dense 61.3 vs 64).")
    assert "5 % level) for SAC-Dense (61.3 ± 1.4 vs 64); inside it (no evidence of a difference) for none." in lines[1]
    assert findings.against_thesis(rows[1:], "sparse")[1:] == []  # single runs make no interval
    assert findings.against_thesis(rows[2:], "sparse") == []


def test_rewards_are_ranked_per_algorithm_beside_the_thesis():
    nan = float("nan")
    rows = [{"label": "SAC-Dense", "goal": (50.0, nan)}, {"label": "SAC-Slam", "goal": (50.0, nan)},
            {"label": "SAC-Sparse", "goal": (10.0, nan)}, {"label": "TD3-Dense", "goal": (20.0, nan)},
            {"label": "TD3-Slam", "goal": (30.0, nan)}, {"label": "TD3-Sparse", "goal": (40.0, nan)},
            {"label": "DDPG-Dense", "goal": (60.0, nan)}]  # DDPG lacks two rewards: left out
    (line,) = findings.reward_ranking(rows, "sparse")
    assert "SAC Slam 50.0, Dense 50.0, Sparse 10.0 (thesis Dense 64, Sparse 63, Slam 63)" in line
    assert "TD3 Sparse 40.0, Slam 30.0, Dense 20.0 (thesis Sparse 63, Slam 63, Dense 58)" in line
    assert "DDPG" not in line
    # SAC's dense ties with its SLAM reward and counts; the thesis's dense leads for SAC only (sparse world).
    assert line.endswith("for 1 of 2 algorithms here, for 1 in the thesis.")
    assert findings.reward_ranking(rows[:2], "sparse") == []


def test_the_evaluated_agent_is_dated_by_the_validation_pick_or_the_trainers_rule(tmp_path):
    make_run(tmp_path, "sac", "dense", 0, (64, 50), success=(0.97, 0.9))
    make_run(tmp_path, "sac", "dense", 1, (64, 50), success=(0.95, 0.95))  # a tie: the later one is kept
    make_run(tmp_path, "sac", "dense", 2, (64, 50), success=(0.5, 0.95), picked=(55000, 0.9))
    _, runs = collect.collect(str(tmp_path))
    assert [(r["best_steps"], r["best_min"], r["picked_by"]) for r in runs] == [
        (55000, 10.0, "training world"), (110000, 25.0, "training world"), (55000, 10.0, "validation")]


def test_the_report_says_which_worlds_picked(tmp_path):
    one = tmp_path / "one"
    make_run(one, "sac", "dense", 0, (64, 58), picked=(55000, 0.9))
    assert "best success on the 32 episodes of the `validation` world (`validate.launch`)" in \
        rep.report(str(one), str(tmp_path / "one.md"))
    two = tmp_path / "two"
    make_run(two, "sac", "dense", 0, (64, 58), picked=(55000, 0.9), validation_worlds=("validation", "validation_open"))
    text = rep.report(str(two), str(tmp_path / "two.md"))
    assert "best success on the `validation` and `validation_open` worlds, pooled (32 episodes per world) " \
           "(`validate.launch`)" in text
    assert "| validation (90 %) |" in text


def test_smoothness_is_judged_among_the_policies_that_reach_their_goals(tmp_path):
    pol = tmp_path / "policies"
    make_run(pol, "sac", "dense", 0, (64, 58), jerk=(2.0, 60.0))
    make_run(pol, "td3", "sparse", 0, (50, 40), jerk=(5.0, 150.0))
    make_run(pol, "ddpg", "sparse", 0, (5, 0), jerk=(1.0, 20.0))  # turns on the spot, seldom arrives
    text = rep.report(str(pol), str(tmp_path / "results.md"))
    sparse = text.split("- Sparse: highest success SAC-Dense")[1].split("- Cluttered")[0]
    assert "among all learned combinations (3): lowest linear DDPG-Sparse" in sparse
    assert "smoothest does not hold." in sparse
    assert "among those with ≥ 50 % success (2): lowest linear SAC-Dense (2.00 m/s³), lowest angular SAC-Dense " \
           "(60.0 rad/s³): the thesis's claim that SAC-Dense is the smoothest holds." in sparse


def test_the_demo_ships_the_best_sac_dense_run(tmp_path):
    pol = tmp_path / "policies"
    make_run(pol, "sac", "dense", 0, (62, 50))
    make_run(pol, "sac", "dense", 1, (64, 48))
    make_run(pol, "sac", "dense", 2, (63, 49))  # ties seed 1 over both worlds, fewer in sparse
    make_run(pol, "td3", "dense", 0, (64, 60))
    _, runs = collect.collect(str(pol))
    assert collect.best_run(runs) == "sac_dense_s1"
    assert collect.best_run(runs, "DDPG-Dense") is None
    # The committed policies and the launch file's default agree.
    _, committed = collect.collect(os.path.join(REPO, "results", "grids", "rest"))
    default = ET.parse(os.path.join(REPO, "launch", "evaluate.launch")).find("arg[@name='policy']").get("default")
    assert default == "$(find drl_nav)/results/grids/rest/" + collect.best_run(committed)


def test_one_combination_makes_no_claim_about_the_smoothest(tmp_path):
    make_run(tmp_path / "policies", "sac", "dense", 0, (64, 58))
    text = rep.report(str(tmp_path / "policies"), str(tmp_path / "results.md"))
    assert "Sparse: one learned combination evaluated so far" in text
    # No verdict on the smoothest from one combination: the claim is untested.
    assert "the thesis's claim that SAC-Dense is the smoothest" not in text
    assert "- SAC-Dense is the smoothest: untested (fewer than two learned combinations" in text
    assert "- DRL beats the classical planner (SAC-Dense's successes minus A*+DWA's, 95 % interval over its seeds): " \
        "untested" in text


def test_a_pilot_report_keeps_its_title_and_names_no_demo_policy(tmp_path):
    make_run(tmp_path / "pilot", "sac", "dense", 1, (64, 48))
    grid = rep.report(str(tmp_path / "pilot"), str(tmp_path / "grid.md"))
    assert "`make demo` and `evaluate.launch` use sac_dense_s1" in grid and "Generated by `make results`" in grid
    text = rep.report(str(tmp_path / "pilot"), str(tmp_path / "pilot.md"), title="Pilot: smoother dense reward")
    assert text.startswith("# Pilot: smoother dense reward\n")
    assert "make demo" not in text and "make results" not in text
    assert "Generated by `rosrun drl_nav experiments report` from the committed run directories in `pilot/`" in text
    assert "| SAC-Dense | 1 | 64.00 (64) |" in text


def test_the_report_says_how_the_runs_were_trained_and_what_differs(tmp_path):
    pol = tmp_path / "policies"
    for seed in (0, 1):
        d = make_run(pol, "sac", "dense", seed, (64, 56), steps=150000)
        cfg = yaml.safe_load((d / "config.yaml").read_text())
        cfg.update(world="train_doors_near", guidance="path", rewards={"dense": {"smooth": 0.5, "goal": 200.0}})
        (d / "config.yaml").write_text(yaml.safe_dump(cfg))
    shipped = {"dense": {"smooth": 0.05, "goal": 200.0}}
    text = rep.report(str(pol), str(tmp_path / "results.md"), shipped_rewards=shipped)
    method = text.split("## How the runs were trained")[1].split("## Runs")[0]
    assert "2 runs, each with training world `train_doors_near`, 150,000 environment steps, hidden layers " \
           "128 × 128." in method
    assert "a point on the global plan" in method and "as in the thesis" not in method
    assert "except `dense/smooth` 0.5 (`config/rewards.yaml`: 0.05)." in method
    assert "Not the same" not in method and "previous action" not in method
    for seed in (0, 1):
        cfg = yaml.safe_load((pol / ("sac_dense_s%d" % seed) / "config.yaml").read_text())
        cfg.setdefault("env", {})["initial_action"] = "rest"
        (pol / ("sac_dense_s%d" % seed) / "config.yaml").write_text(yaml.safe_dump(cfg))
    method = rep.report(str(pol), str(tmp_path / "results.md"), shipped_rewards=shipped).split(
        "## How the runs were trained")[1].split("## Runs")[0]
    assert "Every episode starts with the state's previous action at (−1, 0)" in method
    make_run(pol, "td3", "sparse", 0, (50, 20))  # the thesis's way: the true goal, 110,000 steps, no rewards saved
    method = rep.report(str(pol), str(tmp_path / "results.md"), shipped_rewards=shipped).split(
        "## How the runs were trained")[1].split("## Runs")[0]
    assert "3 runs, each with hidden layers 128 × 128. Reward coefficients the runs share:" in method
    assert "Not the same in every run: " in method and "`guidance` (direct in 1, path in 2);" in method
    assert "`rewards/dense/smooth` (0.5 in 2, none in 1)" in method
    assert "`steps` (110000 in 1, 150000 in 2)" in method and "`world` (train in 1, train_doors_near in 2)" in method
    assert "`env/initial_action` (rest in 2, zero in 1)" in method  # a run from before the choice: zero
    # A run trained on the true goal and evaluated guided is told apart from one guided in training too.
    for name in ("sac_dense_s0", "sac_dense_s1"):
        cfg = yaml.safe_load((pol / name / "config.yaml").read_text())
        cfg.pop("guidance")
        (pol / name / "config.yaml").write_text(yaml.safe_dump(cfg))
    shutil.rmtree(pol / "td3_sparse_s0")
    summary = json.loads((pol / "sac_dense_s0" / "eval_sparse.json").read_text())
    for name in ("sac_dense_s0", "sac_dense_s1"):
        (pol / name / "eval_sparse.json").write_text(json.dumps(dict(summary, guidance="path")))
    method = rep.report(str(pol), str(tmp_path / "results.md")).split("## How the runs were trained")[1]
    assert "trained with the true goal in the state, as in the thesis, and were evaluated with a point on the " \
           "global plan" in method and "Reward coefficients" not in method


def test_a_second_grid_is_set_beside_with_the_difference_of_means(tmp_path):
    for seed, (ours, theirs) in enumerate([((64, 59), (61, 56)), ((63, 57), (62, 47)), ((64, 54), (61, 31))]):
        make_run(tmp_path / "policies", "sac", "dense", seed, ours)
        make_run(tmp_path / "policies_thesis_method", "sac", "dense", seed, theirs)
    make_run(tmp_path / "policies_thesis_method", "td3", "slam", 0, (47, 14))
    text = rep.report(str(tmp_path / "policies"), str(tmp_path / "results.md"),
                     compare=str(tmp_path / "policies_thesis_method"))
    beside = text.split("## Beside the grid in `policies_thesis_method/`")[1].split("## How the episodes end")[0]
    sparse, cluttered = beside.split("**Sparse**")[1].split("**Cluttered**")
    assert "| Algorithm | Thesis | `policies/` | `policies_thesis_method/` | Difference (95 % CI) |" in sparse
    # Equal spreads, n = 3 on both sides: Welch's t has 4 degrees of freedom (2.776), se = sqrt(2/9).
    assert "| SAC-Dense | 64/64 | 63.67 ± 1.43 (64, 63, 64) | 61.33 ± 1.43 (61, 62, 61) | +2.33 ± 1.31 |" in sparse
    assert "| TD3-Slam | 63/64 | — | 47.00 (47) | — |" in sparse
    assert "| SAC-Dense | 56/64 | 56.67 ± 6.25 (59, 57, 54) | 44.67 ± 31.45 (56, 47, 31) | +12.00 ± 29.9" \
        in cluttered
    said = text.split("## What the numbers say")[1]
    assert "- Sparse, against `policies_thesis_method/` (difference of mean successes): more in 1 (SAC-Dense +2.3), " \
           "fewer in 0, as many in 0; the difference's 95 % interval excludes 0 for SAC-Dense (+2.3 ± 1.3)." in said
    # +12 ± 29.9 in cluttered; TD3-Slam, in one grid only, is left out.
    assert "- Cluttered, against `policies_thesis_method/` (difference of mean successes): more in 1 (SAC-Dense " \
           "+12.0), fewer in 0, as many in 0; the difference's 95 % interval excludes 0 for none." in said
    # The figures are this grid's, whatever the folder beside is called.
    figures = text.split("## Figures")[1].split("## What the numbers say")[0]
    assert "![results_success_rate.png](results/results_success_rate.png)" in figures
    assert "policies_thesis_method" not in figures
    assert "## Beside" not in rep.report(str(tmp_path / "policies"), str(tmp_path / "alone.md"))


def test_each_grid_beside_gets_its_own_section_and_finding(tmp_path):
    for seed in range(3):
        make_run(tmp_path / "policies", "sac", "dense", seed, (64, 58))
        make_run(tmp_path / "policies_thesis_method", "sac", "dense", seed, (61 + seed % 2, 44 + seed))
        make_run(tmp_path / "policies_initial_zero", "sac", "dense", seed, (64, 57 + seed % 2))
    text = rep.report(str(tmp_path / "policies"), str(tmp_path / "results.md"),
                          compare=[str(tmp_path / "policies_thesis_method"), str(tmp_path / "policies_initial_zero")])
    first = text.index("## Beside the grid in `policies_thesis_method/`")
    second = text.index("## Beside the grid in `policies_initial_zero/`")
    assert first < second < text.index("## How the episodes end")
    # One side without spread: Welch's t keeps the other side's 2 degrees of freedom (4.303 × 0.333).
    assert "| SAC-Dense | 56/64 | 58.00 ± 0.00 (58, 58, 58) | 57.33 ± 1.43 (57, 58, 57) | +0.67 ± 1.43 |" \
        in text[second:]
    said = text.split("## What the numbers say")[1]
    assert "- Cluttered, against `policies_thesis_method/` (difference of mean successes): more in 1 (SAC-Dense " \
           "+13.0), fewer in 0, as many in 0; the difference's 95 % interval excludes 0 for SAC-Dense" in said
    assert "- Cluttered, against `policies_initial_zero/` (difference of mean successes): more in 1 (SAC-Dense " \
           "+0.7), fewer in 0, as many in 0; the difference's 95 % interval excludes 0 for none." in said
    assert text.count("## Beside the grid in") == 2


def test_worlds_both_grids_were_evaluated_in_join_the_comparison(tmp_path):
    """The shipped runs evaluated perturbed (make retrain-randomised's last step) beside the randomised grid: the
    perturbed worlds are not the shipped report's test worlds, but both grids have them, so they are compared."""
    from grid_runs import write_evaluations
    perturbed = ("sparse+perturb", "cluttered+perturb")
    for seed in range(3):
        make_run(tmp_path / "policies", "sac", "dense", seed, (64, 58))
        write_evaluations(tmp_path / "policies" / ("sac_dense_s%d" % seed), (50 + seed, 40), worlds=perturbed)
        make_run(tmp_path / "policies_randomised", "sac", "dense", seed, (63, 56, 60, 50 + seed),
                 worlds=("sparse", "cluttered") + perturbed)
        make_run(tmp_path / "policies_thesis_method", "sac", "dense", seed, (61, 44))
    text = rep.report(str(tmp_path / "policies"), str(tmp_path / "results.md"),
                      compare=[str(tmp_path / "policies_thesis_method"), str(tmp_path / "policies_randomised"),
                               str(tmp_path / "not_yet_published")])
    randomised = text.split("## Beside the grid in `policies_randomised/`")[1].split("## How the episodes end")[0]
    assert randomised.index("**Sparse**") < randomised.index("**Cluttered**") < randomised.index(
        "**Sparse+perturb**") < randomised.index("**Cluttered+perturb**")
    assert "| SAC-Dense | — | 51.00 ± 2.48 (50, 51, 52) | 60.00 ± 0.00 (60, 60, 60) | -9.00 ± 2.48 |" in randomised
    # The thesis-method grid was not evaluated perturbed; the shipped report's own sections stay its test worlds.
    thesis = text.split("## Beside the grid in `policies_thesis_method/`")[1].split("## Beside")[0]
    assert "perturb" not in thesis and "## Sparse+perturb" not in text
    assert text.count("## Beside the grid in") == 2


def test_a_perturbed_world_has_its_worlds_walls_in_the_report(tmp_path):
    worlds = ("sparse", "cluttered", "cluttered+perturb")
    for seed in range(2):
        make_run(tmp_path / "policies", "sac", "dense", seed, (64, 58, 50), worlds=worlds)
    text = rep.report(str(tmp_path / "policies"), str(tmp_path / "results.md"), worlds_dir=os.path.join(REPO, "worlds"),
                      worlds=worlds)
    header = text.split("## Goals behind a wall")[1].split("| Algorithm |")[1].split("\n")[0]
    assert "Cluttered: goal behind a wall (of 30)" in header and "Cluttered+perturb: goal behind a wall (of 30)" \
        in header


def test_a_report_on_validation_worlds_counts_their_32_episodes(tmp_path):
    # A pilot is scored on validation worlds, which hold 32 episodes: its report said "9/64" for 9 of 32, and
    # A*+DWA's line "27/64". A step limit ("@1000") runs the same 32 episodes.
    from grid_runs import write_evaluations
    worlds = ("validation_corridors", "validation_traps@1000")
    for seed, goals in enumerate(((9, 5), (3, 6))):
        make_run(tmp_path / "policies", "sac", "dense", seed, goals, worlds=worlds)
    write_evaluations(tmp_path / "policies" / names.BASELINE, (27, 23), worlds=worlds)
    text = rep.report(str(tmp_path / "policies"), str(tmp_path / "results.md"), title="Pilot", worlds=worlds)
    assert "64" not in text.split("## Figures")[0]
    assert "| Algorithm | Seeds | Successful episodes (of 32) | Success rate (%) |" in text
    assert "| SAC-Dense | 2 | 6.00 ± 38.12 (9, 3) | 18.75 ± 119.12 |" in text
    assert "means over all 32 episodes of a run" in text and "Episodes of 32 per world" in text
    runs = text.split("## Runs")[1].split("\n\n")[1]
    assert "| 9/32 | 5/32 |" in runs and "| 3/32 | 6/32 |" in runs
    assert "- Validation_corridors, classical A*+DWA: 27/32," in text
    assert "- Validation_traps@1000, classical A*+DWA: 23/32," in text


def test_report_without_runs_says_so(tmp_path):
    (tmp_path / "policies").mkdir()
    text = rep.report(str(tmp_path / "policies"), str(tmp_path / "results.md"))
    assert text.count("No evaluations yet.") == 2


def write_walled_world(tmp_path, episodes):
    """A 4.5 m wall along y = 0 from x = -5 to -0.5 and one from 0.5 to 5 (a 1 m door at x = 0), a 1 m
    block at (3, 3), and a 10 m wall along x = 6 (a box turned by 90 degrees)."""
    def box(name, x, y, yaw, sx):
        return ("<model name='%s'><pose>%g %g 0 0 0 %g</pose><link name='l'><collision name='c'><geometry>"
                "<box><size>%g 0.2 1</size></box></geometry></collision></link></model>" % (name, x, y, yaw, sx))

    sdf = tmp_path / "w.sdf"
    sdf.write_text("<sdf version='1.6'><world name='w'>%s</world></sdf>" % "".join(
        [box("west", -2.75, 0, 0, 4.5), box("east", 2.75, 0, 0, 4.5), box("block", 3, 3, 0, 1.0),
         box("outer", 6, 0, 1.5708, 10.0)]))
    eps = tmp_path / "w.episodes.yaml"
    eps.write_text(yaml.safe_dump([{"start": list(s), "goal": list(g)} for s, g in episodes]))
    return str(sdf), str(eps)


def test_a_goal_is_behind_a_wall_when_the_straight_line_crosses_one(tmp_path):
    sdf, eps = write_walled_world(tmp_path, [
        ([-3, -2, 0], [-3, 2]),     # straight through the west wall
        ([0, -2, 0], [0, 2]),       # through the door
        ([2, 2, 0], [4, 4]),        # through the 1 m block only: not a wall
        ([-3, -2, 0], [-3, -0.2]),  # ends 0.1 m short of the wall
        ([-6, 0, 0], [-5.05, 0]),   # along the wall's axis, stopping short of its end
        ([-6, 0, 0], [-4.9, 0]),    # along its axis, into its end
        ([5, -3, 0], [7, -3]),      # through the turned outer wall
        ([1, -1, 0], [5.5, 1]),     # diagonally across the east wall
    ])
    blocked, n = walls.goals_behind_walls(sdf, eps)
    assert n == 8 and blocked == {0, 5, 6, 7}
    assert walls.goals_behind_walls(sdf, eps, min_wall=20.0) == (set(), 8)


def test_successes_are_split_by_goals_behind_walls(tmp_path):
    pol = tmp_path / "policies"
    for seed, goals in enumerate([[0, 1, 2, 3], [1, 3]]):
        d = make_run(pol, "sac", "dense", seed, (4, len(goals)))
        summary = json.loads((d / "eval_cluttered.json").read_text())
        summary["bags"][0]["episodes"] = [{"index": i, "outcome": "goal" if i in goals else "timeout"}
                                          for i in range(4)]
        (d / "eval_cluttered.json").write_text(json.dumps(summary))
    make_run(pol, "td3", "dense", 0, (4, 2))  # its summaries keep no episodes
    cells, _ = collect.collect(str(pol))
    table = walls.behind_walls_table(cells, {"sparse": (set(), 4), "cluttered": ({0, 2}, 4)})
    lines = table.splitlines()
    assert lines[0] == "| Algorithm | Cluttered: goal behind a wall (of 2) | Cluttered: the others (of 2) |"
    assert "| SAC-Dense | 1.0 (2, 0) | 2.0 (2, 2) |" in lines
    assert "| TD3-Dense | — | — |" in lines
    assert lines[-1] == "Cluttered: 1 of 1 learned combinations reach a smaller share of the goals behind a wall " \
        "than of the others."
    assert walls.behind_walls_table(cells, {"sparse": (set(), 4)}) is None


def test_partitions_between_start_and_goal_are_counted_however_the_straight_line_runs(tmp_path):
    def box(name, x, y, yaw, sx, sy=0.2):
        return ("<model name='%s'><pose>%g %g 0 0 0 %g</pose><link name='l'><collision name='c'><geometry>"
                "<box><size>%g %g 1</size></box></geometry></collision></link></model>" % (name, x, y, yaw, sx, sy))

    # Partition 0 along y = 0 with a door at x = 0; partition 1 along x = 6 as boxes turned by 90 degrees, its
    # second segment given as a box long in y; a block named like neither.
    sdf = tmp_path / "w.sdf"
    sdf.write_text("<sdf version='1.6'><world name='w'>%s</world></sdf>" % "".join(
        [box("partition_0_a", -2.75, 0, 0, 4.5), box("partition_0_b", 2.75, 0, 0, 4.5),
         box("partition_1_a", 6, -3, 1.5708, 4.0), box("partition_1_b", 6, 3, 0, 0.2, 4.0),
         box("partitioned_block", 3, 3, 0, 1.0)]))
    eps = tmp_path / "w.episodes.yaml"
    eps.write_text(yaml.safe_dump([{"start": list(s), "goal": list(g)} for s, g in [
        ([-3, -2, 0], [-3, -1]),  # both below partition 0, left of partition 1
        ([0, -2, 0], [0, 2]),     # straight through partition 0's door: still beyond it
        ([-3, -2, 0], [8, 2]),    # across both
        ([8, -2, 0], [8, 2]),     # across partition 0 right of partition 1, beyond its walls' ends
        ([3, 3.5, 0], [3, 5]),    # around the block only
    ]]))
    assert walls.partitions_between(str(sdf), str(eps)) == [0, 1, 2, 1, 0]
    assert walls.partitions_between(str(sdf), str(eps), prefix="wall") is None
    # One partition of three segments (cluttered's partition_a, _b, _c) is one line.
    sdf.write_text("<sdf version='1.6'><world name='w'>%s</world></sdf>" % "".join(
        box("partition_" + k, x, 0, 0, 3.0) for k, x in (("a", -4), ("b", 0), ("c", 4))))
    assert walls.partitions_between(str(sdf), str(eps)) == [0, 1, 1, 1, 0]


def test_successes_are_split_by_partitions_crossed_for_each_grid_set_beside(tmp_path):
    cells = {}
    for folder, per_seed in (("here", [[0, 1, 2, 3], [1]]), ("there", [[0]])):
        pol = tmp_path / folder
        for seed, goals in enumerate(per_seed):
            d = make_run(pol, "sac", "dense", seed, (4, len(goals)))
            summary = json.loads((d / "eval_cluttered.json").read_text())
            summary["bags"][0]["episodes"] = [{"index": i, "outcome": "goal" if i in goals else "timeout"}
                                              for i in range(4)]
            (d / "eval_cluttered.json").write_text(json.dumps(summary))
        cells[folder], _ = collect.collect(str(pol))
    groups = [("", cells["here"]), (" (`there/`)", cells["there"])]
    lines = walls.beyond_partitions_table(groups, {"sparse": None, "cluttered": [0, 1, 1, 2]}).splitlines()
    assert lines[0] == "| Algorithm | Cluttered: 0 (of 1) | Cluttered: 1 (of 2) | Cluttered: 2 (of 1) |"
    assert lines[2:] == ["| SAC-Dense | 0.5 (1, 0) | 1.5 (2, 1) | 0.5 (1, 0) |",
                         "| SAC-Dense (`there/`) | 1.0 (1) | 0.0 (0) | 0.0 (0) |"]
    # A world whose episodes all stay on one side has nothing to split.
    assert walls.beyond_partitions_table(groups, {"cluttered": [0, 0, 0, 0]}) is None


def test_collisions_are_told_apart_by_the_height_of_what_they_hit(tmp_path):
    # A wall, a 0.2 m box under the scan plane and a table (its top 0.335-0.375 m over a leg): in the SDF as posed
    # models whose links are lifted, as make_worlds writes them.
    def model(name, parts):
        return "<model name='%s'><static>true</static><pose>0 0 0 0 0 0</pose><link name='link'>%s</link></model>" % (
            name, "".join("<collision name='%s'><pose>%s</pose><geometry>%s</geometry></collision>" % p for p in parts))
    sdf = tmp_path / "low_obstacles.sdf"
    sdf.write_text("<sdf version='1.6'><world name='w'>%s</world></sdf>" % "".join([
        model("wall", [("collision", "0 5 0.5 0 0 0", "<box><size>10 0.2 1</size></box>")]),
        model("low", [("collision", "2 0 0.1 0 0 0", "<box><size>0.5 0.5 0.2</size></box>")]),
        model("table", [("top", "-2 0 0.355 0 0 0", "<box><size>1.5 1 0.04</size></box>"),
                        ("leg_0", "-1.3 0.45 0.1675 0 0 0",
                         "<cylinder><radius>0.025</radius><length>0.335</length></cylinder>")])]))
    kinds = heights.obstacle_heights(str(sdf))
    assert kinds == {"wall::link::collision": heights.ACROSS, "low::link::collision": heights.BELOW,
                     "table::link::top": heights.ABOVE, "table::link::leg_0": heights.ACROSS}
    pol, other = tmp_path / "cloud", tmp_path / "rest"
    hits = {0: ["low::link::collision", "table::link::top"], 1: ["table::link::top", "wall::link::collision",
                                                                   "mover_3"]}
    for folder, seeds in ((pol, hits), (other, {0: ["low::link::collision"] * 3})):
        for seed, names_hit in seeds.items():
            d = make_run(folder, "sac", "dense", seed, (4, 4), worlds=("low_obstacles",))
            summary = json.loads((d / "eval_low_obstacles.json").read_text())
            summary["bags"][0]["episodes"] = [{"index": i, "outcome": "collision", "collision_with": n}
                                              for i, n in enumerate(names_hit)] + [
                {"index": 10, "outcome": "goal", "collision_with": ""}]
            (d / "eval_low_obstacles.json").write_text(json.dumps(summary))
    make_run(pol, "td3", "dense", 0, (4, 4), worlds=("low_obstacles",))  # kept no episodes: not counted
    cells, _ = collect.collect(str(pol), ["low_obstacles"])
    rest, _ = collect.collect(str(other), ["low_obstacles"])
    table = heights.collision_heights_table([("", cells), (" (rest)", rest)], {"low_obstacles": kinds,
                                                                              "sparse": {"w": heights.ACROSS}}, 64)
    lines = table.splitlines()
    assert lines[0] == "| Algorithm | Low_obstacles: below the scan plane | Low_obstacles: above the scan plane | " \
        "Low_obstacles: across the scan plane |"
    # A mover, not in the file, stands across the plane.
    assert "| SAC-Dense | 0.5 (1, 0) | 1.0 (1, 1) | 1.0 (0, 2) |" in lines
    assert "| SAC-Dense (rest) | 3.0 (3) | 0.0 (0) | 0.0 (0) |" in lines
    assert not any(line.startswith("| TD3-Dense") for line in lines)
    assert heights.collision_heights_table([("", cells)], {"sparse": {"w": heights.ACROSS}}, 64) is None


def test_the_committed_results_are_what_the_committed_runs_give(tmp_path):
    """docs/results.md, docs/results_thesis_method.md, docs/results_initial_zero.md, docs/results_dynamic.md,
    docs/results_randomised.md, docs/results_memory.md, docs/results_cloud.md and docs/results_memory_gamma.md are
    make results' output: each grid's recipe (config/grids/<grid>.yaml) reported from results/grids/<grid>/ as
    committed, nothing typed by hand."""
    for grid in ("rest", "thesis_method", "initial_zero", "dynamic", "randomised", "memory", "cloud", "memory_gamma"):
        recipe = load_recipe(os.path.join(REPO, "config", "grids", grid + ".yaml"))
        out = recipe.report.out
        text = rep.report(recipe.publish, str(tmp_path / os.path.basename(out)), recipe.report.notes,
                          os.path.join(REPO, "worlds"), recipe.report.title or None, load_config(),
                          recipe.report.compare, root=os.path.abspath(REPO), worlds=recipe.test_worlds,
                          movers_from=recipe.report.movers_from)
        assert "## Goals behind a wall" in text
        with open(out) as f:
            assert f.read() == text, "run make results and commit %s" % out


def test_each_claim_of_the_thesis_gets_a_verdict_with_its_number(tmp_path):
    pol = tmp_path / "policies"
    for seed, (dense, sparse, ddpg) in enumerate(zip(((60, 50), (61, 52), (62, 54)), ((40, 30), (42, 31), (41, 32)),
                                                     ((30, 10), (31, 12), (29, 11)))):
        make_run(pol, "sac", "dense", seed, dense, jerk=(2.0, 40.0))
        make_run(pol, "sac", "sparse", seed, sparse, jerk=(3.0, 60.0))
        make_run(pol, "ddpg", "dense", seed, ddpg, jerk=(4.0, 90.0))
    base = pol / names.BASELINE
    from grid_runs import write_evaluations
    write_evaluations(base, (58, 40), (1.0, 6.0))
    text = rep.report(str(pol), str(tmp_path / "r.md"), title="Claims")
    claims = text[text.index("### The thesis's claims"):]
    assert "- SAC-Dense succeeds most often: confirmed (sparse: SAC-Dense 61.0, the highest mean" in claims
    assert "- SAC-Dense is the smoothest: confirmed" in claims
    assert "competitive with the dense one (no algorithm's sparse runs behind its dense ones by an interval that " \
        "excludes 0): refuted (sparse minus dense successes: SAC sparse -20.0 ± " in claims
    assert "- DDPG fails with the dense reward (below half the goals in `cluttered`; the thesis 10/64): confirmed " \
        "(11.0/64)." in claims
    assert "sparse confirmed, +3.0 ± 2.5 against A*+DWA's 58; cluttered confirmed, +12.0 ± 5.0 against A*+DWA's 40" \
        in claims
    # Without the worlds' files there are no goals behind a wall to judge the local minima by.
    assert "- The dense reward escapes local minima: untested" in claims


def test_a_grid_that_met_corridors_is_judged_there_against_the_planner_and_for_the_local_minima(tmp_path):
    pol = tmp_path / "policies"
    worlds = ("sparse", "cluttered", "corridors")
    for seed, (dense, sparse) in enumerate(zip(((60, 50, 30), (61, 52, 33), (62, 54, 27)),
                                               ((40, 30, 10), (42, 31, 12), (41, 32, 11)))):
        make_run(pol, "sac", "dense", seed, dense, worlds=worlds)
        make_run(pol, "sac", "sparse", seed, sparse, worlds=worlds)
    from grid_runs import write_evaluations
    write_evaluations(pol / names.BASELINE, (58, 40, 49), worlds=worlds)
    text = rep.report(str(pol), str(tmp_path / "r.md"), title="Claims", worlds=list(worlds))
    claims = text[text.index("### The thesis's claims"):]
    assert "the planner and the local minima also on `corridors`, the thesis's third condition." in claims
    assert "corridors refuted, -19.0 ± 7.5 against A*+DWA's 49." in claims
    assert "; in `corridors`, all 64 of its episodes: against SAC-Sparse confirmed, +19.0 ± " in claims
    # Without corridors, the section is the thesis's two worlds alone.
    plain = rep.report(str(pol), str(tmp_path / "p.md"), title="Claims")
    assert "corridors" not in plain[plain.index("### The thesis's claims"):]


def test_the_top_view_draws_a_sphere_as_its_footprint(tmp_path):
    from drl_nav.analysis.figures import world_footprints

    world = tmp_path / "ball.sdf"
    world.write_text("<sdf version='1.6'><world name='w'><model name='b'><pose>1 2 0 0 0 0</pose><link name='l'>"
                     "<collision name='c'><geometry><sphere><radius>0.5</radius></sphere></geometry></collision>"
                     "</link></model></world></sdf>")
    assert world_footprints(str(world)) == [("cylinder", 1.0, 2.0, 0.0, (0.5,))]


def test_a_world_is_read_once_per_report_and_again_when_it_is_rewritten(tmp_path, monkeypatch):
    from drl_nav.analysis import figures

    runs = []
    real = figures.subprocess.run
    monkeypatch.setattr(figures.subprocess, "run", lambda cmd, **kw: runs.append(cmd) or real(cmd, **kw))
    world = tmp_path / "ball.sdf"
    sdf = ("<sdf version='1.6'><world name='w'><model name='b'><pose>1 2 0 0 0 0</pose><link name='l'>"
           "<collision name='c'><geometry><sphere><radius>%s</radius></sphere></geometry></collision>"
           "</link></model></world></sdf>")
    world.write_text(sdf % "0.5")
    first = figures.world_obstacles(str(world))
    first[0][0]["size"] = [9.0]  # a caller's change does not reach the next caller
    assert figures.world_footprints(str(world)) == [("cylinder", 1.0, 2.0, 0.0, (0.5,))]
    assert len(runs) == 1
    world.write_text(sdf % "0.75")
    assert figures.world_footprints(str(world)) == [("cylinder", 1.0, 2.0, 0.0, (0.75,))]
    assert len(runs) == 2


def test_the_top_view_reads_the_world_as_the_simulator_does_meshes_and_nested_models_too(tmp_path):
    from drl_nav.analysis.bags import Trajectory
    from drl_nav.analysis.figures import world_footprints, write_figures

    (tmp_path / "crate.obj").write_text("v 0 0 0\nv 1 0 0\nv 1 1 0.5\nv 0 1 0.5\nf 1 2 3\nf 1 3 4\n")
    world = tmp_path / "w.sdf"
    world.write_text(
        "<sdf version='1.6'><world name='w'>"
        "<model name='m'><static>true</static><pose>20 30 0 0 0 0</pose><link name='l'><collision name='c'>"
        "<geometry><mesh><uri>crate.obj</uri></mesh></geometry></collision></link>"
        "<model name='inner'><pose>1 0 0 0 0 1.5707963</pose><link name='l'><collision name='c'><geometry><box>"
        "<size>2 1 1</size></box></geometry></collision></link></model></model></world></sdf>")
    shapes = world_footprints(str(world))
    kinds = sorted(s[0] for s in shapes)
    assert kinds == ["box", "mesh"]
    box = next(s for s in shapes if s[0] == "box")
    assert box[1:4] == pytest.approx((21.0, 30.0, 1.5707963)) and box[4] == pytest.approx((2.0, 1.0))
    triangles = next(s for s in shapes if s[0] == "mesh")[4]
    assert len(triangles) == 2
    xs, ys = [t[k] for t in triangles for k in (0, 2, 4)], [t[k] for t in triangles for k in (1, 3, 5)]
    assert min(xs) == pytest.approx(20.0) and max(xs) == pytest.approx(21.0) and min(ys) == pytest.approx(30.0)
    # The top view frames that world (20 m away from the origin), not a fixed 20 m square about the origin.
    path = np.array([[19.0, 29.0], [22.0, 31.0]])
    summary = {"bag": "b", "episodes": [], "totals": {"mean_reward": 0.0}}
    written = write_figures([summary], str(tmp_path), [Trajectory(path, "goal", (19, 29), (22, 31), {})], str(world))
    assert str(tmp_path / "trajectories.png") in written
    bad = tmp_path / "bad.sdf"
    bad.write_text("<sdf version='1.6'><world name='w'>")
    with pytest.raises(OSError, match="bad.sdf"):
        world_footprints(str(bad))
