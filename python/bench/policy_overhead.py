"""The cost of a Python policy in the loop (docs/PERFORMANCE.md, "Python policy at 20 Hz"): the
closed-loop explore mission with its rig commanded from Python at 20 Hz of simulated time (a
lawn-mower policy on the mission's estimate, going home when the mission says so) against the
same commands replayed on the C++ side (Robot.command(..., at=t): scheduled as events, the run
then finished without Python). Both give the same trace hash (checked); the wall and CPU times
(of the process: the simulation runs on the calling thread) are the medians of --repeats runs of
each, interleaved.

    PYTHONPATH=build/release/python python3 python/bench/policy_overhead.py --repeats 5
"""
import argparse
import math
import pathlib
import statistics
import time

import mite

SCENARIO = pathlib.Path(__file__).resolve().parents[2] / "scenarios" / "examples" / "explore.json"
PERIOD_S = 0.05  # 20 Hz
SPEED_M_S = 0.12
HOME = (-0.5, -0.5)
LANES = [(-0.7, -0.8), (1.7, -0.8), (1.7, -0.3), (-0.7, -0.3), (-0.7, 0.2), (1.7, 0.2), (1.7, 0.7), (-0.7, 0.7)]


def clocks():
    return time.perf_counter(), time.process_time()


def since(start):
    wall, cpu = clocks()
    return wall - start[0], cpu - start[1]


def python_policy(settings):
    """Runs the mission with the policy in the loop; returns ((wall s, CPU s), commands, trace hash)."""
    start = clocks()
    sim = mite.Simulation(SCENARIO, set=settings)
    robot = sim.robots[0]
    robot.take_control()
    commands, lane = [], 0
    while not sim.done:
        here = (robot.estimated_state() or robot.state())["position_m"]  # no estimate before the first IMU sample
        mission = robot.mission()
        goal = LANES[lane]
        if mission is not None and mission["phase"] == "returning":
            goal = HOME
        elif math.hypot(goal[0] - here[0], goal[1] - here[1]) < 0.1:
            lane = (lane + 1) % len(LANES)
            goal = LANES[lane]
        robot.command(goal, speed=SPEED_M_S)
        commands.append((sim.time_ns, goal))
        sim.step(PERIOD_S)
    report = sim.finish()
    return since(start), commands, report["trace_hash"]


def replayed(settings, commands):
    start = clocks()
    sim = mite.Simulation(SCENARIO, set=settings)
    robot = sim.robots[0]
    robot.take_control()
    for t_ns, goal in commands:
        robot.command(goal, speed=SPEED_M_S, at=t_ns * 1e-9)
    report = sim.finish()
    return since(start), report["trace_hash"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--duration", type=float, default=None, help="simulated seconds (default: the scenario's 90)")
    args = parser.parse_args()
    settings = {} if args.duration is None else {"/duration_s": args.duration}
    live_times, replay_times = [], []
    for _ in range(args.repeats):
        wall, commands, live_hash = python_policy(settings)
        live_times.append(wall)
        wall, replay_hash = replayed(settings, commands)
        replay_times.append(wall)
        if replay_hash != live_hash:
            raise SystemExit("the replay's trace hash %s is not the live run's %s" % (replay_hash, live_hash))
    print("commands: %d (%.0f simulated s at %.0f Hz); trace hash %s, the same in both"
          % (len(commands), len(commands) * PERIOD_S, 1 / PERIOD_S, live_hash))
    for k, clock in enumerate(("wall", "CPU")):
        live = statistics.median(t[k] for t in live_times)
        replay = statistics.median(t[k] for t in replay_times)
        print("%-4s python policy median %.2f s of %s" % (clock, live, ", ".join("%.2f" % t[k] for t in live_times)))
        print("%-4s C++ replay    median %.2f s of %s" % (clock, replay, ", ".join("%.2f" % t[k] for t in replay_times)))
        print("%-4s overhead %+.1f %%" % (clock, 100 * (live / replay - 1)))

if __name__ == "__main__":
    main()
