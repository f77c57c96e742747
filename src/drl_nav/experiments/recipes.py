"""A grid's recipe (config/grids/<grid>.yaml): what `make retrain*` trains and `make results` reports, in one
file instead of Makefile flags. Relative paths are the repository's: relative to the folder that holds config/."""
import dataclasses
import os
from typing import List

from drl_nav.common.config import ConfigError, choice, load_file
from drl_nav.common.names import ALGORITHMS, BASELINE, BASELINES, GUIDANCE, REWARDS, WORLDS
from drl_nav.common.paths import world_files, world_variant
from drl_nav.rl.validation import DEFAULT_WORLDS


@dataclasses.dataclass
class ReportRecipe:
    out: str = ""                   # the report's markdown; its figures go to a folder of the same name
    notes: str = ""                 # typed notes appended to it
    title: str = ""                 # a heading other than the shipped grid's (which names make demo's policy)
    compare: List[str] = dataclasses.field(default_factory=list)   # other grids, each set beside this one
    # Grids among movers whose verdict on the thesis's claim there (learned policies above the classical planner)
    # this report repeats: the shipped grid's report says where it is judged. Names in the file; load_recipe
    # makes each (publish folder, test worlds), what the report reads them with.
    movers_from: List[str] = dataclasses.field(default_factory=list)


@dataclasses.dataclass
class GridRecipe:
    algorithms: List[str] = dataclasses.field(default_factory=lambda: list(ALGORITHMS))
    rewards: List[str] = dataclasses.field(default_factory=lambda: list(REWARDS))
    # "algorithm-reward" pairs to train instead of every algorithm with every reward (each of them 3 seeds)
    combinations: List[str] = dataclasses.field(default_factory=list)
    seeds: List[int] = dataclasses.field(default_factory=lambda: [0, 1, 2])
    steps: int = 0                  # env steps per run; 0: config/train.yaml's
    jobs: int = 2                   # trainings and evaluations at once: at most one per core
    world: str = "train"            # the training world
    guidance: str = choice("direct", GUIDANCE)
    test_worlds: List[str] = dataclasses.field(default_factory=lambda: list(WORLDS))         # each run once
    validation_worlds: List[str] = dataclasses.field(default_factory=lambda: list(DEFAULT_WORLDS))  # the pick
    train_config: str = ""          # over config/train.yaml, for new runs
    rewards_config: str = ""        # over config/rewards.yaml, for new runs
    perturb: str = ""               # domain randomisation while training (train.launch perturb:=), every run
    # The baseline's costmap: from the planar scan (its own default), or from the projected cloud, which a grid of
    # cloud-state runs sets so that A*+DWA sees what they see (beside the scan grid's baseline: both costmaps).
    baseline_state_source: str = choice("scan", ("scan", "cloud"))
    # The classical planners evaluated beside the runs: astar_dwa, and where movers are, astar_dwa_tracked too.
    baselines: List[str] = dataclasses.field(default_factory=lambda: [BASELINE])
    runs: str = ""                  # where the runs train; default runs/<grid>
    publish: str = ""               # where finished runs are copied; default results/grids/<grid>
    report: ReportRecipe = dataclasses.field(default_factory=ReportRecipe)

    def validate(self):
        for name, given, known in (("algorithms", self.algorithms, ALGORITHMS), ("rewards", self.rewards, REWARDS)):
            unknown = [x for x in given if x not in known]
            if unknown or not given:
                return "%s: %s (choose from %s)" % (name, ", ".join(unknown) or "none", ", ".join(known))
        unknown = [b for b in self.baselines if b not in BASELINES]
        if unknown:
            return "baselines: %s (choose from %s)" % (", ".join(unknown), ", ".join(BASELINES))
        if self.steps < 0 or self.jobs < 1:
            return "need steps >= 0 and jobs >= 1"
        for pair in self.combinations:
            algorithm, _, reward = pair.partition("-")
            if algorithm not in ALGORITHMS or reward not in REWARDS:
                return "combinations: '%s' is not algorithm-reward (%s with %s)" % (
                    pair, "|".join(ALGORITHMS), "|".join(REWARDS))
        for name, worlds in (("test_worlds", self.test_worlds), ("validation_worlds", self.validation_worlds)):
            missing = [w for w in worlds if not os.path.exists(world_files(w)[1])]
            if missing or not worlds:
                return "%s: %s (no worlds/<world>.episodes.yaml)" % (name, ", ".join(missing) or "none given")
        if self.perturb and not os.path.exists(self.perturb):
            return "perturb: %s does not exist" % self.perturb
        # A variant or a step limit ("validation@1000") runs its world's episodes: the same world.
        shared = {world_variant(w)[0] for w in self.test_worlds} & {world_variant(w)[0] for w in self.validation_worlds}
        if shared:
            return "test_worlds and validation_worlds share %s: a world that picks a policy cannot test it" % (
                ", ".join(sorted(shared)))
        return None

    def grid(self):
        """The (algorithm, reward) pairs the grid trains."""
        if self.combinations:
            return [tuple(pair.split("-", 1)) for pair in self.combinations]
        return [(a, r) for a in self.algorithms for r in self.rewards]


def grid_root(path):
    """The repository a recipe belongs to: the folder above its config/grids/."""
    return os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(path))))


def grid_file(root, name):
    return os.path.join(root, "config", "grids", name + ".yaml")


def _absolute(root, path):
    return os.path.join(root, path) if path and not os.path.isabs(path) else path


def _publish_folder(root, name, recipe):
    return _absolute(root, recipe.publish or os.path.join("results", "grids", name))


def published(root, name):
    """(publish folder, test worlds) of the grid <name>, read without its report's own other grids: two reports
    may name each other."""
    recipe = load_file(GridRecipe, grid_file(root, name))
    return _publish_folder(root, name, recipe), list(recipe.test_worlds)


def load_recipe(path):
    """The recipe with every path made absolute, and the defaults that depend on its name filled in; the grids of
    report.compare become their publish folders, those of report.movers_from (publish folder, test worlds)."""
    recipe = load_file(GridRecipe, path)
    root, name = grid_root(path), os.path.splitext(os.path.basename(path))[0]
    for other in recipe.report.compare + recipe.report.movers_from:
        if not os.path.exists(grid_file(root, other)):
            raise ConfigError("%s: report names the grid '%s', but %s does not exist"
                              % (path, other, grid_file(root, other)))
    report = dataclasses.replace(recipe.report, out=_absolute(root, recipe.report.out),
                                 notes=_absolute(root, recipe.report.notes),
                                 compare=[published(root, other)[0] for other in recipe.report.compare],
                                 movers_from=[published(root, other) for other in recipe.report.movers_from])
    return dataclasses.replace(
        recipe, train_config=_absolute(root, recipe.train_config),
        rewards_config=_absolute(root, recipe.rewards_config), perturb=_absolute(root, recipe.perturb),
        runs=_absolute(root, recipe.runs or os.path.join("runs", name)),
        publish=_publish_folder(root, name, recipe), report=report)
