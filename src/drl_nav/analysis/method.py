"""How a grid's runs were trained, in words, from their config.yaml: what they share, what they do not, and the
reward coefficients that differ from the shipped ones."""


def validation_text(runs):
    """What the runs' picks were judged on: the grid's one validation world, or the two pooled."""
    sets = sorted({tuple(f["validation_worlds"]) for f in runs if f.get("picked_by") == "validation"})
    if sets in ([], [("validation",)]):
        return "the 32 episodes of the `validation` world"
    said = ["the " + " and ".join("`%s`" % w for w in ws) + (" worlds, pooled" if len(ws) > 1 else " world")
            for ws in sets]
    return " or, for some runs, ".join(said) + " (32 episodes per world)"


def flatten(cfg, prefix=""):
    """{"rewards/dense/smooth": 0.5, ...}: a nested config as one level of slash-joined keys."""
    out = {}
    for key, value in cfg.items():
        if isinstance(value, dict):
            out.update(flatten(value, prefix + key + "/"))
        else:
            out[prefix + key] = value
    return out


# What tells one grid's training from another's, in the order the report says it.
METHOD_KEYS = (("world", "training world `%s`"), ("steps", "%s environment steps"), ("hidden", "hidden layers %s"),
               ("batch_size", "batch %s"), ("lr", "learning rate %s"),
               ("env/max_steps", "episodes of at most %s steps"))
PER_RUN_KEYS = ("algorithm", "reward", "seed")


def method_text(runs, shipped_rewards=None):
    """How the runs were trained, from their config.yaml: the settings they share, the ones they do not, and
    the reward coefficients that differ from shipped_rewards (config/rewards.yaml's, when given)."""
    configs = []
    for f in runs:
        if f.get("config"):
            c = dict({"guidance": "direct", "env/initial_action": "zero"}, **flatten(f["config"]))
            # What the run trained, not the budget its config asked for (a run stopped early, or resumed further).
            c.update(steps=f["steps"], eval_guidance=f.get("eval_guidance") or c["guidance"])
            configs.append(c)
    if not configs:
        return None
    keys = sorted({k for c in configs for k in c} - set(PER_RUN_KEYS))
    shared = {k: configs[0].get(k) for k in keys if all(c.get(k) == configs[0].get(k) for c in configs)}

    def shown(value):
        if isinstance(value, list):
            return " × ".join(map(str, value))
        return "{:,}".format(value) if isinstance(value, int) else value

    said = [text % shown(shared[k]) for k, text in METHOD_KEYS if k in shared]
    lines = ["%d runs, each with %s." % (len(configs), ", ".join(said))]
    guides = (shared.get("guidance"), shared.get("eval_guidance"))
    plan = "a point on the global plan over the mapper's grid (`guidance: path`, README)"
    if guides == ("direct", "direct"):
        lines.append("The goal in the state is the true goal, as in the thesis.")
    elif guides == ("path", "path"):
        lines.append("The goal in the state is %s, in training and in evaluation; the thesis gives the policy the "
                     "true goal." % plan)
    elif guides == ("direct", "path"):
        lines.append("The runs trained with the true goal in the state, as in the thesis, and were evaluated with "
                     "%s in its place." % plan)
    if shared.get("env/initial_action") == "rest":
        lines.append("Every episode starts with the state's previous action at (−1, 0), the action that stands the "
                     "robot (`env/initial_action: rest`), instead of (0, 0) (`zero`, the default, as in the "
                     "DRL-robot-navigation code), which reads as 0.5 m/s straight on while the robot stands.")
    if shipped_rewards is not None:
        ours = flatten(shipped_rewards, "rewards/")
        changed = ["`%s` %s (`config/rewards.yaml`: %s)" % (k[len("rewards/"):], shared[k], ours.get(k, "none"))
                   for k in sorted(shared) if k.startswith("rewards/") and shared[k] != ours.get(k)]
        some_differ = any(k.startswith("rewards/") and k not in shared for k in keys)
        lines.append(("Reward coefficients the runs share" if some_differ else "Reward coefficients") +
                     ": those of `config/rewards.yaml`" +
                     (" except %s." % ", ".join(changed) if changed else "."))
    differing = []
    for k in keys:
        if k in shared:
            continue
        counts = {}
        for c in configs:
            counts[str(c.get(k, "none"))] = counts.get(str(c.get(k, "none")), 0) + 1
        differing.append("`%s` (%s)" % (k, ", ".join("%s in %d" % kv for kv in sorted(counts.items()))))
    if differing:
        lines.append("Not the same in every run: %s." % "; ".join(differing))
    return " ".join(lines)
