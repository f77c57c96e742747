"""The typed configuration loader of the Python half, as the C++ ParamReader is the C++ half's: a dataclass
declares each field's type and default (the one place the defaults live), a nested dataclass is a YAML
section, and `validate()` on the dataclass checks ranges. A value of the wrong type, a field that has no
default and is missing, or a range that validate() refuses is an error that names the file and the field; an
unknown field is warned about and ignored, so a typo does not pass in silence and an older file still loads."""
import dataclasses
import logging
import math
import typing

import yaml

log = logging.getLogger("drl_nav.config")


class ConfigError(ValueError):
    """A configuration value of the wrong type or range; the message names the file and the field."""


def read_yaml(path):
    """The mapping a YAML file holds ({} for an empty file)."""
    try:
        with open(path) as f:
            values = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        raise ConfigError("%s: %s" % (path, e)) from e
    if values is None:
        return {}
    if not isinstance(values, dict):
        raise ConfigError("%s: expected a mapping of fields, got %s" % (path, type(values).__name__))
    return values


def merge(base, override):
    """base with override's fields over it, section by section: an override file names only what it changes."""
    out = dict(base)
    for key, value in (override or {}).items():
        out[key] = merge(out[key], value) if isinstance(value, dict) and isinstance(out.get(key), dict) else value
    return out


def _typed(value, kind, where, choices):
    origin = typing.get_origin(kind)
    if dataclasses.is_dataclass(kind):
        if not isinstance(value, dict):
            raise ConfigError("%s must be a section (a mapping), got %r" % (where, value))
        return _load(kind, value, where)
    if origin in (list, tuple):
        (item,) = typing.get_args(kind)[:1]
        if not isinstance(value, (list, tuple)):
            raise ConfigError("%s must be a list of %s, got %r" % (where, item.__name__, value))
        return [_typed(v, item, "%s[%d]" % (where, i), None) for i, v in enumerate(value)]
    if kind is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError("%s must be a number, got %r" % (where, value))
        value = float(value)
    elif kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError("%s must be a whole number, got %r" % (where, value))
    elif kind is bool:
        if not isinstance(value, bool):
            raise ConfigError("%s must be true or false, got %r" % (where, value))
    elif kind is str:
        if not isinstance(value, str):
            raise ConfigError("%s must be a string, got %r" % (where, value))
    if choices is not None and value not in choices:
        raise ConfigError("%s: unknown %r (choose from %s)" % (where, value, ", ".join(map(str, choices))))
    return value


def _load(cls, values, where):
    known = {f.name: f for f in dataclasses.fields(cls)}
    for key in values:
        if key not in known:
            log.warning("%s: unknown field '%s' ignored (known: %s)", where, key, ", ".join(known))
    kwargs = {}
    hints = typing.get_type_hints(cls)
    for name, f in known.items():
        here = "%s: %s" % (where, name) if ": " not in where else "%s.%s" % (where, name)
        if name in values:
            kwargs[name] = _typed(values[name], hints[name], here, f.metadata.get("choices"))
        elif f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            raise ConfigError("%s is missing" % here)
    obj = cls(**kwargs)
    problem = obj.validate() if hasattr(obj, "validate") else None
    if problem:
        raise ConfigError("%s: %s" % (where, problem))
    return obj


def load(cls, values, source):
    """An instance of the dataclass cls from a mapping (a YAML file's), defaults for the fields it leaves out.
    source: the file (or what else the values came from), named in every message."""
    if values is None:
        values = {}
    if not isinstance(values, dict):
        raise ConfigError("%s: expected a mapping of fields, got %r" % (source, values))
    return _load(cls, values, source)


def load_file(cls, path):
    """cls from a YAML file of the fields it changes over cls's defaults."""
    return load(cls, read_yaml(path), path)


def choice(default, choices):
    """A field that takes one of choices."""
    return dataclasses.field(default=default, metadata={"choices": tuple(choices)})


def positive(obj, names):
    """The first of obj's fields among names that is not a positive finite number, in words; None if all are."""
    for name in names:
        value = getattr(obj, name)
        if not (value > 0 and math.isfinite(value)):
            return "%s must be positive, not %r" % (name, value)
    return None


def as_dict(obj):
    return dataclasses.asdict(obj)
