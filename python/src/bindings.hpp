#pragma once
// The parts of the _mite extension module, each registering its functions and classes.
#include <pybind11/pybind11.h>

namespace mite::python {

void add_run_bindings(pybind11::module_& m);         // load, run, sweep (run_bindings.cpp)
void add_simulation_bindings(pybind11::module_& m);  // Simulation (simulation_bindings.cpp)
void add_control_bindings(pybind11::module_& m);     // Simulation's commands and mission state (control_bindings.cpp)
void add_op_counts_bindings(pybind11::module_& m);   // OpCounts, Classifier (op_counts_binding.cpp)

}  // namespace mite::python
