"""robot.command / hold for a robot in mission control: validation, who wins against a mission
task, the estimated state and the mission's observation, reaching a goal from Python, and the
same commands at the same simulated times from Python and from the C++ side giving the same bits."""
import math
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import mite
from conftest import example

# explore's rig ("control": "mission") without its tasks: nobody else commands it, and its
# controllers read the true state.
FREE_RIG = {"/robots/0/tasks": [], "/duration_s": 12.0}


def free_rig(**extra):
    sim = mite.Simulation(example("explore"), set=dict(FREE_RIG, **extra))
    return sim, sim.robots[0]


def distance_to(robot, goal):
    x, y, _ = robot.state()["position_m"]
    return math.hypot(x - goal[0], y - goal[1])


def test_bad_commands_raise_value_error_and_leave_the_run_alone():
    sim, robot = free_rig()
    sim.step(0.5)
    before = sim.trace_hash
    bad_goals = [(1.0,), (1.0, 2.0, 3.0), (float("nan"), 0.0), (0.0, float("inf")), ("1", 0.0), (True, 0.0), "ab",
                 None, 3.0, np.zeros((2, 1)), np.array([0.0, np.nan])]
    for goal in bad_goals:
        with pytest.raises(ValueError):
            robot.command(goal)
    for bad in (0, -0.1, float("nan"), float("inf"), "fast", 1e9):
        with pytest.raises(ValueError):
            robot.command((0.0, 0.0), speed=bad)
    for bad in (float("nan"), "north", float("-inf")):
        with pytest.raises(ValueError):
            robot.command((0.0, 0.0), yaw=bad)
    with pytest.raises(ValueError):
        robot.command((0.0, 0.0), at=0.1)  # before now
    assert sim.trace_hash == before and sim.time == pytest.approx(0.5)
    robot.command(np.array([0.2, 0.1]), speed=np.float64(0.3), yaw=0.5)  # NumPy numbers are numbers
    assert sim.trace_hash != before  # a command is recorded in the trace


def test_a_scripted_robot_or_a_plain_body_refuses_commands():
    sim = mite.Simulation(example("camera_rig"))  # a rig following its waypoints
    assert sim.robots[0].control == "script"
    with pytest.raises(ValueError, match='follows its script .*"control": "mission"'):
        sim.robots[0].command((0.0, 0.0))
    with pytest.raises(ValueError, match="not in mission control"):
        sim.robots[0].take_control()
    body = mite.Simulation(example("slide")).robots[0]
    assert body.control == "none"
    with pytest.raises(ValueError, match="plain body"):
        body.hold()


def test_a_robot_driven_by_its_mission_refuses_until_taken_over():
    sim = mite.Simulation(example("explore"))
    robot = sim.robots[0]
    assert robot.control == "mission" and robot.driven_by_mission
    with pytest.raises(ValueError, match="driven by its mission task .*take_control"):
        robot.command((0.0, 0.0))
    robot.take_control()
    assert not robot.driven_by_mission
    robot.hold()  # now accepted: the mission's own commands are dropped from here on
    sim.run_until(3.0)
    assert distance_to(robot, (-0.5, -0.5)) < 1e-3  # it held where it started (by its estimate)
    mission = robot.mission()
    assert mission["phase"] == "search" and mission["at_s"] == pytest.approx(3.0)
    assert mission["control_steps"] == 31  # the mission still runs every 0.1 s from t = 0
    assert 0 < mission["estimated_coverage"] < 0.2 and mission["battery_left_j"] < 5.0


def test_estimated_state_and_mission_observation_follow_the_run():
    sim = mite.Simulation(example("explore"))
    robot = sim.robots[0]
    assert robot.mission() is None  # before its first period ... (t = 0 runs at the first step)
    sim.run_until(4.0)
    estimate, truth = robot.estimated_state(), robot.state()
    assert estimate["time_s"] <= sim.time and estimate["time_s"] > sim.time - 0.01  # the last IMU sample's
    error = np.subtract(estimate["position_m"], truth["position_m"])
    assert 0 < np.linalg.norm(error) < 0.2  # an estimate, not the truth, and near it
    mission = robot.mission()
    assert mission["phase"] == "search" and mission["distance_m"] > 0.1
    assert set(mission) >= {"targets", "finds", "coverage", "estimated_coverage", "battery_left_j", "energy_j"}
    assert "top_down" not in mission and len(robot.mission(top_down=True)["top_down"]["true_path"]) == 41
    assert robot.battery_fraction == robot.energy()["battery"]["fraction"] < 1.0
    # Reading both changed nothing: the hash is that of a run that was never read.
    quiet = mite.Simulation(example("explore"))
    quiet.run_until(4.0)
    assert quiet.trace_hash == sim.trace_hash
    # Without an estimator (state_source "truth") there is no estimated state.
    oracle = mite.Simulation(example("explore"), set={"/robots/0/tasks/2/state_source": "truth"})
    oracle.run_until(0.5)
    assert oracle.robots[0].estimated_state() is None and oracle.robots[0].mission() is not None


def test_an_estimator_task_gives_a_robot_without_a_mission_its_estimate():
    # The quadrotor of torch_policy.py: no mission, its IMU and altimeter fused by an estimator
    # task; the controllers and the Python loop fly on that estimate.
    scenario = {"name": "estimated_hover", "seed": 5, "duration_s": 4.0, "physics": {"dt_s": 0.001},
                "robots": [{"name": "cf", "kind": "quadrotor", "control": "mission", "position_m": [0, 0, 0.45],
                            "altimeter": {"enabled": True},
                            "tasks": [{"name": "estimator", "kind": "estimator", "period_s": 0.1}]}]}
    sim = mite.Simulation(scenario)
    robot = sim.robots[0]
    assert robot.estimated_state() is None  # before the first IMU sample
    sim.step(0.05)
    goal = (0.3, 0.2)
    fly_to(robot, sim, goal, lambda: robot.estimated_state()["position_m"], until=4.0)
    estimate, truth = robot.estimated_state()["position_m"], robot.state()["position_m"]
    assert math.hypot(estimate[0] - goal[0], estimate[1] - goal[1]) < 0.03  # where it believes it is
    error = math.dist(estimate, truth)
    assert 0 < error < 0.1  # an estimate, not the truth, and near it
    row = sim.finish()["robots"][0]["estimator"][0]
    assert row["imu_samples"] == 2001 and row["altimeter_readings"] == 201
    assert row["position_error_m"] == pytest.approx(error, abs=1e-9)


def fly_to(robot, sim, goal, feedback, until):
    """A Python control loop at 20 Hz: command the goal from where the feedback says we are."""
    commands = []
    while sim.time < until and not sim.done:
        here = feedback()
        step_goal = goal if math.hypot(goal[0] - here[0], goal[1] - here[1]) > 0.02 else None
        if step_goal is None:
            robot.hold()
            commands.append((sim.time_ns, None))
        else:
            robot.command(step_goal, speed=0.25)
            commands.append((sim.time_ns, step_goal))
        sim.step(0.05)
    return commands


def test_a_python_loop_on_the_truth_brings_the_rig_to_its_goal():
    sim, robot = free_rig()
    goal = (0.4, 0.3)
    fly_to(robot, sim, goal, lambda: robot.state()["position_m"], until=10.0)
    assert distance_to(robot, goal) < 0.03


def test_a_python_loop_on_the_estimate_brings_the_rig_near_its_goal():
    sim = mite.Simulation(example("explore"), set={"/duration_s": 8.0})
    robot = sim.robots[0]
    robot.take_control()
    goal = (0.3, -0.2)
    sim.step(0.05)  # the estimate starts with the first IMU sample
    fly_to(robot, sim, goal, lambda: robot.estimated_state()["position_m"], until=8.0)
    estimate = robot.estimated_state()["position_m"]
    assert math.hypot(estimate[0] - goal[0], estimate[1] - goal[1]) < 0.03  # where it believes it is
    assert distance_to(robot, goal) < 0.15  # and where it is: off by its estimate's error


def test_the_same_commands_from_python_and_replayed_in_cpp_give_the_same_hash():
    live, robot = free_rig(**{"/duration_s": 6.0})
    commands = fly_to(robot, live, (0.4, 0.3), lambda: robot.state()["position_m"], until=6.0)
    live_hash = live.finish()["trace_hash"]
    replay, twin = free_rig(**{"/duration_s": 6.0})
    for t_ns, goal in commands:
        if goal is None:
            twin.hold(at=t_ns * 1e-9)
        else:
            twin.command(goal, speed=0.25, at=t_ns * 1e-9)
    assert replay.finish()["trace_hash"] == live_hash
    # and the commands matter: without the last few the hash differs
    other, third = free_rig(**{"/duration_s": 6.0})
    for t_ns, goal in commands[:-5]:
        third.hold(at=t_ns * 1e-9) if goal is None else third.command(goal, speed=0.25, at=t_ns * 1e-9)
    assert other.finish()["trace_hash"] != live_hash


def test_the_policy_overhead_benchmark_runs_and_its_replay_matches():
    bench = pathlib.Path(__file__).resolve().parents[1] / "bench" / "policy_overhead.py"
    r = subprocess.run([sys.executable, str(bench), "--repeats", "1", "--duration", "2"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr  # it exits non-zero when the replay's hash differs
    assert "commands: 40 (2 simulated s at 20 Hz)" in r.stdout and "wall overhead" in r.stdout
