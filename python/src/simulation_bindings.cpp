// mite.Simulation's compiled half: stepping (GIL released, under the engine lock) and what a
// robot shows between steps, as NumPy arrays (copies: a step never changes what the user holds).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <optional>

#include "bindings.hpp"
#include "simulation.hpp"

namespace py = pybind11;

namespace mite::python {
namespace {

template <typename T>
py::array_t<T> array_2d(int height, int width, const T* data) {
  py::array_t<T> out({height, width});
  std::copy(data, data + static_cast<std::size_t>(height) * static_cast<std::size_t>(width), out.mutable_data());
  return out;
}

py::array_t<std::uint8_t> grey_array(const render::Image& image) {
  if (image.channels != 1) throw std::logic_error("expected a grey frame");
  return array_2d(image.height, image.width, image.pixels.data());
}

std::unique_ptr<Simulation> make_simulation(const ScenarioInput& input, const std::string& out_dir) {
  py::gil_scoped_release release;
  const std::lock_guard<std::mutex> lock(engine_mutex());
  return std::make_unique<Simulation>(input, out_dir);
}

void advance_until(Simulation& sim, std::int64_t t_ns) {
  py::gil_scoped_release release;
  const std::lock_guard<std::mutex> lock(engine_mutex());
  sim.advance_until(t_ns);
}

std::string finish(Simulation& sim) {
  py::gil_scoped_release release;
  const std::lock_guard<std::mutex> lock(engine_mutex());
  return sim.finish().dump();
}

py::object latest_frame(const Simulation& sim, std::size_t robot) {
  const render::Image& frame = sim.latest_frame(robot);
  if (sim.exposures(robot) == 0) return py::none();
  return grey_array(frame);
}

py::tuple render_now(const Simulation& sim, std::size_t robot) {
  std::pair<render::Image, render::Image> images;
  {
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> lock(engine_mutex());
    images = sim.render_now(robot);
  }
  return py::make_tuple(grey_array(images.first), grey_array(images.second));
}

py::tuple latest_labels(const Simulation& sim, std::size_t robot) {
  render::LabelImage labels;
  {
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> lock(engine_mutex());
    labels = sim.latest_labels(robot);
  }
  return py::make_tuple(array_2d(labels.height, labels.width, labels.object_id.data()),
                        array_2d(labels.height, labels.width, labels.class_id.data()));
}

// (N, 7): time in seconds, specific force x y z (m/s^2), angular rate x y z (rad/s), body frame.
py::array_t<double> take_imu(Simulation& sim, std::size_t robot) {
  const std::vector<ImuReading> samples = sim.take_imu(robot);
  py::array_t<double> out({static_cast<py::ssize_t>(samples.size()), py::ssize_t{7}});
  auto rows = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto row = static_cast<py::ssize_t>(i);
    rows(row, 0) = sim::to_seconds(samples[i].time_ns);
    for (int k = 0; k < 3; ++k) {
      rows(row, 1 + k) = samples[i].specific_force_m_s2[static_cast<std::size_t>(k)];
      rows(row, 4 + k) = samples[i].angular_rate_rad_s[static_cast<std::size_t>(k)];
    }
  }
  return out;
}

// robot.submit's compiled half: counts in, a Submission out (the package checks the types).
std::shared_ptr<Submission> submit(Simulation& sim, std::size_t robot, const std::string& name, const sim::OpCounts& ops,
                                   std::int64_t input_bits, std::int64_t output_bits, const std::string& placement,
                                   double min_battery_fraction, std::optional<double> deadline_s) {
  for (std::int64_t count : {ops.macs_fp32, ops.macs_int8, ops.macs_ternary, ops.elementwise_ops, ops.comparisons, input_bits, output_bits})
    if (count < 0) throw std::invalid_argument("expected counts >= 0 (MACs, operations, bits)");
  const auto policy = energy::policy_from_name(placement);
  if (!policy) throw std::invalid_argument("placement: expected \"onboard\", \"offload\" or \"adaptive\", got \"" + placement + "\"");
  energy::AdaptiveRule rule;
  rule.min_battery_fraction = min_battery_fraction;
  if (deadline_s) {
    if (!std::isfinite(*deadline_s) || *deadline_s <= 0) throw std::invalid_argument("deadline_s: expected a time > 0 s");
    rule.deadline = sim::from_seconds(*deadline_s);
  }
  if (!std::isfinite(min_battery_fraction) || !energy::validate(rule).empty())
    throw std::invalid_argument("min_battery_fraction: expected a number in [0, 1]");
  py::gil_scoped_release release;
  const std::lock_guard<std::mutex> lock(engine_mutex());
  return sim.submit(robot, name, energy::TaskWork{ops, input_bits, output_bits}, *policy, rule);
}

}  // namespace

void add_simulation_bindings(py::module_& m) {
  py::class_<Simulation>(m, "Simulation")
      .def(py::init(&make_simulation), py::arg("input"), py::arg("out_dir"))
      .def("advance_until", &advance_until, py::arg("t_ns"))
      .def("finish", &finish)
      .def_property_readonly("now_ns", &Simulation::now_ns)
      .def_property_readonly("duration_ns", &Simulation::duration_ns)
      .def_property_readonly("trace_hash", &Simulation::trace_hash)
      .def_property_readonly("robot_count", &Simulation::robot_count)
      .def("robot_name", &Simulation::robot_name, py::arg("robot"))
      .def("robot_kind", [](const Simulation& s, std::size_t robot) {
        return s.config().robots.at(robot).kind;
      }, py::arg("robot"))
      .def("true_state", &Simulation::true_state, py::arg("robot"))
      .def("has_camera", &Simulation::has_camera, py::arg("robot"))
      .def("exposures", &Simulation::exposures, py::arg("robot"))
      .def("latest_frame", &latest_frame, py::arg("robot"))
      .def("render_now", &render_now, py::arg("robot"))
      .def("latest_labels", &latest_labels, py::arg("robot"))
      .def("take_imu", &take_imu, py::arg("robot"))
      .def("energy", [](const Simulation& s, std::size_t robot) { return s.energy(robot).dump(); }, py::arg("robot"))
      .def("submit", &submit, py::arg("robot"), py::arg("name"), py::arg("ops"), py::arg("input_bits"), py::arg("output_bits"),
           py::arg("placement"), py::arg("min_battery_fraction"), py::arg("deadline_s"));
  py::class_<Submission, std::shared_ptr<Submission>>(m, "Submission")
      .def_property_readonly("placement", [](const Submission& s) { return std::string(energy::placement_name(s.placement)); })
      .def_readonly("submitted_ns", &Submission::submitted_ns)
      .def_readonly("arrived", &Submission::arrived)
      .def_readonly("delivered", &Submission::delivered)
      .def_readonly("arrived_ns", &Submission::arrived_ns);
}

}  // namespace mite::python
