"""A node's private parameters as roslaunch hands them over: YAML-typed, so that episodes:=abc arrives as a
string and resume:=true as a bool. Checked where they enter, each refusal naming the argument and its value."""
from drl_nav.common.config import ConfigError


def whole(name, value, minimum=0, note=""):
    """value, a whole number >= minimum; else ConfigError naming name:=value."""
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise ConfigError("%s:=%r: expected a whole number >= %d%s" % (name, value, minimum, note))
    return value


def perturbation(perturb):
    """The simulator's domain randomisation (its /sim/perturb parameters, from perturb:=) in words for a log
    line; "" where it perturbs nothing."""
    if not perturb.get("enabled"):
        return ""
    return "every episode perturbed within %s" % {k: v for k, v in perturb.items() if k != "enabled"}


def path(name, value):
    """value, a path (a string; "" for none); else ConfigError naming name:=value."""
    if not isinstance(value, str):
        raise ConfigError("%s:=%r: expected a path" % (name, value))
    return value
