// mite.Simulation's commands to a robot in mission control, its estimated state and its
// mission's observation (robot_control.hpp). The package checks the types; the checks of values
// (finite, in range) are here, before anything changes.
#include <pybind11/stl.h>

#include <mutex>
#include <optional>

#include "bindings.hpp"
#include "simulation.hpp"

namespace py = pybind11;

namespace mite::python {
namespace {

scenarios::MotionCommand motion_command(bool hold, double x, double y, double speed, std::optional<double> yaw) {
  scenarios::MotionCommand c;
  c.hold = hold;
  c.goal_m = {x, y};
  c.speed_m_s = speed;
  c.yaw_rad = yaw;
  return c;
}

void command(Simulation& sim, std::size_t robot, bool hold, double x, double y, double speed, std::optional<double> yaw) {
  py::gil_scoped_release release;
  const std::lock_guard<std::mutex> lock(engine_mutex());
  sim.command(robot, motion_command(hold, x, y, speed, yaw));
}

void schedule(Simulation& sim, std::size_t robot, std::int64_t at_ns, bool hold, double x, double y, double speed,
              std::optional<double> yaw) {
  py::gil_scoped_release release;
  const std::lock_guard<std::mutex> lock(engine_mutex());
  sim.control().schedule(robot, at_ns, motion_command(hold, x, y, speed, yaw));
}

// (time_ns, (position xyz, velocity xyz, orientation wxyz)) or None.
py::object estimated_state(const Simulation& sim, std::size_t robot) {
  const auto& s = sim.control().estimated(robot);
  if (!s) return py::none();
  const auto& q = s->world_from_body;
  return py::make_tuple(s->time, py::make_tuple(s->position_m.x(), s->position_m.y(), s->position_m.z(), s->velocity_m_s.x(),
                                                s->velocity_m_s.y(), s->velocity_m_s.z(), q.w(), q.x(), q.y(), q.z()));
}

// (time_ns, row as JSON text, battery depleted) or None; the row without its top_down map (the
// paths and coverage cells report.html draws, large late in a run) unless asked for.
py::object mission(const Simulation& sim, std::size_t robot, bool top_down) {
  const auto& row = sim.control().mission(robot);
  if (row.is_null()) return py::none();
  std::string text;
  if (top_down) {
    text = row.dump();
  } else {
    nlohmann::json light = nlohmann::json::object();
    for (const auto& [key, value] : row.items())
      if (key != "top_down") light[key] = value;
    text = light.dump();
  }
  return py::make_tuple(sim.control().mission_at_ns(robot), text, sim.control().depleted(robot));
}

}  // namespace

void add_control_bindings(py::module_& m) {
  auto simulation = py::reinterpret_borrow<py::class_<Simulation>>(m.attr("Simulation"));
  simulation.def_property_readonly("ended", &Simulation::ended)
      .def("control_mode", [](const Simulation& s, std::size_t robot) { return s.control().control(robot); }, py::arg("robot"))
      .def("driven_by_mission", [](const Simulation& s, std::size_t robot) { return s.control().driven_by_mission(robot); },
           py::arg("robot"))
      .def("take_control", [](Simulation& s, std::size_t robot) { s.control().take_control(robot); }, py::arg("robot"))
      .def("command", &command, py::arg("robot"), py::arg("hold"), py::arg("x"), py::arg("y"), py::arg("speed"), py::arg("yaw"))
      .def("schedule_command", &schedule, py::arg("robot"), py::arg("at_ns"), py::arg("hold"), py::arg("x"), py::arg("y"),
           py::arg("speed"), py::arg("yaw"))
      .def("estimated_state", &estimated_state, py::arg("robot"))
      .def("battery_fraction", [](const Simulation& s, std::size_t robot) { return s.control().battery_fraction(robot); },
           py::arg("robot"))
      .def("mission", &mission, py::arg("robot"), py::arg("top_down"));
}

}  // namespace mite::python
