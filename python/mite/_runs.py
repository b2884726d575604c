"""Whole runs: mite.run, mite.validate, mite.sweep (the CLI's `run`, `validate`, `sweep`)."""
import json
import os
import shutil
import tempfile

from . import _mite
from ._scenario import scenario_input


def validate(scenario, seed=None, set=None):
    """Checks a scenario without running it, as ``mite validate`` does. Returns what it prints
    (name, robots, duration_s, seed, sha256) as a dict; raises mite.InvalidScenario listing every
    problem."""
    return json.loads(_mite.validate(scenario_input(scenario, seed, set)))


def run(scenario, seed=None, set=None, out=None, trace=False):
    """Runs a scenario to its end, as ``mite run SCENARIO --out OUT`` does (OUT's earlier mite
    outputs are replaced, as with --force), and returns report.json as a dict; its
    ``trace_hash`` is the CLI's. Without ``out`` the outputs go to a temporary folder, removed
    after. Raises mite.InvalidScenario or mite.SimulationFailure."""
    data = scenario_input(scenario, seed, set)
    if out is not None:
        return json.loads(_mite.run(data, os.fspath(out), trace))
    scratch = tempfile.mkdtemp(prefix="mite-run-")
    try:
        return json.loads(_mite.run(data, os.path.join(scratch, "out"), trace))
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def mite_binary():
    """The `mite` program a sweep's runs execute: $MITE_BINARY, else the one built beside this module."""
    return os.environ.get("MITE_BINARY") or _mite.MITE_BINARY


def sweep(path, out=None, jobs=1, resume=False):
    """Runs a sweep file (docs/SWEEPS.md) as ``mite sweep PATH --out OUT -j JOBS [--resume]``
    does: every run a separate ``mite run`` process in OUT/runs/ID/, then summary.json/.csv/.html.
    Returns the lines of OUT/results.jsonl as dicts, in plan order. ``out`` defaults to out/NAME,
    like the CLI's. Raises mite.InvalidScenario for a bad sweep file, RuntimeError when some run
    could not finish (exit code 1) or the sweep was interrupted."""
    if isinstance(jobs, bool) or not isinstance(jobs, int) or not 1 <= jobs <= 1024:
        raise ValueError("jobs: expected an integer in [1, 1024], got %r" % (jobs,))
    path = os.fspath(path)
    out_dir = "" if out is None else os.fspath(out)
    code, out_dir = _mite.sweep(path, out_dir, jobs, bool(resume), mite_binary())
    if code not in (0, 4):
        raise RuntimeError("mite sweep %s: exit code %d (see %s)" % (path, code, out_dir))
    with open(os.path.join(out_dir, "results.jsonl"), encoding="utf-8") as f:
        lines = [json.loads(line) for line in f if line.strip()]
    return sorted(lines, key=lambda line: line["index"])
