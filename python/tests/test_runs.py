"""mite.run / mite.validate / mite.sweep give what the CLI gives."""
import json
import pathlib

import pytest

import mite
from conftest import EXAMPLES, cli, cli_report, example, golden_hash

EXAMPLE_NAMES = sorted(p.stem for p in EXAMPLES.glob("*.json"))


@pytest.mark.parametrize("name", EXAMPLE_NAMES)
def test_run_gives_the_golden_trace_hash(name):
    # tests/golden holds the CLI's hash of every example (tests/scenarios/golden_test.cpp).
    assert mite.run(example(name))["trace_hash"] == golden_hash(name)


def test_run_writes_the_report_the_cli_writes(tmp_path):
    ours = mite.run(example("slide"), out=tmp_path / "py")
    theirs = cli_report(example("slide"), tmp_path / "cli")
    for report in (ours, theirs):
        report.pop("wall_time_s")
        report.pop("realtime_factor")
    assert ours == theirs
    assert json.loads((tmp_path / "py" / "report.json").read_text())["trace_hash"] == ours["trace_hash"]
    assert (tmp_path / "py" / "report.html").exists()


def test_seed_and_set_act_as_the_cli_options(tmp_path):
    ours = mite.run(example("tumble"), seed=7, set={"/duration_s": 0.5, "/name": "short"})
    theirs = cli_report(example("tumble"), tmp_path / "cli", "--seed", "7", "--set", "/duration_s=0.5", "--set", "/name=short")
    assert ours["trace_hash"] == theirs["trace_hash"]
    assert ours["sim_time_s"] == 0.5 and ours["scenario"]["name"] == "short"


def test_a_dict_runs_like_the_same_file(in_tmp):
    # A dict's relative paths resolve against the current directory: a copy of the file there.
    scenario = json.loads(example("visual_odometry").read_text())
    scenario["duration_s"] = 1.0
    (in_tmp / "vo.json").write_text(json.dumps(scenario))
    theirs = cli_report(in_tmp / "vo.json", in_tmp / "cli")
    assert mite.run(scenario)["trace_hash"] == theirs["trace_hash"]


def cli_problems(path):
    code, _, err = cli("validate", path, check=False)
    assert code == 2
    return [line[2:] for line in err.splitlines()[1:]]


def test_invalid_scenario_lists_every_problem_as_the_cli_does(in_tmp):
    bad = {"name": 3, "duration_s": -1, "robots": [{"kind": "walkr"}]}
    (in_tmp / "bad.json").write_text(json.dumps(bad))
    with pytest.raises(mite.InvalidScenario) as caught:
        mite.validate(in_tmp / "bad.json")
    lines = cli_problems(in_tmp / "bad.json")
    assert caught.value.lines == lines and len(lines) == 3
    assert [p for p, _ in caught.value.problems] == ["/name", "/duration_s", "/robots/0/kind"]
    assert caught.value.problems[2][1].endswith('(did you mean "walker"?)')
    with pytest.raises(mite.InvalidScenario) as from_dict:
        mite.run(bad)
    assert from_dict.value.problems == caught.value.problems


def test_file_problems_name_the_file(in_tmp):
    (in_tmp / "cut.json").write_text('{"name": "x", ')
    with pytest.raises(mite.InvalidScenario) as caught:
        mite.run(in_tmp / "cut.json")
    assert caught.value.lines == cli_problems(in_tmp / "cut.json")
    assert caught.value.problems[0][0].startswith(str(in_tmp / "cut.json") + ":")
    with pytest.raises(mite.InvalidScenario, match="no such file"):
        mite.validate(in_tmp / "missing.json")


def test_bad_set_and_seed_are_refused():
    with pytest.raises(mite.InvalidScenario) as caught:
        mite.validate(example("slide"), set={"/duration_s": "long", "/no_such_key": 1})
    assert {p for p, _ in caught.value.problems} == {"/duration_s", "/no_such_key"}
    with pytest.raises(ValueError):
        mite.run(example("slide"), seed=-1)
    with pytest.raises(ValueError):
        mite.run(example("slide"), set={"/duration_s": float("nan")})


def test_validate_returns_what_the_cli_prints():
    facts = mite.validate(example("walker_gait"))
    _, out, _ = cli("validate", example("walker_gait"))
    assert facts["name"] in out and facts["sha256"] in out


def test_sweep_gives_the_cli_results(in_tmp):
    sweep = {"name": "short_slides", "scenario": str(example("slide")),
             "axes": [{"pointer": "/duration_s", "values": [0.2, 0.3]}], "seeds": 2, "metrics": ["/sim_time_s"]}
    (in_tmp / "sweep.json").write_text(json.dumps(sweep))
    results = mite.sweep(in_tmp / "sweep.json", out=in_tmp / "py", jobs=2)
    cli("sweep", in_tmp / "sweep.json", "--out", in_tmp / "cli", "-j", "1", "--quiet")
    theirs = [json.loads(line) for line in (in_tmp / "cli" / "results.jsonl").read_text().splitlines()]
    assert results == sorted(theirs, key=lambda line: line["index"])
    assert [r["metrics"]["/sim_time_s"] for r in results] == pytest.approx([0.2, 0.2, 0.3, 0.3])
    assert (in_tmp / "py" / "summary.json").exists()
