"""A PyTorch policy flies the quadrotor to goals, improved by the cross-entropy method in simulated
time, its MACs charged on board.

The quadrotor (quadrotor_hover.json's, in "control": "mission", with its altimeter and an
`estimator` task: its IMU propagated, its height corrected by the altimeter, and its controllers
fly towards the goal it is given on that estimate) is commanded every 0.1 s by a small MLP: from
the goal error of its estimated pose, its estimated velocity and the mean of its IMU's specific
force since the last step, it picks a goal offset of at most 0.4 m. Neither the policy nor the
controllers read the true state; only the score (the true distance to the goal at the end) does.
Each call is charged as the network's fp32 MACs (robot.submit), the estimator's work as its own
task. The cross-entropy method samples weight vectors around a mean, keeps the best, and moves
the mean.

    PYTHONPATH=build/release/python python3 python/examples/torch_policy.py --iterations 4
"""
import argparse
import json
import pathlib

import numpy as np
import torch

import mite

ROOT = pathlib.Path(__file__).resolve().parents[2]
GOALS = ((0.6, 0.2), (-0.3, 0.5))
PERIOD_S = 0.1
REACH_M = 0.4
SPEED_M_S = 0.3


def scenario(duration_s):
    d = json.loads((ROOT / "scenarios" / "examples" / "quadrotor_hover.json").read_text())
    robot = d["robots"][0]
    del robot["command"]
    robot.update(control="mission", linear_velocity_m_s=[0, 0, 0], body_rates_rad_s=[0, 0, 0])
    robot["altimeter"] = {"enabled": True}
    robot["tasks"] = [{"name": "estimator", "kind": "estimator", "period_s": PERIOD_S}]
    d["duration_s"] = duration_s
    return d


def make_policy():
    torch.manual_seed(0)
    return torch.nn.Sequential(torch.nn.Linear(6, 16), torch.nn.Tanh(), torch.nn.Linear(16, 2), torch.nn.Tanh())


def macs_of(policy):
    return sum(m.in_features * m.out_features for m in policy if isinstance(m, torch.nn.Linear))


def episode(policy, weights, goal, duration_s):
    """Flies to `goal` on the robot's estimate; returns (final true distance m, energy J, the
    policy's compute J)."""
    torch.nn.utils.vector_to_parameters(torch.as_tensor(weights, dtype=torch.float32), policy.parameters())
    sim = mite.Simulation(scenario(duration_s))
    robot = sim.robots[0]
    macs = macs_of(policy)
    sim.step(PERIOD_S)  # the robot holds where it starts; its estimate begins with the first IMU sample
    while not sim.done:
        state = robot.estimated_state()  # the estimator's, from its first IMU sample on
        imu = robot.imu()
        force = imu[:, 1:3].mean(axis=0) if len(imu) else np.zeros(2)
        x, y = state["position_m"][:2]
        inputs = [goal[0] - x, goal[1] - y, *state["linear_velocity_m_s"][:2], *(force / 9.81)]
        with torch.no_grad():
            offset = policy(torch.tensor(inputs, dtype=torch.float32)).numpy().astype(np.float64) * REACH_M
        robot.submit("policy", macs=macs, precision="fp32")  # its MACs, on board, now
        robot.command((x + offset[0], y + offset[1]), speed=SPEED_M_S)
        sim.step(PERIOD_S)
    x, y = robot.state()["position_m"][:2]  # the score, never an input
    report = sim.finish()
    entries = report["robots"][0]["energy"]
    policy_j = sum(e["energy_j"] for e in robot.energy()["entries"] if e["component"] == "policy")
    return float(np.hypot(goal[0] - x, goal[1] - y)), entries["total_j"], policy_j


def evaluate(policy, weights, duration_s):
    runs = [episode(policy, weights, goal, duration_s) for goal in GOALS]
    return -float(np.mean([r[0] for r in runs])), runs


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=4)
    parser.add_argument("--population", type=int, default=8)
    parser.add_argument("--elite", type=int, default=2)
    parser.add_argument("--duration", type=float, default=3.0, help="simulated seconds per episode")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    policy = make_policy()
    mean = torch.nn.utils.parameters_to_vector(policy.parameters()).detach().numpy().astype(np.float64)
    sigma = np.full_like(mean, 0.5)
    rng = np.random.default_rng(args.seed)
    print("policy: %d parameters, %d fp32 MACs per call at %.0f Hz" % (mean.size, macs_of(policy), 1 / PERIOD_S))
    for iteration in range(args.iterations):
        samples = mean + sigma * rng.standard_normal((args.population, mean.size))
        scored = sorted(((evaluate(policy, w, args.duration), i) for i, w in enumerate(samples)), key=lambda s: -s[0][0])
        elite = samples[[i for _, i in scored[:args.elite]]]
        mean, sigma = elite.mean(axis=0), elite.std(axis=0) + 0.05
        (best, runs), _ = scored[0]
        print("iteration %d: best mean distance to goal %.3f m; energy per episode %.3f J (policy compute %.3g J)"
              % (iteration, -best, np.mean([r[1] for r in runs]), np.mean([r[2] for r in runs])))
    final, runs = evaluate(policy, mean, args.duration)
    print("final mean policy: distance %.3f m, energy per episode %.3f J (policy compute %.3g J)"
          % (-final, np.mean([r[1] for r in runs]), np.mean([r[2] for r in runs])))


if __name__ == "__main__":
    main()
