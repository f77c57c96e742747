"""The names the package's layers agree on, each defined once."""
ALGORITHMS = ("sac", "td3", "ddpg")
REWARDS = ("sparse", "slam", "dense")
# The unseen test worlds of the thesis's Tables 4.2 and 4.3.
WORLDS = ("sparse", "cluttered")
# The classical planner in the place of a policy (evaluate.launch policy:=astar_dwa, a grid's run of that name).
BASELINE = "astar_dwa"
BASELINE_LABEL = "A*+DWA"
# Its velocity-aware variant (policy:=astar_dwa_tracked): the movers tracked in the scan, DWA's trajectories kept
# clear of where each will be. A grid evaluates it where its recipe's baselines name it.
TRACKED_BASELINE = "astar_dwa_tracked"
TRACKED_LABEL = "A*+DWA tracked"
BASELINES = {BASELINE: BASELINE_LABEL, TRACKED_BASELINE: TRACKED_LABEL}
BASELINE_LABELS = tuple(BASELINES.values())
# The goal in the state: as it is (the thesis's), or along the plan on the mapper's grid (NavEnv's guide).
GUIDANCE = ("direct", "path")
# Each test world's fixed episodes (worlds/<world>.episodes.yaml; a validation world has 32). The grid evaluates all
# of a world's (common.episodes.episode_count): a summary of fewer is an evaluation that was stopped, whose bag
# was scored as far as it went.
TEST_EPISODES = 64
# The evaluator's episode events, from which a bag alone is scored.
EVENTS_TOPIC = "/evaluation/events"


def run_name(algorithm, reward, seed):
    return "%s_%s_s%d" % (algorithm, reward, seed)


def label(algorithm, reward):
    return "%s-%s" % (algorithm.upper(), reward.capitalize())


# The reports' rows: each algorithm with its rewards dense first, then the baseline.
LABEL_ORDER = [label(a, r) for a in ALGORITHMS for r in reversed(REWARDS)] + list(BASELINE_LABELS)
