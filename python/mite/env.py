"""mite.env.MissionEnv: a Gymnasium-style environment around a robot in mission control.

The agent picks a ground-plane goal every ``control_period_s`` of simulated time; the robot's
mission task keeps estimating, mapping and finding (and charging that work) while its own
commands are dropped (Robot.take_control). It subclasses ``gymnasium.Env`` when gymnasium is
importable and works the same without it (spaces are then mite.env.Box)."""
import math

import numpy as np

from . import _commands
from ._simulation import Simulation

try:  # optional: the environment is the same with or without it
    import gymnasium as _gym
    from gymnasium import spaces as _spaces
except ImportError:  # pragma: no cover - depends on the machine
    _gym, _spaces = None, None


class Box:
    """A box of real vectors, as gymnasium.spaces.Box describes one: ``shape``, ``dtype``,
    ``low`` and ``high`` (arrays of that shape; +-inf where unbounded)."""

    def __init__(self, low, high, shape, dtype=np.float64):
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
        self._rng = np.random.default_rng(0)

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and np.all(np.isfinite(x)) and np.all(x >= self.low) and np.all(x <= self.high)

    def sample(self):
        """Uniform in the box (its bounded dimensions; unbounded ones from a unit normal)."""
        bounded = np.isfinite(self.low) & np.isfinite(self.high)
        out = self._rng.standard_normal(self.shape)
        out[bounded] = self._rng.uniform(self.low[bounded], self.high[bounded])
        return out.astype(self.dtype)

    def __repr__(self):
        return "Box(%s, %s, %s, %s)" % (self.low.min(), self.high.max(), self.shape, self.dtype)


def _box(low, high, shape):
    if _spaces is not None:
        return _spaces.Box(low=np.asarray(low, np.float64), high=np.asarray(high, np.float64), shape=shape, dtype=np.float64)
    return Box(low, high, shape)


# What each element of the observation is (float64).
OBSERVATION = ("x_m", "y_m", "yaw_rad", "vx_m_s", "vy_m_s", "battery_fraction", "estimated_coverage",
               "targets_believed_found", "returning", "time_fraction")
_INF = math.inf
_OBSERVATION_LOW = (-_INF, -_INF, -math.pi, -_INF, -_INF, 0, 0, 0, 0, 0)
_OBSERVATION_HIGH = (_INF, _INF, math.pi, _INF, _INF, 1, 1, 1, 1, 1)


def mission_progress(before, after):
    """The default reward: 10 x the newly covered share of the arena's free floor (the camera's
    true footprint) + 1 per target newly found (correctly: a card of its class within 0.5 m)
    - 0.1 per joule the robot spent meanwhile. ``before`` and ``after`` are Robot.mission()
    rows; the weights make a full search (coverage ~0.7, two targets, ~2 J) worth about 9."""
    return (10.0 * (after["coverage"] - before["coverage"]) + (after["targets_found"] - before["targets_found"])
            - 0.1 * (after["energy_j"]["total"] - before["energy_j"]["total"]))


def _yaw(q):
    w, x, y, z = q
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


class MissionEnv(_gym.Env if _gym is not None else object):
    """``MissionEnv(scenario, robot=0, control_period_s=0.1, speed_m_s=0.12, reward=None,
    seed=None, set=None)``. The robot (index) must have "control": "mission" and a mission task.

    - action: float64 (2,), a goal (x, y) in world metres inside the mission's arena
      (``action_space.low`` / ``high``); each step commands it at ``speed_m_s``.
    - observation: float64 (10,), named in mite.env.OBSERVATION: the feedback pose (the
      mission's estimate; the truth with state_source "truth"), battery fraction, the robot's
      own map coverage, the share of target classes it believes found, returning (0/1), the
      share of the duration gone.
    - reward: ``reward(before, after)`` of two Robot.mission() rows, mission_progress by default.
    - terminated: the mission ended (home after its return, or the battery empty); truncated:
      the scenario's duration was reached first. info: time_s, the mission row (without
      top_down), phase, true_position_m.
    """

    metadata = {"render_modes": []}

    def __init__(self, scenario, robot=0, control_period_s=0.1, speed_m_s=0.12, reward=None, seed=None, set=None):
        self._scenario, self._set, self._seed = scenario, set, seed
        self.robot_index = robot
        self.control_period_s = _commands.finite_number(control_period_s, "control_period_s")
        if self.control_period_s < 1e-3:
            raise ValueError("control_period_s: expected at least 0.001 s, got %r" % control_period_s)
        self.speed_m_s = _commands.speed(speed_m_s)
        self.reward_fn = reward or mission_progress
        self.sim = None
        first = self._start(seed)  # the arena bounds come from the mission itself
        arena = first["top_down"]
        self.action_space = _box(arena["arena_min_m"], arena["arena_max_m"], (2,))
        self.observation_space = _box(_OBSERVATION_LOW, _OBSERVATION_HIGH, (len(OBSERVATION),))

    def _start(self, seed):
        self.sim = Simulation(self._scenario, seed=seed, set=self._set)
        if not 0 <= self.robot_index < len(self.sim.robots):
            raise ValueError("robot: expected an index in [0, %d), got %r" % (len(self.sim.robots), self.robot_index))
        self.robot = self.sim.robots[self.robot_index]
        if not self.robot.driven_by_mission:
            raise ValueError("robot %r: MissionEnv needs \"control\": \"mission\" and a mission task (/robots/%d)"
                             % (self.robot.name, self.robot_index))
        self.robot.take_control()
        self.sim.run_until(0.0)  # the mission's first period
        self._row = self.robot.mission()
        return self.robot.mission(top_down=True)

    def reset(self, seed=None, options=None):
        """A new episode from t = 0; ``seed`` replaces the scenario's (None: the seed given to the
        constructor, else the scenario's own). The same seed gives the same episode, bit for bit."""
        self._start(self._seed if seed is None else seed)
        return self._observation(), self._info()

    def step(self, action):
        if self.sim is None or self.sim.report is not None:
            raise RuntimeError("call reset() first")
        goal = self._action(action)
        if self.sim.done:
            raise RuntimeError("the episode is over: call reset()")
        before = self._row
        self.robot.command(goal, speed=self.speed_m_s)
        self.sim.step(self.control_period_s)
        self._row = self.robot.mission() or before
        info = self._info()
        terminated = info["phase"] == "ended"
        truncated = not terminated and self.sim.done
        return self._observation(), float(self.reward_fn(before, self._row)), terminated, truncated, info

    def _action(self, action):
        a = np.asarray(action)
        if a.shape != (2,):
            raise ValueError("action: expected shape (2,) (a goal x, y in metres), got %s" % (a.shape,))
        if not (np.issubdtype(a.dtype, np.floating) or np.issubdtype(a.dtype, np.integer)):
            raise ValueError("action: expected real numbers, got dtype %s" % a.dtype)
        x, y = _commands.goal_xy(a.astype(np.float64))
        low, high = self.action_space.low, self.action_space.high
        if not (low[0] <= x <= high[0] and low[1] <= y <= high[1]):
            raise ValueError("action: goal (%g, %g) is outside the arena [%s, %s]" % (x, y, list(low), list(high)))
        return x, y

    def _observation(self):
        estimate = self.robot.estimated_state() or self._truth()
        row = self._row
        believed = {f["class"] for f in row["finds"] if f["target"]}
        return np.array([
            estimate["position_m"][0], estimate["position_m"][1], _yaw(estimate["orientation_wxyz"]),
            estimate["linear_velocity_m_s"][0], estimate["linear_velocity_m_s"][1],
            self.robot.battery_fraction, row["estimated_coverage"],
            len(believed) / max(1, row["targets_total"]), 1.0 if row["phase"] == "returning" else 0.0,
            min(1.0, self.sim.time / self.sim.duration)], dtype=np.float64)

    def _truth(self):
        return self.robot.state()

    def _info(self):
        return {"time_s": self.sim.time, "mission": self._row, "phase": self._row["phase"],
                "true_position_m": self.robot.state()["position_m"]}

    def close(self):
        self.sim = None
