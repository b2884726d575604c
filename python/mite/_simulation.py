"""mite.Simulation: a scenario run stepped from Python, and what each robot shows between steps.

Stepping runs mite's own event loop (the GIL released, so other Python threads go on); reading
never changes the run, so the same scenario and seed give the trace hash of ``mite run`` however
the run is stepped, and two Simulations stepped alternately give the hashes each gives alone."""
import json
import math
import os
import shutil
import tempfile

from . import _commands, _mite
from ._scenario import scenario_input

_PRECISIONS = ("fp32", "int8", "ternary")
_STATE_KEYS = (("position_m", 0, 3), ("orientation_wxyz", 3, 7), ("linear_velocity_m_s", 7, 10),
               ("angular_velocity_rad_s", 10, 13))
_ESTIMATE_KEYS = (("position_m", 0, 3), ("linear_velocity_m_s", 3, 6), ("orientation_wxyz", 6, 10))


def _nanoseconds(seconds, what):
    if isinstance(seconds, bool) or not isinstance(seconds, (int, float)) or not math.isfinite(seconds):
        raise ValueError("%s: expected a finite number of seconds, got %r" % (what, seconds))
    return int(round(seconds * 1e9))


class Robot:
    """One robot of a Simulation: ``sim.robots[i]``."""

    def __init__(self, sim, index):
        self._sim = sim
        self.index = index
        self.name = sim._core.robot_name(index)
        self.kind = sim._core.robot_kind(index)
        self.has_camera = sim._core.has_camera(index)

    def state(self):
        """The true state now (the physics body's; world frame): position_m, orientation_wxyz,
        linear_velocity_m_s, angular_velocity_rad_s, each a tuple."""
        values = self._sim._core.true_state(self.index)
        return {key: tuple(values[a:b]) for key, a, b in _STATE_KEYS}

    def estimated_state(self):
        """The state the robot's controllers act on as its estimator last set it (a mission's, or
        an `estimator` task's: IMU propagation corrected by the altimeter and each delivered VO
        pose, docs/MISSION.md): time_s, position_m, linear_velocity_m_s, orientation_wxyz. None
        without an estimator (no mission or estimator task, a mission's state_source "truth",
        where the controllers read the true state) and before the robot's first IMU sample."""
        estimate = self._sim._core.estimated_state(self.index)
        if estimate is None:
            return None
        time_ns, values = estimate
        out = {"time_s": time_ns * 1e-9}
        out.update({key: tuple(values[a:b]) for key, a, b in _ESTIMATE_KEYS})
        return out

    def mission(self, top_down=False):
        """The robot's mission as report.json's robots[].mission would give it after the mission's
        latest control period (the mission fields: targets and finds, coverage and
        estimated_coverage, battery_left_j, energy_j, return, ...), plus ``at_s`` (that period's
        time) and ``phase``: "search", "returning" or "ended" (at home or depleted). Without
        ``top_down`` (the paths and cells report.html draws). None without a mission task or
        before its first period."""
        observed = self._sim._core.mission(self.index, bool(top_down))
        if observed is None:
            return None
        at_ns, text, depleted = observed
        row = json.loads(text)
        row["at_s"] = at_ns * 1e-9
        if row["end"] in ("home", "depleted") or depleted:
            row["phase"] = "ended"
        else:
            row["phase"] = "returning" if row["return"]["reason"] else "search"
        return row

    @property
    def control(self):
        """Who decides where it goes (/robots/i/control): "script", "mission", or "none" (a plain
        body)."""
        return self._sim._core.control_mode(self.index)

    @property
    def driven_by_mission(self):
        """Its mission task commands it (until take_control())."""
        return self._sim._core.driven_by_mission(self.index)

    def take_control(self):
        """Python commands the robot from now on: its mission task goes on estimating, mapping,
        finding and charging its work, but its own commands are dropped (a mission ends when it
        is back home in its returning phase, at depletion or at the run's end)."""
        self._sim._check_running()
        self._sim._core.take_control(self.index)

    def command(self, goal, speed=0.2, yaw=None, at=None):
        """Steer towards ``goal`` (x, y) in world metres at ``speed`` m/s, holding heading ``yaw``
        (radians; None: face the direction of travel), for a robot with "control": "mission"
        (docs/ROBOTS.md, "Mission control"): applied now, after every event of the current time,
        or with ``at`` (seconds, not before now) as the last event at that simulated time. A
        wrong shape, NaN, inf or non-number raises ValueError, as does a robot that follows its
        script or is driven by its mission task; the simulation is then untouched."""
        x, y = _commands.goal_xy(goal)
        self._send(False, x, y, _commands.speed(speed), _commands.yaw(yaw), at)

    def hold(self, at=None):
        """Stay where it is (no goal), now or at ``at`` seconds."""
        self._send(True, 0.0, 0.0, 0.2, None, at)

    def _send(self, hold, x, y, speed, yaw, at):
        self._sim._check_running()
        if at is None:
            self._sim._core.command(self.index, hold, x, y, speed, yaw)
        else:
            self._sim._core.schedule_command(self.index, _nanoseconds(at, "at"), hold, x, y, speed, yaw)

    @property
    def exposures(self):
        """How many frames the camera has taken so far."""
        return self._sim._core.exposures(self.index)

    @property
    def frame(self):
        """The latest exposure as the robot's software sees it (noisy): a NumPy uint8 array
        (height, width), a copy; None before the first exposure."""
        return self._sim._core.latest_frame(self.index)

    def labels(self):
        """The label pass of the latest exposure's camera pose: {"object_id", "class_id"}, each a
        NumPy uint32 array (height, width) aligned with ``frame`` (other robots as they are now)."""
        object_id, class_id = self._sim._core.latest_labels(self.index)
        return {"object_id": object_id, "class_id": class_id}

    def render(self, noise=False):
        """What the camera sees now from the robot's current pose, as ``mite render --at NOW``
        renders it: noise-free (``mite render``'s NAME-clean.png), or with the noise the camera's
        next exposure would add if taken now. The run's own camera is not touched."""
        clean, noisy = self._sim._core.render_now(self.index)
        return noisy if noise else clean

    def imu(self):
        """The IMU samples taken since the last call, a float64 array (N, 7): time_s, specific
        force x y z (m/s^2) and angular rate x y z (rad/s), in the body frame."""
        return self._sim._core.take_imu(self.index)

    def energy(self):
        """The ledger as booked so far: total_j, by_category, entries (category, component, unit,
        count, energy_j) and battery (capacity_j, remaining_j, fraction, depleted_at_s; None for
        an unlimited supply). Constant draws are booked up to ``booked_until_s``: at every change
        of draw and every /outputs/energy_interval_s."""
        return json.loads(self._sim._core.energy(self.index))

    @property
    def battery(self):
        return self.energy()["battery"]

    @property
    def battery_fraction(self):
        """The battery's charge left as booked so far, in [0, 1]; 1 for an unlimited supply."""
        return self._sim._core.battery_fraction(self.index)

    def submit(self, name, macs=0, precision="int8", input_bits=0, output_bits=0, placement="onboard",
               elementwise_ops=0, ops=None, result=None, min_battery_fraction=0.2, deadline_s=None):
        """Charges the user's own computation now, through the placement machinery the built-in
        tasks use (docs/TASKS.md): ``macs`` multiply-accumulates at ``precision`` ("fp32", "int8",
        "ternary") plus ``elementwise_ops`` (or all of them as ``ops``, a mite.OpCounts), on
        board, offloaded (``input_bits`` up and ``output_bits`` down over the robot's radio), or
        "adaptive" (by ``min_battery_fraction`` and ``deadline_s``, a task's /adaptive keys). The
        energy is booked under ``name``. Returns a Handle whose ``result`` (the value passed
        here) is available once the simulation reaches the time the placement delivers it."""
        if not isinstance(name, str) or not name:
            raise ValueError("name: expected a non-empty string, got %r" % (name,))
        for key, value in (("macs", macs), ("input_bits", input_bits), ("output_bits", output_bits),
                           ("elementwise_ops", elementwise_ops)):
            if isinstance(value, bool) or not isinstance(value, int):
                raise ValueError("%s: expected an integer count, got %r" % (key, value))
        if ops is None:
            if precision not in _PRECISIONS:
                raise ValueError("precision: expected one of %s, got %r" % (", ".join(_PRECISIONS), precision))
            ops = _mite.OpCounts()
            setattr(ops, "macs_" + precision, macs)
            ops.elementwise_ops = elementwise_ops
        elif macs or elementwise_ops:
            raise ValueError("ops: give the counts either as ops or as macs/elementwise_ops, not both")
        if deadline_s is not None and (isinstance(deadline_s, bool) or not isinstance(deadline_s, (int, float))):
            raise ValueError("deadline_s: expected a number of seconds, got %r" % (deadline_s,))
        core = self._sim._core.submit(self.index, name, ops, input_bits, output_bits, placement,
                                      float(min_battery_fraction), deadline_s)
        return Handle(core, result)

    def classify(self, name, classifier, frame=None, placement="onboard", **rule):
        """A mite network (mite.load_classifier) on ``frame`` (default: the latest one), counted by
        mite as the classify task counts it, and charged as ``submit(name, ...)``; the handle's
        result is the classification (label, probabilities, ops, input_bits, output_bits)."""
        frame = self.frame if frame is None else frame
        if frame is None:
            raise ValueError("frame: the robot has taken no frame yet")
        answer = classifier.classify(frame)
        return self.submit(name, ops=answer["ops"], input_bits=answer["input_bits"], output_bits=answer["output_bits"],
                           placement=placement, result=answer, **rule)


class Handle:
    """A submitted computation (Robot.submit). ``ready`` once the simulation reached the time its
    result arrives; ``result`` then gives the value submitted with it (None if it was lost)."""

    def __init__(self, core, result):
        self._core = core
        self._result = result

    @property
    def placement(self):
        """Where it ran: "onboard" or "offload"."""
        return self._core.placement

    @property
    def ready(self):
        return self._core.arrived

    @property
    def delivered(self):
        """False when an offload transfer exhausted its retries: the result never came."""
        return self._core.arrived and self._core.delivered

    @property
    def submitted_at(self):
        return self._core.submitted_ns * 1e-9

    @property
    def arrived_at(self):
        """The simulated time the result arrived, in seconds; None until it did."""
        return self._core.arrived_ns * 1e-9 if self._core.arrived else None

    @property
    def latency(self):
        return None if not self._core.arrived else (self._core.arrived_ns - self._core.submitted_ns) * 1e-9

    @property
    def result(self):
        if not self._core.arrived:
            raise RuntimeError("the result is not there yet (submitted at %.9f s): step the simulation on" % self.submitted_at)
        return self._result if self._core.delivered else None


class Simulation:
    """``Simulation(scenario, seed=None, set=None, out=None)``: the scenario (a path or a dict, as
    for mite.run) built and ready at t = 0. ``out``: where finish() writes the run's outputs
    (report.json, energy CSVs, ...); a temporary folder, removed after, when None."""

    def __init__(self, scenario, seed=None, set=None, out=None):
        data = scenario_input(scenario, seed, set)
        self._scratch = None
        if out is None:
            self._scratch = tempfile.mkdtemp(prefix="mite-sim-")
            out = os.path.join(self._scratch, "out")
        self.out = os.fspath(out)
        self._core = _mite.Simulation(data, self.out)
        self.robots = [Robot(self, i) for i in range(self._core.robot_count)]
        self.report = None

    @property
    def time(self):
        """Simulated time now, in seconds."""
        return self._core.now_ns * 1e-9

    @property
    def time_ns(self):
        return self._core.now_ns

    @property
    def duration(self):
        return self._core.duration_ns * 1e-9

    @property
    def done(self):
        """The scenario's duration is reached, or every mission task ended (the run ends there)."""
        return self._core.ended

    @property
    def trace_hash(self):
        """The trace hash of everything so far, as report.json writes it (16 hex digits)."""
        return "%016x" % self._core.trace_hash

    def step(self, dt):
        """Advances by ``dt`` seconds (> 0), to the scenario's end at most."""
        dt_ns = _nanoseconds(dt, "dt")
        if dt_ns <= 0:
            raise ValueError("dt: expected a time > 0 s (at least 1 ns), got %r" % (dt,))
        self._advance(self._core.now_ns + dt_ns)

    def run_until(self, t):
        """Advances to simulated time ``t`` seconds (not before now), the scenario's end at most."""
        t_ns = _nanoseconds(t, "t")
        if t_ns < self._core.now_ns:
            raise ValueError("t: %r s is before the simulation's time %r s" % (t, self.time))
        self._advance(t_ns)

    def _check_running(self):
        if self.report is not None:
            raise RuntimeError("the simulation has finished")

    def _advance(self, t_ns):
        self._check_running()
        self._core.advance_until(min(t_ns, self._core.duration_ns))

    def finish(self):
        """Runs to the scenario's end, writes the outputs and returns report.json as a dict."""
        if self.report is None:
            try:
                self.report = json.loads(self._core.finish())
            finally:
                self._remove_scratch()
        return self.report

    def _remove_scratch(self):
        if self._scratch:
            shutil.rmtree(self._scratch, ignore_errors=True)
            self._scratch = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self._remove_scratch()

    def __del__(self):
        self._remove_scratch()
