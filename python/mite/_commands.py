"""Checks of a motion command's values (robot.command, MissionEnv.step): everything is refused
with a ValueError before anything reaches the simulation."""
import math
import numbers


def finite_number(value, what):
    """A real, finite number as a float (not a bool, not a string, not a NumPy array)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError("%s: expected a number, got %r" % (what, value))
    value = float(value)
    if not math.isfinite(value):
        raise ValueError("%s: expected a finite number, got %r" % (what, value))
    return value


def goal_xy(goal):
    """A ground-plane goal (x, y) in world metres: exactly two finite numbers."""
    if isinstance(goal, (str, bytes, dict)) or not hasattr(goal, "__len__"):
        raise ValueError("goal: expected (x, y) in metres, got %r" % (goal,))
    if hasattr(goal, "shape") and tuple(goal.shape) != (2,):
        raise ValueError("goal: expected shape (2,), got %s" % (tuple(goal.shape),))
    if len(goal) != 2:
        raise ValueError("goal: expected (x, y), 2 numbers, got %d" % len(goal))
    return finite_number(goal[0], "goal x"), finite_number(goal[1], "goal y")


def speed(value):
    value = finite_number(value, "speed")
    if not 0 < value <= 100:
        raise ValueError("speed: expected a number in (0, 100] m/s, got %r" % value)
    return value


def yaw(value):
    return None if value is None else finite_number(value, "yaw")
