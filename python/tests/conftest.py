"""Where the tests find the source tree and the mite binary (ctest sets both; see
python/CMakeLists.txt), and helpers that run the CLI to compare with."""
import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("MITE_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
MITE_BINARY = os.environ.get("MITE_BINARY", str(SOURCE_DIR / "build" / "release" / "mite"))
EXAMPLES = SOURCE_DIR / "scenarios" / "examples"


def example(name):
    return EXAMPLES / (name + ".json")


def golden_hash(name):
    return (SOURCE_DIR / "tests" / "golden" / (name + ".trace_hash")).read_text().strip()


def cli(*args, check=True):
    """Runs the mite CLI; returns (exit code, stdout, stderr)."""
    r = subprocess.run([MITE_BINARY, *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError("mite %s: exit %d\n%s" % (" ".join(map(str, args)), r.returncode, r.stderr))
    return r.returncode, r.stdout, r.stderr


def cli_report(scenario, out_dir, *args):
    cli("run", scenario, "--out", out_dir, "--quiet", *args)
    return json.loads((pathlib.Path(out_dir) / "report.json").read_text())


@pytest.fixture
def in_tmp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path
