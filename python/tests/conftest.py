"""Where the tests find the source tree and the mite binary (ctest sets both; see
python/CMakeLists.txt), and helpers that run the CLI to compare with."""
import json
import os
import pathlib
import re
import subprocess
import tempfile

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("MITE_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
MITE_BINARY = os.environ.get("MITE_BINARY", str(SOURCE_DIR / "build" / "release" / "mite"))
EXAMPLES = SOURCE_DIR / "scenarios" / "examples"


def example(name):
    return EXAMPLES / (name + ".json")


RELEASE = os.environ.get("MITE_BUILD_TYPE", "Release") == "Release"


def golden_hash(name):
    """The example's trace hash: tests/golden's in a Release build (the build it refers to, as in
    tests/scenarios/golden_test.cpp), else what this build's `mite run` gives."""
    if RELEASE:
        return (SOURCE_DIR / "tests" / "golden" / (name + ".trace_hash")).read_text().strip()
    with tempfile.TemporaryDirectory(prefix="mite-golden-") as scratch:
        _, out, _ = cli("run", example(name), "--out", pathlib.Path(scratch) / "out", "--quiet")
    return re.search(r"trace hash ([0-9a-f]{16})", out).group(1)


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
