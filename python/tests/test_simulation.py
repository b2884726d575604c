"""mite.Simulation: stepping gives mite run's bits; what a robot shows is what mite shows."""
import math
import threading
import time

import numpy as np
import pytest
from PIL import Image

import mite
from conftest import cli, example, golden_hash


def test_stepping_in_pieces_gives_the_golden_hash():
    sim = mite.Simulation(example("camera_rig"))
    while not sim.done:
        sim.step(0.0137)  # not a multiple of the physics step or the frame period
    assert sim.finish()["trace_hash"] == golden_hash("camera_rig")


def test_a_mission_stepped_in_pieces_ends_where_mite_run_ends_it():
    # explore's mission ends at home at 33.7 s of its 90: the run ends there, stepped or not.
    sim = mite.Simulation(example("explore"))
    while not sim.done:
        sim.step(0.5)
    assert sim.time == pytest.approx(33.7) and sim.robots[0].mission()["phase"] == "ended"
    sim.step(1.0)  # nothing more happens
    assert sim.time == pytest.approx(33.7)
    assert sim.finish()["trace_hash"] == golden_hash("explore")


def test_two_simulations_stepped_alternately_give_their_own_hashes():
    # tumble's boxes make ODE draw from its process-wide random state (sim/world.cpp saves and
    # restores it per world); explore_quadrotor renders and reads its IMU.
    a, b = mite.Simulation(example("tumble")), mite.Simulation(example("explore_quadrotor"))
    while not (a.done and b.done):
        for sim in (a, b):
            if not sim.done:
                sim.step(0.05)
    assert a.finish()["trace_hash"] == golden_hash("tumble")
    assert b.finish()["trace_hash"] == golden_hash("explore_quadrotor")


def read_png(path):
    return np.asarray(Image.open(path))


def test_frames_are_the_bits_mite_render_writes(tmp_path):
    sim = mite.Simulation(example("camera_rig"))
    sim.run_until(0.0)  # the first exposure, at t = 0: the camera's first noise, as mite render's
    first = sim.robots[0].frame
    cli("render", example("camera_rig"), "--at", "0", "--out", tmp_path / "t0.png")
    assert first.dtype == np.uint8 and first.shape == (128, 128)
    assert np.array_equal(first, read_png(tmp_path / "t0.png"))
    sim.run_until(1.5)
    cli("render", example("camera_rig"), "--at", "1.5", "--out", tmp_path / "t1.png")
    assert np.array_equal(sim.robots[0].render(), read_png(tmp_path / "t1-clean.png"))
    assert not np.array_equal(sim.robots[0].render(noise=True), sim.robots[0].render())
    assert sim.finish()["trace_hash"] == golden_hash("camera_rig")  # rendering left the run alone


def test_labels_line_up_with_the_frame():
    sim = mite.Simulation(example("explore"))
    sim.run_until(1.0)
    robot = sim.robots[0]
    labels = robot.labels()
    assert labels["object_id"].shape == robot.frame.shape and labels["object_id"].dtype == np.uint32
    seen = set(np.unique(labels["object_id"]))
    assert 1 in seen and len(seen - {0, 1}) >= 1  # the ground (id 1) and some obstacles
    assert (labels["object_id"][-1] == 1).all()  # the bottom row looks at the ground
    with pytest.raises(ValueError):
        mite.Simulation(example("slide")).robots[0].labels()  # no camera


def test_imu_gives_the_samples_since_the_last_call():
    sim = mite.Simulation(example("quadrotor_hover"))
    sim.run_until(0.1)
    samples = sim.robots[0].imu()
    assert samples.shape == (51, 7)  # 500 Hz from t = 0
    # Due at 0, 2 ms, ...; the one due at 0 is served after the first physics step (1 ms).
    assert samples[0, 0] == 0.001 and math.isclose(samples[-1, 0], 0.1)
    assert abs(np.mean(samples[:, 3]) - 9.81) < 0.5  # hovering: the accelerometer holds up g
    assert sim.robots[0].imu().shape == (0, 7)
    sim.step(0.01)
    assert sim.robots[0].imu().shape == (5, 7)


def test_state_and_energy_as_the_report_gives_them():
    sim = mite.Simulation(example("explore_offload"))
    sim.run_until(1.0)
    robot = sim.robots[0]
    early = robot.energy()
    assert early["total_j"] > 0 and set(early["by_category"]) >= {"compute", "sensing", "radio", "actuation", "idle"}
    report = sim.finish()
    final = report["robots"][0]
    assert robot.state()["position_m"] == tuple(final["final"]["position_m"])
    ledger = robot.energy()
    assert math.isclose(ledger["total_j"], final["energy"]["total_j"], rel_tol=1e-12)
    assert ledger["total_j"] > early["total_j"]
    components = {(e["category"], e["component"]) for e in ledger["entries"]}
    assert ("sensing", "camera") in components


def test_bad_steps_raise_value_error_and_leave_the_run_alone():
    sim = mite.Simulation(example("slide"))
    sim.step(0.1)
    for bad in (0, -0.1, float("nan"), float("inf"), "0.1", 1e-12):
        with pytest.raises(ValueError):
            sim.step(bad)
    with pytest.raises(ValueError):
        sim.run_until(0.05)  # before now
    assert sim.time == pytest.approx(0.1)
    assert sim.finish()["trace_hash"] == golden_hash("slide")
    with pytest.raises(RuntimeError):
        sim.step(0.1)


def test_stepping_releases_the_gil():
    # A thread notes the time as it spins. Holding the GIL, a step would let it run only before
    # and after the call, never in the middle of it.
    sim = mite.Simulation(example("explore_swarm"))
    stop, times = threading.Event(), []

    def spin():
        while not stop.is_set():
            times.append(time.monotonic())
            for _ in range(1000):
                pass

    thread = threading.Thread(target=spin)
    thread.start()
    start = time.monotonic()
    sim.run_until(3.0)
    end = time.monotonic()
    stop.set()
    thread.join()
    assert end - start > 0.2, "the step was too short to tell"
    assert any(start + 0.05 < t < end - 0.05 for t in times)


def test_divergence_raises_simulation_failure_and_writes_nothing(tmp_path):
    diverge = {"/physics/max_speed_m_s": 0.5}  # tumble's boxes fall faster (tests/scenarios/cli_test.cpp)
    with pytest.raises(mite.SimulationFailure, match="physics diverged: body '"):
        mite.run(example("tumble"), set=diverge, out=tmp_path / "run")
    assert not (tmp_path / "run" / "report.json").exists()
    sim = mite.Simulation(example("tumble"), set=diverge, out=tmp_path / "sim")
    with pytest.raises(mite.SimulationFailure):
        while not sim.done:
            sim.step(0.1)
    with pytest.raises(RuntimeError, match="cannot go on"):
        sim.step(0.1)
