"""The experiment grid's bookkeeping without training: which runs are done,
resume or fresh start, publish copies the small files, and the report's tables,
confidence intervals, thesis column, findings and figures from run folders."""
import csv
import json
import os
import shutil
import xml.etree.ElementTree as ET

import pytest
import yaml

from drl_nav import experiments as ex

REPO = os.path.join(os.path.dirname(__file__), "..", "..")


def make_run(root, algorithm, reward, seed, goals, jerk=(3.0, 80.0), steps=110000, wall=(600.0, 1500.0),
             success=(0.5, 0.95), picked=None, validation_worlds=(), evaluations=True):
    """picked: (steps, validation success) of the agent validate.launch picked; None: no validation.
    validation_worlds: the worlds whose per-world success columns validation.csv has (none: the one-world pick).
    evaluations: whether the test worlds' evaluations are written too."""
    d = root / ex.run_name(algorithm, reward, seed)
    d.mkdir(parents=True)
    (d / "config.yaml").write_text(yaml.safe_dump({"algorithm": algorithm, "reward": reward, "seed": seed,
                                                   "steps": steps, "hidden": [128, 128], "world": "train"}))
    with open(d / "evals.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["total_steps", "wall_s", "eval/success_rate"])
        w.writerow([steps // 2, wall[0], success[0]])
        w.writerow([steps, wall[1], success[1]])
    (d / "best.pt").write_bytes(b"x")
    if picked:
        (d / "selected.pt").write_bytes(b"x")
        with open(d / "validation.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["total_steps", "eval/success_rate"] + [v + "/success_rate" for v in validation_worlds] +
                       ["selected"])
            for at in (steps // 2, steps):
                rate = picked[1] if at == picked[0] else 0.1
                w.writerow([at, rate] + [rate] * len(validation_worlds) + [int(at == picked[0])])
    (d / "buffer.npz").write_bytes(b"big")
    if evaluations:
        write_evaluations(d, goals, jerk)
    return d


def write_evaluations(d, goals, jerk=(3.0, 80.0)):
    """eval_<world>.json of each test world, as experiments.evaluate writes them, with goals[i] of 64 goals."""
    d.mkdir(parents=True, exist_ok=True)
    for world, goal in zip(ex.WORLDS, goals):
        totals = {"episodes": 64, "goal": goal, "collision": 64 - goal, "timeout": 0, "success_rate": goal / 64,
                  "mean_steps": 150.0, "mean_path_length": 12.0, "mean_time": 15.0, "mean_linear_jerk": jerk[0],
                  "mean_angular_jerk": jerk[1], "mean_reward": 250.0}
        (d / ("eval_%s.json" % world)).write_text(json.dumps({"bags": [{"bag": "b", "episodes": [],
                                                                        "totals": totals}]}))


def test_finished_runs_are_skipped_and_unfinished_ones_resume(tmp_path):
    done = make_run(tmp_path, "sac", "dense", 0, (64, 50))
    assert ex.trained_steps(done) == 110000
    half = make_run(tmp_path, "td3", "dense", 0, (60, 40), steps=50000)
    (half / "checkpoint.pt").write_bytes(b"x")
    args = ex.train_command(str(half), "td3", "dense", 0, 110000, "train")
    assert "resume:=" + str(half) in args and "steps:=110000" in args
    # Killed before its first checkpoint: the trainer would refuse the non-empty folder.
    early = tmp_path / "ddpg_dense_s0"
    early.mkdir()
    (early / "episodes.csv").write_text("episode\n")
    args = ex.train_command(str(early), "ddpg", "dense", 0, 110000, "train")
    assert "run_dir:=" + str(early) in args and not early.exists()


def test_a_guided_grid_passes_its_guidance_always_and_its_rewards_to_new_runs_only(tmp_path):
    rewards = tmp_path / "rewards.yaml"
    args = ex.train_command(str(tmp_path / "sac_dense_s0"), "sac", "dense", 0, 110000, "train_doors", "path",
                            str(rewards))
    assert {"world:=train_doors", "guidance:=path", "rewards:=" + str(rewards)} <= set(args)
    half = make_run(tmp_path, "td3", "dense", 0, (60, 40), steps=50000)
    (half / "checkpoint.pt").write_bytes(b"x")
    args = ex.train_command(str(half), "td3", "dense", 0, 110000, "train_doors", "path", str(rewards))
    # The trainer refuses a resume in another world or guidance; the coefficients come from the run's config.yaml.
    assert "guidance:=path" in args and "resume:=" + str(half) in args
    assert not any(a.startswith("rewards:=") for a in args)


class FakeProcess:
    """Ends at its `polls`-th poll, when `finish` leaves on disk what the real process would have."""

    def __init__(self, polls, finish, exit_code=0):
        self.polls, self.finish, self.exit_code, self.returncode = polls, finish, exit_code, None

    def poll(self):
        self.polls -= 1
        if self.returncode is None and self.polls <= 0:
            self.finish()
            self.returncode = self.exit_code
        return self.returncode


def test_a_grid_evaluates_each_run_once_trained_one_beside_the_trainings(tmp_path, monkeypatch):
    monkeypatch.setattr(ex.time, "sleep", lambda s: None)
    runs = tmp_path / "runs"
    make_run(runs, "sac", "dense", 0, (64, 56), evaluations=False)  # trained before, never evaluated
    events, polls = [], {"sac_dense_s1": 2, "td3_dense_s0": 6, "td3_dense_s1": 9}

    def launch_training(args, out):
        name = os.path.basename(next(a for a in args if a.startswith("run_dir:="))[len("run_dir:="):])
        events.append(("train", name))

        def finish():
            algorithm, reward, seed = name.split("_")
            make_run(runs, algorithm, reward, int(seed[1:]), (60, 50), evaluations=False)
            events.append(("trained", name))
        return FakeProcess(polls[name], finish)

    def launch_evaluation(runs_dir, name, steps, out):
        assert (runs_dir, steps) == (str(runs), 110000)
        events.append(("evaluate", name))

        def finish():
            write_evaluations(runs / name, (63, 55))
            (runs / name / "selected.pt").write_bytes(b"x")
            events.append(("evaluated", name))
        return FakeProcess(3, finish, exit_code=1 if name == "td3_dense_s1" else 0)

    failed = ex.train(str(runs), ["sac", "td3"], ["dense"], [0, 1], 110000, jobs=2, evaluate_finished=True,
                      launch_training=launch_training, launch_evaluation=launch_evaluation)
    assert [e[1] for e in events if e[0] == "train"] == ["sac_dense_s1", "td3_dense_s0", "td3_dense_s1"]
    # The baseline and what was trained before are evaluated from the start; each run once its training ends.
    assert [e[1] for e in events if e[0] == "evaluate"] == ["astar_dwa", "sac_dense_s0", "sac_dense_s1",
                                                            "td3_dense_s0", "td3_dense_s1"]
    for name in polls:
        assert events.index(("trained", name)) < events.index(("evaluate", name))
    # One evaluation at a time while anything trains; two (jobs) at once after.
    in_flight, training, widest = 0, 0, {True: 0, False: 0}
    for kind, _ in events:
        training += {"train": 1, "trained": -1}.get(kind, 0)
        in_flight += {"evaluate": 1, "evaluated": -1}.get(kind, 0)
        widest[training > 0] = max(widest[training > 0], in_flight)
    assert widest == {True: 1, False: 2}
    # td3_dense_s1's evaluation left its files but exited non-zero: it is the one reported unfinished.
    assert failed == ["td3_dense_s1"]


def test_the_grid_logs_its_progress_and_when_its_training_would_end(monkeypatch, capsys):
    monkeypatch.setattr(ex.time, "monotonic", lambda: 4200.0)
    assert ex.progress((3600.0, 1000000), 1043200, 4050000, 3, 1, 4) == (4200.0, 1043200)
    # 3,006,800 steps left at 72 steps/s: 41,761 s.
    assert "grid: 1043200 of 4050000 steps trained (26 %); 72.0 steps/s over the last 10 min in 3 trainings, so " \
           "it ends in about 11 h 36 min; evaluations: 1 running, 4 waiting" in capsys.readouterr().out
    # A run resumed from its checkpoint drops the episodes it had logged after it: no rate, no end.
    ex.progress((3600.0, 1050000), 1043200, 4050000, 1, 0, 0)
    assert "1043200 of 4050000 steps trained (26 %); 0.0 steps/s over the last 10 min in 1 training; " \
           "evaluations: 0 running, 0 waiting" in capsys.readouterr().out


def test_publish_copies_the_small_files_of_finished_runs_only(tmp_path):
    runs, dest = tmp_path / "runs", tmp_path / "policies"
    make_run(runs, "sac", "dense", 0, (64, 50), picked=(55000, 0.9))
    make_run(runs, "td3", "slam", 0, (60, 40), steps=20000)
    ex.publish(str(runs), str(dest), 110000)
    assert sorted(os.listdir(dest)) == ["sac_dense_s0"]
    got = set(os.listdir(dest / "sac_dense_s0"))
    assert {"selected.pt", "validation.csv", "config.yaml", "evals.csv", "eval_sparse.json",
            "eval_cluttered.json"} <= got
    assert "buffer.npz" not in got and "best.pt" not in got
    make_run(runs, "sac", "dense", 1, (64, 50))  # trained before validation: its best.pt is the policy
    ex.publish(str(runs), str(dest), 110000)
    assert "best.pt" in os.listdir(dest / "sac_dense_s1") and "selected.pt" not in os.listdir(dest / "sac_dense_s1")


def test_an_evaluation_redone_after_a_resume_counts_once(tmp_path):
    d = make_run(tmp_path, "sac", "dense", 0, (64, 56))
    with open(d / "evals.csv", "a", newline="") as f:
        csv.writer(f).writerow([110000, 1400.0, 0.95])  # the final evaluation again, with the resumed wall time
    _, runs = ex.collect(str(tmp_path))
    assert [r["total_steps"] for r in ex.read_evals(str(d))] == ["55000", "110000"]
    assert runs[0]["wall_min"] == pytest.approx(1400.0 / 60)


def test_a_run_stopped_before_its_budget_reports_the_steps_it_trained(tmp_path):
    d = make_run(tmp_path, "sac", "dense", 0, (61, 58), steps=70000, picked=(70000, 0.97))
    config = yaml.safe_load((d / "config.yaml").read_text())
    (d / "config.yaml").write_text(yaml.safe_dump(dict(config, steps=110000)))  # Ctrl-C at 70,000 of 110,000
    table = ex.runs_table(ex.collect(str(tmp_path))[1])
    assert "| sac_dense_s0 | 70000 |" in table


def test_report_tables_hold_means_intervals_thesis_figures_and_findings(tmp_path):
    pol = tmp_path / "policies"
    for seed, goals in enumerate([(64, 58), (64, 56), (63, 57)]):
        make_run(pol, "sac", "dense", seed, goals, jerk=(2.0, 60.0))
    make_run(pol, "td3", "sparse", 0, (50, 20), jerk=(5.0, 150.0), success=(0.2, 0.6), picked=(55000, 0.8))
    base = pol / ex.BASELINE
    base.mkdir()
    for world, goal in zip(ex.WORLDS, (64, 62)):
        totals = {"episodes": 64, "goal": goal, "success_rate": goal / 64, "mean_steps": 120.0,
                  "mean_path_length": 11.0, "mean_time": 12.0, "mean_linear_jerk": 1.0, "mean_angular_jerk": 9.0,
                  "mean_reward": 300.0}
        (base / ("eval_%s.json" % world)).write_text(json.dumps({"bags": [{"totals": totals}]}))
    notes = tmp_path / "notes.md"
    notes.write_text("## Notes\nhand-written\n")
    out = tmp_path / "docs" / "results.md"
    text = ex.report(str(pol), str(out), str(notes))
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
    for key, _, _ in ex.METRICS:
        assert (tmp_path / "docs" / "results" / ("results_%s.png" % key)).stat().st_size > 1000
        assert "(results/results_%s.png)" % key in text


def test_a_thesis_figure_outside_our_interval_is_named_as_a_difference():
    rows = [{"label": "SAC-Dense", "goal": (61.33, 1.43)}, {"label": "TD3-Dense", "goal": (61.0, float("nan"))},
            {"label": "A*+DWA", "goal": (64.0, float("nan"))}]
    lines = ex.against_thesis(rows, "sparse")
    assert lines[0].endswith("at or above it in 1 of 2 (TD3-Dense 61.0 vs 58); below in 1 (SAC-Dense 61.3 vs 64).")
    assert "5 % level) for SAC-Dense (61.3 ± 1.4 vs 64); inside it (no evidence of a difference) for none." in lines[1]
    assert ex.against_thesis(rows[1:], "sparse")[1:] == []  # single runs make no interval
    assert ex.against_thesis(rows[2:], "sparse") == []


def test_rewards_are_ranked_per_algorithm_beside_the_thesis():
    nan = float("nan")
    rows = [{"label": "SAC-Dense", "goal": (50.0, nan)}, {"label": "SAC-Slam", "goal": (50.0, nan)},
            {"label": "SAC-Sparse", "goal": (10.0, nan)}, {"label": "TD3-Dense", "goal": (20.0, nan)},
            {"label": "TD3-Slam", "goal": (30.0, nan)}, {"label": "TD3-Sparse", "goal": (40.0, nan)},
            {"label": "DDPG-Dense", "goal": (60.0, nan)}]  # DDPG lacks two rewards: left out
    (line,) = ex.reward_ranking(rows, "sparse")
    assert "SAC Slam 50.0, Dense 50.0, Sparse 10.0 (thesis Dense 64, Sparse 63, Slam 63)" in line
    assert "TD3 Sparse 40.0, Slam 30.0, Dense 20.0 (thesis Sparse 63, Slam 63, Dense 58)" in line
    assert "DDPG" not in line
    # SAC's dense ties with its SLAM reward and counts; the thesis's dense leads for SAC only (sparse world).
    assert line.endswith("for 1 of 2 algorithms here, for 1 in the thesis.")
    assert ex.reward_ranking(rows[:2], "sparse") == []


def test_the_evaluated_agent_is_dated_by_the_validation_pick_or_the_trainers_rule(tmp_path):
    make_run(tmp_path, "sac", "dense", 0, (64, 50), success=(0.97, 0.9))
    make_run(tmp_path, "sac", "dense", 1, (64, 50), success=(0.95, 0.95))  # a tie: the later one is kept
    make_run(tmp_path, "sac", "dense", 2, (64, 50), success=(0.5, 0.95), picked=(55000, 0.9))
    _, runs = ex.collect(str(tmp_path))
    assert [(r["best_steps"], r["best_min"], r["picked_by"]) for r in runs] == [
        (55000, 10.0, "training world"), (110000, 25.0, "training world"), (55000, 10.0, "validation")]


def test_validation_picks_success_then_fewer_collisions_then_the_later_agent():
    from drl_nav.validate_node import pick

    rows = [{"total_steps": s, "eval/success_rate": g, "eval/collision_rate": c}
            for s, g, c in [(50000, 0.9, 0.1), (60000, 0.9, 0.0), (70000, 0.8, 0.0), (80000, 0.9, 0.0)]]
    assert pick(rows)["total_steps"] == 80000
    rows[3]["eval/collision_rate"] = 0.05
    assert pick(rows)["total_steps"] == 60000


def test_the_pick_pools_the_validation_worlds_and_refuses_stale_ones():
    from drl_nav.validate_node import StaleValidation, combine, parse_worlds, pick

    found = [(50000, "/r/evals/0050000.pt", "aa"), (60000, "/r/evals/0060000.pt", "bb")]

    def rows(successes, collisions, episodes, digests=("aa", "bb")):
        return [{"total_steps": s, "checkpoint": d, "episodes": episodes, "eval/success_rate": g,
                 "eval/collision_rate": c, "eval/mean_return": 100 * g, "eval/mean_steps": 200.0}
                for s, d, g, c in zip((50000, 60000), digests, successes, collisions)]

    # 60k leads in the cluttered world and loses more in the open one: pooled, 50k is the better driver.
    per_world = {"validation": rows((0.90, 0.97), (0.1, 0.03), 32), "validation_open": rows((1.0, 0.8), (0, 0.2), 32)}
    combined = combine(found, per_world)
    assert [round(r["eval/success_rate"], 4) for r in combined] == [0.95, 0.885]
    assert combined[1]["validation/success_rate"] == 0.97 and combined[1]["validation_open/success_rate"] == 0.8
    assert pick(combined)["path"] == "/r/evals/0050000.pt"
    # Unequal episode counts weigh each world by its episodes.
    per_world["validation_open"] = rows((1.0, 0.8), (0, 0.2), 96)
    assert round(combine(found, per_world)[0]["eval/success_rate"], 4) == 0.975
    with pytest.raises(StaleValidation, match="validation_open"):
        combine(found, dict(per_world, validation_open=rows((1, 1), (0, 0), 32, digests=("aa", "cc"))))
    with pytest.raises(StaleValidation, match="validation"):
        combine(found, {"validation": rows((1, 1), (0, 0), 32)[:1]})  # a candidate kept since
    assert parse_worlds("validation, validation_open") == ("validation", "validation_open")
    with pytest.raises(ValueError, match="distinct world names"):
        parse_worlds("validation validation")


def test_the_report_says_which_worlds_picked(tmp_path):
    one = tmp_path / "one"
    make_run(one, "sac", "dense", 0, (64, 58), picked=(55000, 0.9))
    assert "best success on the 32 episodes of the `validation` world (`validate.launch`)" in \
        ex.report(str(one), str(tmp_path / "one.md"))
    two = tmp_path / "two"
    make_run(two, "sac", "dense", 0, (64, 58), picked=(55000, 0.9), validation_worlds=("validation", "validation_open"))
    text = ex.report(str(two), str(tmp_path / "two.md"))
    assert "best success on the `validation` and `validation_open` worlds, pooled (32 episodes per world) " \
           "(`validate.launch`)" in text
    assert "| validation (90 %) |" in text


def test_smoothness_is_judged_among_the_policies_that_reach_their_goals(tmp_path):
    pol = tmp_path / "policies"
    make_run(pol, "sac", "dense", 0, (64, 58), jerk=(2.0, 60.0))
    make_run(pol, "td3", "sparse", 0, (50, 40), jerk=(5.0, 150.0))
    make_run(pol, "ddpg", "sparse", 0, (5, 0), jerk=(1.0, 20.0))  # turns on the spot, seldom arrives
    text = ex.report(str(pol), str(tmp_path / "results.md"))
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
    _, runs = ex.collect(str(pol))
    assert ex.best_run(runs) == "sac_dense_s1"
    assert ex.best_run(runs, "DDPG-Dense") is None
    # The committed policies and the launch file's default agree.
    _, committed = ex.collect(os.path.join(REPO, "policies"))
    default = ET.parse(os.path.join(REPO, "launch", "evaluate.launch")).find("arg[@name='policy']").get("default")
    assert default == "$(find drl_nav)/policies/" + ex.best_run(committed)


def test_one_combination_makes_no_claim_about_the_smoothest(tmp_path):
    make_run(tmp_path / "policies", "sac", "dense", 0, (64, 58))
    text = ex.report(str(tmp_path / "policies"), str(tmp_path / "results.md"))
    assert "Sparse: one learned combination evaluated so far" in text and "smoothest" not in text


def test_a_pilot_report_keeps_its_title_and_names_no_demo_policy(tmp_path):
    make_run(tmp_path / "pilot", "sac", "dense", 1, (64, 48))
    grid = ex.report(str(tmp_path / "pilot"), str(tmp_path / "grid.md"))
    assert "`make demo` and `evaluate.launch` use sac_dense_s1" in grid and "Generated by `make results`" in grid
    text = ex.report(str(tmp_path / "pilot"), str(tmp_path / "pilot.md"), title="Pilot: smoother dense reward")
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
    text = ex.report(str(pol), str(tmp_path / "results.md"), shipped_rewards=shipped)
    method = text.split("## How the runs were trained")[1].split("## Runs")[0]
    assert "2 runs, each with training world `train_doors_near`, 150,000 environment steps, hidden layers " \
           "128 × 128." in method
    assert "a point on the global plan" in method and "as in the thesis" not in method
    assert "except `dense/smooth` 0.5 (`config/rewards.yaml`: 0.05)." in method
    assert "Not the same" not in method
    make_run(pol, "td3", "sparse", 0, (50, 20))  # the thesis's way: the true goal, 110,000 steps, no rewards saved
    method = ex.report(str(pol), str(tmp_path / "results.md"), shipped_rewards=shipped).split(
        "## How the runs were trained")[1].split("## Runs")[0]
    assert "3 runs, each with hidden layers 128 × 128. Reward coefficients the runs share:" in method
    assert "Not the same in every run: " in method and "`guidance` (direct in 1, path in 2);" in method
    assert "`rewards/dense/smooth` (0.5 in 2, none in 1)" in method
    assert "`steps` (110000 in 1, 150000 in 2)" in method and "`world` (train in 1, train_doors_near in 2)" in method
    # A run trained on the true goal and evaluated guided is told apart from one guided in training too.
    for name in ("sac_dense_s0", "sac_dense_s1"):
        cfg = yaml.safe_load((pol / name / "config.yaml").read_text())
        cfg.pop("guidance")
        (pol / name / "config.yaml").write_text(yaml.safe_dump(cfg))
    shutil.rmtree(pol / "td3_sparse_s0")
    summary = json.loads((pol / "sac_dense_s0" / "eval_sparse.json").read_text())
    for name in ("sac_dense_s0", "sac_dense_s1"):
        (pol / name / "eval_sparse.json").write_text(json.dumps(dict(summary, guidance="path")))
    method = ex.report(str(pol), str(tmp_path / "results.md")).split("## How the runs were trained")[1]
    assert "trained with the true goal in the state, as in the thesis, and were evaluated with a point on the " \
           "global plan" in method and "Reward coefficients" not in method


def test_a_second_grid_is_set_beside_with_the_difference_of_means(tmp_path):
    for seed, (ours, theirs) in enumerate([((64, 59), (61, 56)), ((63, 57), (62, 47)), ((64, 54), (61, 31))]):
        make_run(tmp_path / "policies", "sac", "dense", seed, ours)
        make_run(tmp_path / "policies_thesis_method", "sac", "dense", seed, theirs)
    make_run(tmp_path / "policies_thesis_method", "td3", "slam", 0, (47, 14))
    text = ex.report(str(tmp_path / "policies"), str(tmp_path / "results.md"),
                     compare=str(tmp_path / "policies_thesis_method"))
    beside = text.split("## Beside the grid in `policies_thesis_method/`")[1].split("## How the episodes end")[0]
    sparse, cluttered = beside.split("**Sparse**")[1].split("**Cluttered**")
    assert "| Algorithm | Thesis | `policies/` | `policies_thesis_method/` | Difference (95 % CI) |" in sparse
    # Equal spreads, n = 3 on both sides: Welch's t has 4 degrees of freedom (2.776), se = sqrt(2/9).
    assert "| SAC-Dense | 64/64 | 63.67 ± 1.43 (64, 63, 64) | 61.33 ± 1.43 (61, 62, 61) | +2.33 ± 1.31 |" in sparse
    assert "| TD3-Slam | 63/64 | — | 47.00 (47) | — |" in sparse
    assert "| SAC-Dense | 56/64 | 56.67 ± 6.25 (59, 57, 54) | 44.67 ± 31.46 (56, 47, 31) | +12.00 ± 29.9" \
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
    assert "## Beside" not in ex.report(str(tmp_path / "policies"), str(tmp_path / "alone.md"))


def test_status_tells_how_far_each_run_has_got(tmp_path):
    from drl_nav import validate_node as vn

    make_run(tmp_path, "sac", "dense", 0, (64, 59), picked=(110000, 0.97))
    half = make_run(tmp_path, "td3", "dense", 0, (0, 0))
    for world in ex.WORLDS:
        os.remove(half / ("eval_%s.json" % world))
    (half / "evals").mkdir()
    for steps in (50000, 60000, 70000):
        (half / "evals" / ("%07d.pt" % steps)).write_bytes(b"x")
    row = {"total_steps": 50000, "eval/success_rate": 0.5, "eval/collision_rate": 0.0, "eval/mean_return": 1.0,
           "eval/mean_steps": 100.0, "episodes": 32, "checkpoint": "abc"}
    vn.write_world_results(str(half), "validation", [row, dict(row, total_steps=60000), dict(row, total_steps=70000)])
    vn.write_world_results(str(half), "validation_open", [row], partial=True)
    early = tmp_path / "ddpg_dense_s0"
    early.mkdir()
    (early / "episodes.csv").write_text("episode,total_steps\n0,120\n1,2345\n")
    text = ex.status(str(tmp_path), ["sac", "td3", "ddpg"], ["dense"], [0], 110000)
    assert "| sac_dense_s0 | 110000/110000 | picked 110k (97 %) | 64/64 | 59/64 |" in text
    assert "| td3_dense_s0 | 110000/110000 | validation 3/3, validation_open 1/3 | — | — |" in text
    assert "| ddpg_dense_s0 | 2345/110000 | — | — | — |" in text
    assert "| astar_dwa | — | — | — | — |" in text
    assert text.endswith("2 of 3 runs trained to 110000 steps, 1 validated, 1 of 4 (baseline included) evaluated on "
                         "both test worlds.")


def test_report_without_runs_says_so(tmp_path):
    (tmp_path / "policies").mkdir()
    text = ex.report(str(tmp_path / "policies"), str(tmp_path / "results.md"))
    assert text.count("No evaluations yet.") == 2


@pytest.mark.parametrize("name", ["train", "evaluate", "status", "publish", "report", "all"])
def test_every_subcommand_has_help(name, capsys):
    with pytest.raises(SystemExit) as e:
        ex.main([name, "--help"])
    assert e.value.code == 0 and "usage" in capsys.readouterr().out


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
    blocked, n = ex.goals_behind_walls(sdf, eps)
    assert n == 8 and blocked == {0, 5, 6, 7}
    assert ex.goals_behind_walls(sdf, eps, min_wall=20.0) == (set(), 8)


def test_successes_are_split_by_goals_behind_walls(tmp_path):
    pol = tmp_path / "policies"
    for seed, goals in enumerate([[0, 1, 2, 3], [1, 3]]):
        d = make_run(pol, "sac", "dense", seed, (4, len(goals)))
        summary = json.loads((d / "eval_cluttered.json").read_text())
        summary["bags"][0]["episodes"] = [{"index": i, "outcome": "goal" if i in goals else "timeout"}
                                          for i in range(4)]
        (d / "eval_cluttered.json").write_text(json.dumps(summary))
    make_run(pol, "td3", "dense", 0, (4, 2))  # its summaries keep no episodes
    cells, _ = ex.collect(str(pol))
    table = ex.behind_walls_table(cells, {"sparse": (set(), 4), "cluttered": ({0, 2}, 4)})
    lines = table.splitlines()
    assert lines[0] == "| Algorithm | Cluttered: goal behind a wall (of 2) | Cluttered: the others (of 2) |"
    assert "| SAC-Dense | 1.0 (2, 0) | 2.0 (2, 2) |" in lines
    assert "| TD3-Dense | — | — |" in lines
    assert lines[-1] == "Cluttered: 1 of 1 learned combinations reach a smaller share of the goals behind a wall " \
        "than of the others."
    assert ex.behind_walls_table(cells, {"sparse": (set(), 4)}) is None


def test_the_guided_rewards_are_the_shipped_ones_but_for_the_smoothness_weight():
    """config/rewards_guided.yaml is the second grid's, and pilots/doors_guided/rewards.yaml, which the grid's
    first runs were started with, says the same."""
    def load(*path):
        with open(os.path.join(REPO, *path)) as f:
            return yaml.safe_load(f)

    shipped, guided = load("config", "rewards.yaml"), load("config", "rewards_guided.yaml")
    assert guided == load("pilots", "doors_guided", "rewards.yaml")
    assert (shipped["dense"]["smooth"], guided["dense"]["smooth"]) == (0.05, 0.5)
    guided["dense"]["smooth"] = shipped["dense"]["smooth"]
    assert guided == shipped


def test_the_committed_results_are_what_the_committed_runs_give(tmp_path):
    """docs/results.md is make results' output for policies/ as committed: nothing typed by hand."""
    out = tmp_path / "docs" / "results.md"
    with open(os.path.join(REPO, "config", "rewards.yaml")) as f:
        shipped = yaml.safe_load(f)
    text = ex.report(os.path.join(REPO, "policies"), str(out), os.path.join(REPO, "docs", "results_notes.md"),
                     os.path.join(REPO, "worlds"), shipped_rewards=shipped)
    assert "## Goals behind a wall" in text
    with open(os.path.join(REPO, "docs", "results.md")) as f:
        assert f.read() == text, "run make results and commit docs/results.md"
