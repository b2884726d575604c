// _mite: the compiled half of the `mite` Python package (python/mite/ is the other). Errors
// become the package's exceptions: bad input mite.InvalidScenario with every problem (as the
// CLI prints them), a failed simulation mite.SimulationFailure.
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "scenario_input.hpp"
#include "scenarios/config/load.hpp"
#include "scenarios/run/runner.hpp"
#include "sim/bounded_file.hpp"

namespace py = pybind11;

namespace mite::python {
namespace {

void raise_package_error(const char* name, py::object argument) {
  const py::object type = py::module_::import("mite._errors").attr(name);
  const py::object error = type(std::move(argument));
  PyErr_SetObject(type.ptr(), error.ptr());
}

}  // namespace
}  // namespace mite::python

PYBIND11_MODULE(_mite, m) {
  using namespace mite;
  m.doc() = "mite's simulator core; use the `mite` package around it (docs/PYTHON.md)";
  py::class_<python::ScenarioInput>(m, "ScenarioInput")
      .def(py::init<>())
      .def_readwrite("path", &python::ScenarioInput::path)
      .def_readwrite("text", &python::ScenarioInput::text)
      .def_readwrite("source", &python::ScenarioInput::source)
      .def_readwrite("seed", &python::ScenarioInput::seed)
      .def_readwrite("sets", &python::ScenarioInput::sets);
  python::add_op_counts_bindings(m);
  python::add_run_bindings(m);
  python::add_simulation_bindings(m);
  python::add_control_bindings(m);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const scenarios::InputError& e) {
      python::raise_package_error("InvalidScenario", py::cast(e.problems()));
    } catch (const sim::BadInputFile& e) {
      python::raise_package_error("InvalidScenario", py::cast(std::vector<std::string>{e.what()}));
    } catch (const scenarios::SimulationFailure& e) {
      python::raise_package_error("SimulationFailure", py::str(e.what()));
    }
  });
}
