"""mite from Python: whole runs (run, validate, sweep) with the CLI's bits, and a Simulation
stepped from Python with each robot's state, frames, IMU and energy ledger, commands to a robot
in mission control, and mite.env.MissionEnv (Gymnasium-style). docs/PYTHON.md."""
from ._errors import InvalidScenario, SimulationFailure
from ._runs import run, sweep, validate
from ._mite import OpCounts
from ._simulation import Handle, Robot, Simulation
from . import env

__all__ = ["OpCounts", "load_classifier", "Handle", "InvalidScenario", "SimulationFailure", "Robot", "Simulation", "run", "sweep", "validate", "env"]


def load_classifier(path):
    """A trained mite network (weights.safetensors written by ``mite train``, e.g. models/*/):
    ``classify(frame)`` answers and counts its MACs and operations; Robot.classify charges them."""
    import os
    from ._mite import load_classifier as _load
    return _load(os.fspath(path))
