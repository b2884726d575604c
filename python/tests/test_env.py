"""mite.env.MissionEnv: spaces described, episodes repeat under a seed, actions checked,
termination at the mission's end, truncation at the duration."""
import numpy as np
import pytest

import mite
from mite.env import OBSERVATION, MissionEnv
from conftest import example


def short_env(duration_s, **kw):
    return MissionEnv(example("explore"), set={"/duration_s": duration_s}, **kw)


def test_spaces_are_described():
    env = short_env(1.0)
    assert env.action_space.shape == (2,) and env.action_space.dtype == np.float64
    assert list(env.action_space.low) == [-1.0, -1.1] and list(env.action_space.high) == [2.0, 1.1]  # explore's arena
    assert env.observation_space.shape == (len(OBSERVATION),) and env.observation_space.dtype == np.float64
    obs, info = env.reset()
    assert obs.shape == env.observation_space.shape and env.observation_space.contains(obs)
    assert info["phase"] == "search" and info["time_s"] == 0.0
    assert env.action_space.contains(env.action_space.sample())


def episode(env, seed, steps):
    obs, _ = env.reset(seed=seed)
    trajectory, rewards = [obs], []
    for k in range(steps):
        obs, reward, terminated, truncated, info = env.step(np.array([0.5 + 0.1 * (k % 3), 0.2]))
        trajectory.append(obs)
        rewards.append(reward)
        if terminated or truncated:
            break
    return np.array(trajectory), rewards, env.sim.trace_hash


def test_the_same_seed_gives_the_same_episode():
    env = short_env(3.0, control_period_s=0.1)
    a, b, c = episode(env, 4, 20), episode(env, 4, 20), episode(env, 5, 20)
    assert np.array_equal(a[0], b[0]) and a[1] == b[1] and a[2] == b[2]
    assert a[2] != c[2]  # another seed: another camera noise, another estimate
    assert sum(a[1]) != 0 and a[0][-1][0] > a[0][0][0]  # it moved towards the goal and was rewarded


def test_bad_actions_raise_value_error_and_leave_the_episode_alone():
    env = short_env(2.0)
    env.reset()
    env.step([0.0, 0.0])
    before, t = env.sim.trace_hash, env.sim.time
    for bad in ([0.0], [0.0, 0.0, 0.0], [[0.0, 0.0]], [np.nan, 0.0], [0.0, np.inf], ["a", "b"], [5.0, 0.0], None):
        with pytest.raises(ValueError):
            env.step(bad)
    assert env.sim.trace_hash == before and env.sim.time == t


def test_a_custom_reward_and_truncation_at_the_duration():
    env = short_env(1.0, control_period_s=0.25, reward=lambda before, after: after["at_s"] - before["at_s"])
    env.reset()
    results = [env.step([0.0, 0.0]) for _ in range(4)]
    assert [r[1] for r in results] == pytest.approx([0.2, 0.3, 0.2, 0.3])  # the mission's periods are 0.1 s
    assert [r[3] for r in results] == [False, False, False, True] and not any(r[2] for r in results)
    with pytest.raises(RuntimeError, match="reset"):
        env.step([0.0, 0.0])


def test_the_episode_terminates_when_the_battery_empties():
    env = MissionEnv(example("explore"), set={"/duration_s": 20.0, "/robots/0/battery/capacity_j": 0.05})
    env.reset()
    for _ in range(200):
        obs, reward, terminated, truncated, info = env.step([1.5, 0.5])
        if terminated or truncated:
            break
    assert terminated and not truncated and info["phase"] == "ended"
    assert obs[OBSERVATION.index("battery_fraction")] == 0.0 and env.sim.time < 20.0


def test_a_robot_without_a_mission_is_refused():
    with pytest.raises(ValueError, match="mission task"):
        MissionEnv(example("explore"), set={"/robots/0/tasks": []})
    with pytest.raises(ValueError, match="control_period_s"):
        short_env(1.0, control_period_s=0.0)


def test_the_episode_terminates_when_the_mission_ends_at_home():
    # Under the agent's control the mission still decides when to return (here: nothing left to
    # explore that it can reach) and ends once the agent has brought it home.
    env = MissionEnv(example("explore"), set={"/duration_s": 30.0})
    obs, _ = env.reset()
    for _ in range(300):
        goal = [-0.5, -0.5] if obs[OBSERVATION.index("returning")] else [1.0, 0.5]
        obs, reward, terminated, truncated, info = env.step(goal)
        if terminated or truncated:
            break
    assert terminated and not truncated and info["mission"]["end"] == "home"
    assert info["mission"]["return"]["reason"] == "explored" and env.sim.time < 30.0
    final = env.sim.finish()["robots"][0]["mission"][0]  # the run ended there, as observed
    assert {k: v for k, v in final.items() if k != "top_down"} == {k: v for k, v in info["mission"].items()
                                                                   if k not in ("at_s", "phase")}
