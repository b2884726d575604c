#pragma once
// A PID term with a clamped integrator, the building block of the quadrotor's flight controller.
#include "sim/device_params.hpp"

namespace mite::robots {

// The gains are the kernel's plain data (sim/device_params.hpp), shared with locomote's search.
using sim::PidGains;

struct PidMemory {
  double integral = 0.0;
  double previous_error = 0.0;
  bool has_previous = false;
};

// kp e + ki integral(e) + kd de/dt with de/dt supplied by the caller (for example a velocity
// error), so a setpoint step never kicks the derivative. dt_s > 0.
double pid_output(const PidGains& gains, PidMemory& memory, double error, double error_rate, double dt_s);

// The same with de/dt taken as the difference of successive errors (0 on the first call).
double pid_output_differenced(const PidGains& gains, PidMemory& memory, double error, double dt_s);

}  // namespace mite::robots
