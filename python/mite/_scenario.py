"""A scenario as the user gives it (a file path or a dict) turned into the extension's input."""
import json
import math
import os

from . import _mite


def _json_value(value, where):
    try:
        return json.dumps(value, allow_nan=False)
    except (TypeError, ValueError) as e:
        raise ValueError("%s: not a JSON value (%s)" % (where, e)) from None


def scenario_input(scenario, seed=None, set=None):
    """``scenario``: a path (str or os.PathLike) read as ``mite run`` reads it, or a dict. A dict's
    relative paths (model weights, trajectories, card images) resolve against the current
    directory. ``seed`` replaces /seed like ``--seed``; ``set`` maps JSON pointers to values like
    ``--set POINTER=VALUE``."""
    data = _mite.ScenarioInput()
    if isinstance(scenario, dict):
        data.text = _json_value(scenario, "scenario")
        data.source = "<scenario dict>"
    elif isinstance(scenario, (str, os.PathLike)):
        data.path = os.fspath(scenario)
    else:
        raise TypeError("scenario: expected a path or a dict, got %s" % type(scenario).__name__)
    if seed is not None:
        if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**64:
            raise ValueError("seed: expected an integer in [0, 2^64 - 1], got %r" % (seed,))
        data.seed = seed
    sets = []
    for pointer, value in (set or {}).items():
        if isinstance(value, float) and not math.isfinite(value):
            raise ValueError("set %s: %r is not a finite number" % (pointer, value))
        sets.append((str(pointer), _json_value(value, "set " + str(pointer))))
    data.sets = sets
    return data
