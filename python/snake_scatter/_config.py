"""Configurations from Python: None, a dict, JSON text or a file, turned into the JSON text
the native module reads."""

import json
import operator
import os

from . import _native


def config_text(config):
    """The JSON text of ``config``: None (every default), a dict (as the app exports it, or a
    part of it: what is missing takes its default), JSON text, or the path of a JSON file."""
    if config is None:
        return "{}"
    if isinstance(config, dict):
        return json.dumps(config)
    if isinstance(config, os.PathLike) or (
        isinstance(config, str) and not config.lstrip().startswith("{")
    ):
        with open(config, encoding="utf-8") as f:
            return f.read()
    if isinstance(config, str):
        return config
    raise TypeError(
        "config must be None, a dict, JSON text or the path of a JSON file, "
        f"not {type(config).__name__}"
    )


def normalise(config=None):
    """The configuration ``config`` checked, every default filled in, as a dict: what the
    functions of this package run. Raises ValueError with the reason if it is not valid."""
    return json.loads(_native.normalise(config_text(config)))


def with_changes(config, change):
    """The normalised ``config`` as a dict, after ``change(dict)`` edited it in place."""
    full = normalise(config)
    change(full)
    return full


U64 = 2**64 - 1


def whole(name, value, low=0, high=U64, optional=False):
    """``value`` as an int in ``[low, high]`` (None passes if ``optional``), or a ValueError
    (TypeError for what is not a whole number) that names the argument."""
    if value is None and optional:
        return None
    try:
        number = operator.index(value)
    except TypeError:
        raise TypeError(f"{name} must be a whole number, got {value!r}") from None
    if not low <= number <= high:
        raise ValueError(f"{name} must be {low} to {high}, got {number}")
    return number


def other_kind(amplitude=None, frequency=None, waves=None, body=None, segments=None):
    """A second kind of robot as the native functions take it: its amplitude (rad), frequency
    (Hz), waves, body's name and segments, each None for the first kind's."""
    number = (lambda v: None if v is None else float(v))
    return (number(amplitude), number(frequency), number(waves),
            None if body is None else str(body),
            whole("other_segments", segments, 0, 1000, optional=True))
