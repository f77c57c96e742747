"""`rosrun drl_nav experiments`: train, evaluate, publish, report and follow a grid, from a recipe
(--grid config/grids/<grid>.yaml) or from flags; a flag given beside --grid wins over the recipe."""
import argparse
import os

from drl_nav.analysis.report import report
from drl_nav.common.names import ALGORITHMS, BASELINE, BASELINES, GUIDANCE, REWARDS, WORLDS
from drl_nav.common.paths import package_path
from drl_nav.experiments import __doc__ as grid_doc
from drl_nav.experiments.console import log
from drl_nav.experiments.pipeline import evaluate_all, publish
from drl_nav.experiments.recipes import grid_root, load_recipe
from drl_nav.experiments.scheduler import train
from drl_nav.experiments.status import status
from drl_nav.experiments.sync import read_state
from drl_nav.rl.config import load_train_file
from drl_nav.rl.rewards import load_config
from drl_nav.rl.validation import DEFAULT_WORLDS

DEFAULT_RUNS = os.path.join(os.getcwd(), "runs", "experiments")


def at_least(minimum):
    """An argparse type: a whole number >= minimum, refused with the value otherwise."""
    def whole(text):
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError("%r is not a whole number" % text) from None
        if value < minimum:
            raise argparse.ArgumentTypeError("%d: must be >= %d" % (value, minimum))
        return value
    return whole


def combination(text):
    """An argparse type: "algorithm-reward" as the pair (algorithm, reward)."""
    algorithm, _, reward = text.partition("-")
    if algorithm not in ALGORITHMS or reward not in REWARDS:
        raise argparse.ArgumentTypeError("%r: expected algorithm-reward, one of %s with one of %s" % (
            text, "|".join(ALGORITHMS), "|".join(REWARDS)))
    return algorithm, reward


def recipe_defaults(path):
    """The argparse defaults a recipe sets."""
    r = load_recipe(path)
    return {"runs": r.runs, "algorithms": r.algorithms, "rewards": r.rewards, "seeds": r.seeds, "steps": r.steps,
            "combinations": r.grid() if r.combinations else None, "test_worlds": r.test_worlds,
            "validation_worlds": r.validation_worlds,
            "jobs": r.jobs, "world": r.world, "guidance": r.guidance, "rewards_file": r.rewards_config,
            "config_file": r.train_config, "perturb_file": r.perturb, "baseline_state_source": r.baseline_state_source,
            "baselines": r.baselines,
            "publish": r.publish, "to": r.publish, "policies": r.publish,
            "out": r.report.out, "notes": r.report.notes, "title": r.report.title, "compare": r.report.compare,
            "movers_from": r.report.movers_from,
            "root": grid_root(path)}


def baseline_options(p):
    p.add_argument("--baseline-state-source", choices=("scan", "cloud"), default="scan",
                   help="the costmap A*+DWA plans on: from the planar scan, or from the projected cloud")
    baselines_option(p)


def baselines_option(p):
    p.add_argument("--baselines", nargs="+", choices=list(BASELINES), default=[BASELINE],
                   help="the classical planners evaluated beside the runs")


def parser():
    ap = argparse.ArgumentParser(prog="experiments", description=grid_doc.split("\n\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)

    def common(p):
        p.add_argument("--grid", default="", help="a recipe, config/grids/<grid>.yaml: its settings are the "
                       "defaults of every other option")
        p.add_argument("--runs", default=DEFAULT_RUNS)
        p.add_argument("--test-worlds", nargs="+", default=list(WORLDS), help="the worlds each run is tested on, "
                       "once (default: %s)" % " ".join(WORLDS))
        p.add_argument("--validation-worlds", nargs="+", default=list(DEFAULT_WORLDS), help="the worlds that pick "
                       "each run's policy (default: %s)" % " ".join(DEFAULT_WORLDS))

    def grid(p):
        p.add_argument("--algorithms", nargs="+", default=list(ALGORITHMS), choices=ALGORITHMS)
        p.add_argument("--rewards", nargs="+", default=list(REWARDS), choices=REWARDS)
        p.add_argument("--seeds", nargs="+", type=at_least(0), default=[0, 1, 2])
        p.add_argument("--steps", type=at_least(0), default=0, help="env steps per run; 0: the training config's")
        p.add_argument("--combinations", nargs="+", type=combination, default=None, metavar="ALGORITHM-REWARD",
                       help="the pairs to train, instead of every algorithm with every reward")

    def report_options(p):
        p.add_argument("--notes", default="")
        p.add_argument("--worlds", default="", help="folder of the worlds' .sdf and .episodes.yaml; "
                       "default: the package's worlds/")
        p.add_argument("--title", default="", help="heading of a report on runs other than the shipped grid's "
                       "(the thesis-method grid, a pilot)")
        p.add_argument("--compare", nargs="+", default=[], help="other grids' folders, each set beside "
                       "these in a section of its own")

    for name, text in (("train", "train missing or unfinished runs (resuming checkpoints)"),
                       ("all", "train, evaluating each run once trained; publish to --publish and write the "
                        "report")):
        p = sub.add_parser(name, help=text)
        common(p)
        grid(p)
        p.add_argument("--jobs", type=at_least(1), default=1,
                       help="without --address: the CPUs of the local Ray, so the trainings (and, with all, "
                       "evaluations) at once: at most one per core")
        p.add_argument("--address", default="", help="a Ray cluster's address (head:port, as `ray start --head` "
                       "printed); its CPUs set how many run at once. Default: a local Ray of --jobs CPUs")
        p.add_argument("--shared-runs", action="store_true", help="--runs is the same folder on every node (a "
                       "shared file system): tasks work in it instead of sending each checkpoint to the head")
        p.add_argument("--retries", type=at_least(0), default=3, help="times a task whose node or worker died "
                       "is run again elsewhere, from the run's last checkpoint")
        p.add_argument("--gpus-per-run", type=float, default=0.0, help="GPUs each training asks Ray for (the "
                       "learner then runs on CUDA where the node has it); default 0: CPU")
        p.add_argument("--world", default="train")
        p.add_argument("--guidance", choices=GUIDANCE, default="direct",
                       help="the state's goal: the true goal (the thesis's) or the path guide's (train.launch)")
        p.add_argument("--rewards-file", default="", help="reward coefficients for new runs, over "
                       "config/rewards.yaml's")
        p.add_argument("--config-file", default="", help="training configuration for new runs, over "
                       "config/train.yaml's (train.launch's config; --steps still sets the budget)")
        p.add_argument("--perturb-file", default="", help="domain randomisation while training (train.launch's "
                       "perturb:=, config/perturb.yaml's form), for every run, new or resumed")
        baseline_options(p)
        if name == "all":
            p.add_argument("--publish", default="")
            p.add_argument("--out", default="")
            report_options(p)
    p = sub.add_parser("evaluate", help="evaluate finished runs and the baseline on both worlds")
    common(p)
    p.add_argument("--steps", type=at_least(0), default=0, help="a run is finished at this many steps; 0: config's")
    p.add_argument("--only", nargs="+", default=None, help="run names (astar_dwa: the baseline)")
    p.add_argument("--force", action="store_true")
    p.add_argument("--no-baseline", action="store_true")
    p.add_argument("--guidance", choices=GUIDANCE, default="",
                   help="path: each policy's goal moved onto the global plan on the mapper's grid; "
                   "default: as each run was trained")
    baseline_options(p)
    p = sub.add_parser("status", help="where each run of a grid stands: training, validation, test worlds")
    common(p)
    grid(p)
    baselines_option(p)
    p.add_argument("--address", default="", help="a Ray cluster's address: its nodes and CPUs too")
    p = sub.add_parser("publish", help="copy finished runs' small files into the grid's folder")
    common(p)
    p.add_argument("--to", required=False, default="")
    p.add_argument("--steps", type=at_least(0), default=0)
    p = sub.add_parser("carry", help="stage in git what a fresh clone needs to resume the grid where it stands "
                       "(then commit it)")
    common(p)
    p.add_argument("--steps", type=at_least(0), default=0, help="a run is trained at this many steps; 0: config's")
    p = sub.add_parser("report", help="write results.md from a grid's folder")
    common(p)
    p.add_argument("--policies", default="")
    p.add_argument("--out", default="")
    report_options(p)
    return ap, sub


def parse(argv):
    ap, sub = parser()
    first, _ = ap.parse_known_args(argv)
    if getattr(first, "grid", ""):
        defaults = recipe_defaults(first.grid)
        sub.choices[first.command].set_defaults(**{k: v for k, v in defaults.items()
                                                   if k in {a.dest for a in sub.choices[first.command]._actions}
                                                   or k in ("root", "movers_from")})
        if first.command == "evaluate":  # the recipe's runs were trained with its guidance; evaluate as trained
            sub.choices[first.command].set_defaults(guidance="")
    args = ap.parse_args(argv)
    for needed in {"publish": ("to",), "report": ("policies", "out")}.get(args.command, ()):
        if not getattr(args, needed):
            ap.error("%s needs --%s (or --grid)" % (args.command, needed))
    return args


def main(argv=None):
    args = parse(argv)
    root = getattr(args, "root", None)

    def worlds_dir():
        return getattr(args, "worlds", "") or package_path("worlds")

    def budget(steps):
        return steps or load_train_file(getattr(args, "config_file", "") or package_path("config", "train.yaml")).steps

    def write_report(policies, out):
        return report(policies, out, args.notes or None, worlds_dir(), args.title or None, load_config(),
                      args.compare, root=root, worlds=args.test_worlds,
                      movers_from=getattr(args, "movers_from", ()))

    if args.command in ("train", "all"):
        steps = budget(args.steps)
        from drl_nav.experiments.cluster import Cluster  # Ray: the grid's commands only
        with Cluster(args.runs, args.address, args.jobs, args.shared_runs, args.retries, args.gpus_per_run) as c:
            failed = train(args.runs, args.algorithms, args.rewards, args.seeds, steps, c.train,
                           lambda name, budget_steps: c.evaluate(name, budget_steps, args.test_worlds,
                                                                 args.validation_worlds,
                                                                 args.baseline_state_source),
                           c.capacity, args.world, args.guidance, args.rewards_file,
                           evaluate_finished=args.command == "all", config_file=args.config_file,
                           perturb_file=args.perturb_file,
                           combinations=args.combinations, test_worlds=args.test_worlds, on_progress=c.progress,
                           baselines=args.baselines)
        if failed:
            log("unfinished: %s (run the same command again to resume)" % ", ".join(failed))
            return 1
        if args.command == "all":
            evaluate_all(args.runs, worlds=args.test_worlds, min_steps=steps, validation_worlds=args.validation_worlds,
                         baseline_state_source=args.baseline_state_source, baselines=args.baselines)
            if args.publish:
                publish(args.runs, args.publish, steps, args.test_worlds)
            write_report(args.publish or args.runs, args.out or os.path.join(args.runs, "results.md"))
    elif args.command == "evaluate":
        evaluate_all(args.runs, worlds=args.test_worlds, baseline=not args.no_baseline, force=args.force,
                     min_steps=budget(args.steps), only=args.only, guidance=args.guidance,
                     validation_worlds=args.validation_worlds, baseline_state_source=args.baseline_state_source,
                     baselines=args.baselines)
    elif args.command == "status":
        if args.address:
            from drl_nav.experiments.cluster import cluster_view
            print("\n".join(cluster_view(args.address)) + "\n")
        print(status(args.runs, args.algorithms, args.rewards, args.seeds, budget(args.steps), args.combinations,
                     args.test_worlds, args.validation_worlds, read_state(args.runs), args.baselines))
    elif args.command == "publish":
        publish(args.runs, args.to, budget(args.steps), args.test_worlds)
    elif args.command == "carry":
        from drl_nav.experiments.carry import carry
        staged, unstaged, size = carry(args.runs, budget(args.steps))
        log("carry: %d files (%.1f MB) staged from %s, %d no longer carried unstaged; commit them to resume the "
            "grid from a clone" % (len(staged), size / 1e6, args.runs, len(unstaged)))
    elif args.command == "report":
        print(write_report(args.policies, args.out))
    return 0
