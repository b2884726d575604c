"""The user's own computation is charged by the built-in tasks' placement machinery."""
import math

import numpy as np
import pytest

import mite
from conftest import SOURCE_DIR, example

WORK = dict(macs=782368, precision="fp32", input_bits=131072, output_bits=8)


def ledger_rows(sim, robot, component):
    return [e for e in sim.robots[robot].energy()["entries"] if e["component"] == component]


def test_submitted_work_costs_what_the_same_workload_task_costs():
    # offload_vs_onboard: robot 0 runs a workload task on board, robot 1 offloads it, every 2 s.
    # The same work submitted from Python at the same times books the same energy, row by row.
    builtin = mite.Simulation(example("offload_vs_onboard"), set={"/duration_s": 6.0})
    ours = mite.Simulation(example("offload_vs_onboard"),
                           set={"/duration_s": 6.0, "/robots/0/tasks": [], "/robots/1/tasks": []})
    handles = []
    for t in (0.0, 2.0, 4.0, 6.0):  # a periodic task runs at its end time too
        ours.run_until(t)
        handles.append(ours.robots[0].submit("classifier", placement="onboard", **WORK))
        handles.append(ours.robots[1].submit("classifier", placement="offload", **WORK))
    builtin.finish()
    ours.finish()
    for robot in (0, 1):  # the whole ledger: compute/classifier on board, radio tx and rx offloaded
        assert ours.robots[robot].energy() == builtin.robots[robot].energy()
    assert ledger_rows(ours, 0, "classifier") and ledger_rows(ours, 1, "tx")
    assert all(h.ready and h.delivered for h in handles[:-2])  # the two started at the end never arrive
    assert not any(h.ready for h in handles[-2:])
    assert [h.placement for h in handles[:2]] == ["onboard", "offload"]


def test_a_result_is_available_at_the_delivered_time_only():
    sim = mite.Simulation(example("offload_vs_onboard"), set={"/robots/1/tasks": []})
    handle = sim.robots[1].submit("policy", placement="offload", result="go left", **WORK)
    assert not handle.ready
    with pytest.raises(RuntimeError):
        handle.result
    sim.step(0.001)
    assert not handle.ready  # 131072 bits up take longer than a millisecond
    sim.run_until(3.0)
    assert handle.ready and handle.result == "go left"
    assert 0.001 < handle.latency < 3.0 and math.isclose(handle.arrived_at, handle.latency)


def test_bad_submissions_raise_value_error():
    sim = mite.Simulation(example("offload_vs_onboard"))
    robot = sim.robots[0]
    for bad in (dict(macs=-1), dict(macs=1.5), dict(macs=1, precision="fp16"), dict(macs=1, placement="cloud"),
                dict(macs=1, min_battery_fraction=2.0), dict(macs=1, deadline_s=-1.0)):
        with pytest.raises(ValueError):
            robot.submit("policy", **bad)
    with pytest.raises(ValueError):
        robot.submit("classifier", macs=1)  # the robot's own task has the name
    assert sim.finish()["trace_hash"] == mite.run(example("offload_vs_onboard"))["trace_hash"]


def test_a_mite_network_is_counted_by_mite():
    classifier = mite.load_classifier(SOURCE_DIR / "models" / "microbotnet-x032-fashion-mnist" / "weights.safetensors")
    frame = np.zeros((64, 64), dtype=np.uint8)
    frame[16:48, 24:40] = 200
    answer = classifier.classify(frame)
    assert 0 <= answer["label"] < classifier.classes and math.isclose(sum(answer["probabilities"]), 1.0, rel_tol=1e-5)
    assert answer["ops"].macs_fp32 > 100000  # MicroBotNet x0.32: about 0.8 M MACs
    sim = mite.Simulation(example("explore"))
    sim.run_until(0.5)
    handle = sim.robots[0].classify("my_net", classifier, frame=frame)
    sim.step(0.5)
    assert handle.ready and handle.result["label"] == answer["label"]
    rows = {e["unit"]: e["count"] for e in ledger_rows(sim, 0, "my_net") if e["category"] == "compute"}
    assert rows["mac_fp32"] == answer["ops"].macs_fp32 and rows["elementwise_op"] == answer["ops"].elementwise_ops
