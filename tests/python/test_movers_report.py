"""A grid among moving obstacles, without training: its recipe (combinations, test and validation worlds), its
status, and its report's section among movers with the verdict on the thesis's claim against A*+DWA."""
import os
import re

import pytest

from drl_nav.analysis.movers import against_baseline, verdict
from drl_nav.analysis.report import report
from drl_nav.common.config import ConfigError
from drl_nav.common.names import BASELINE, TRACKED_BASELINE
from drl_nav.experiments import status as st
from drl_nav.experiments.recipes import load_recipe
from grid_runs import make_run, write_evaluations

REPO = os.path.join(os.path.dirname(__file__), "..", "..")
WORLDS = ("sparse_dynamic", "crowd", "sparse", "cluttered")


def test_the_dynamic_recipe_names_its_combinations_and_worlds(tmp_path):
    r = load_recipe(os.path.join(REPO, "config", "grids", "dynamic.yaml"))
    assert r.grid() == [("sac", "dense"), ("td3", "dense"), ("ddpg", "dense"), ("sac", "sparse"), ("sac", "slam")]
    assert r.test_worlds == list(WORLDS) + ["corridors"]
    assert r.validation_worlds == ["validation_dynamic", "validation_crowd"]
    assert r.world == "train_dynamic"
    grids = tmp_path / "config" / "grids"
    grids.mkdir(parents=True)
    for text, said in (("combinations: [sac-dense, ppo-dense]\n", "combinations: 'ppo-dense' is not algorithm-reward"),
                       ("test_worlds: [sparse, validation]\nvalidation_worlds: [validation]\n",
                        "test_worlds and validation_worlds share validation"),
                       ("test_worlds: [sparse, validation@1000]\nvalidation_worlds: [validation]\n",
                        "test_worlds and validation_worlds share validation"),
                       ("test_worlds: [atlantis]\n", "test_worlds: atlantis (no worlds/<world>.episodes.yaml)"),
                       ("report:\n  movers_from: [nowhere]\n", "report names the grid 'nowhere', but ")):
        (grids / "bad.yaml").write_text(text)
        with pytest.raises(ConfigError, match=re.escape(said)):
            load_recipe(str(grids / "bad.yaml"))


def test_status_lists_the_combinations_and_every_test_world(tmp_path):
    make_run(tmp_path, "sac", "sparse", 0, (50, 40, 60, 55), picked=(110000, 0.9), worlds=WORLDS)
    text = st.status(str(tmp_path), ["sac"], ["dense"], [0], 110000, combinations=[("sac", "sparse")],
                     worlds=WORLDS, validation_worlds=("validation_dynamic",))
    assert "| Run | Trained | Validation | Sparse_dynamic | Crowd | Sparse | Cluttered |" in text
    assert "| sac_sparse_s0 | 110000/110000 | picked 110k (90 %) | 50/64 | 40/64 | 60/64 | 55/64 |" in text
    assert "sac_dense_s0" not in text


@pytest.mark.parametrize("sac_goals, said", [((60, 61, 62), "the claim is **confirmed** here"),
                                             ((40, 42, 41), "the claim is **refuted** here"),
                                             ((30, 64, 50), "the claim is **not shown (the interval includes 0)**")])
def test_the_report_among_movers_judges_the_claim_for_sac_dense_against_the_baseline(tmp_path, sac_goals, said):
    for seed, g in enumerate(sac_goals):
        make_run(tmp_path, "sac", "dense", seed, (g, g - 10, 64, 60), picked=(110000, 0.9), worlds=WORLDS)
        make_run(tmp_path, "td3", "dense", seed, (45, 35, 64, 58), picked=(110000, 0.9), worlds=WORLDS)
    write_evaluations(tmp_path / BASELINE, (50, 40, 64, 62), (1.0, 6.0), WORLDS)
    text = report(str(tmp_path), str(tmp_path / "r.md"), title="Among movers", worlds=WORLDS)
    for world in ("Sparse_dynamic", "Crowd", "Sparse world (thesis Table 4.2)", "Cluttered world (thesis Table 4.3)"):
        assert "## " + world in text
    assert "| Algorithm | Seeds | Collisions with movers | Collisions with the static world |" in text
    assert "### Among moving obstacles: learned policies against the classical planner" in text
    assert "- Sparse_dynamic: SAC-Dense %.1f/64 against A*+DWA 50/64" % (sum(sac_goals) / 3) in text
    assert said in text
    assert "The other combinations against A*+DWA there: TD3-Dense -5.0 ± 0.0" in text
    # The static worlds have no section among movers, and the runs table has a column per test world.
    assert text.count("Among the movers (mean over seeds") == 2
    assert "| Sparse_dynamic | Crowd | Sparse | Cluttered |" in text


def test_one_seed_leaves_the_claim_untested():
    assert verdict(*against_baseline([60], 50)) == "untested (one seed: no interval)"
    diff, half = against_baseline([60, 62], 50)
    assert diff == 11 and half > 0


def test_the_report_judges_the_claim_against_the_velocity_aware_baseline_too(tmp_path):
    for seed, g in enumerate((55, 56, 57)):
        make_run(tmp_path, "sac", "dense", seed, (g, g - 10, 64, 60), picked=(110000, 0.9), worlds=WORLDS)
    write_evaluations(tmp_path / BASELINE, (40, 20, 64, 62), (1.0, 6.0), WORLDS)
    write_evaluations(tmp_path / TRACKED_BASELINE, (60, 30, 64, 62), (1.0, 6.0), WORLDS)
    text = report(str(tmp_path), str(tmp_path / "r.md"), title="Among movers", worlds=WORLDS)
    assert "- Sparse_dynamic: SAC-Dense 56.0/64 against A*+DWA 40/64: +16.0" in text
    assert "- Sparse_dynamic: SAC-Dense 56.0/64 against A*+DWA tracked 60/64: -4.0" in text
    assert "| A*+DWA tracked |" in text  # a row of its own in the tables


def test_the_shipped_report_repeats_the_verdict_of_a_grid_among_movers(tmp_path):
    static, dynamic = tmp_path / "rest", tmp_path / "dynamic"
    for seed, g in enumerate((40, 42, 41)):
        make_run(static, "sac", "dense", seed, (64, 60), picked=(110000, 0.9))
        make_run(dynamic, "sac", "dense", seed, (g, g - 10, 64, 60), picked=(110000, 0.9), worlds=WORLDS)
    write_evaluations(static / BASELINE, (64, 62), (1.0, 6.0))
    write_evaluations(dynamic / BASELINE, (50, 40, 64, 62), (1.0, 6.0), WORLDS)
    text = report(str(static), str(tmp_path / "r.md"), root=str(tmp_path), movers_from=[(str(dynamic), WORLDS)])
    assert "### Among moving obstacles: learned policies against the classical planner (the runs in `dynamic/`)" \
        in text
    assert "- Sparse_dynamic: SAC-Dense 41.0/64 against A*+DWA 50/64: -9.0 ± 2.5: the claim is **refuted** here." \
        in text
    # Only the verdict: the other grid's tables stay in its own report.
    assert "Among the movers (mean over seeds" not in text and "## Sparse_dynamic" not in text
    # A grid not yet published leaves the section out rather than failing the report.
    assert "Among moving obstacles" not in report(str(static), str(tmp_path / "r2.md"),
                                                  movers_from=[(str(tmp_path / "none"), WORLDS)])


def test_the_shipped_recipe_names_the_dynamic_grid_for_the_verdict_among_movers():
    [(folder, worlds)] = load_recipe(os.path.join(REPO, "config", "grids", "rest.yaml")).report.movers_from
    assert folder.endswith(os.path.join("results", "grids", "dynamic")) and "crowd" in worlds
