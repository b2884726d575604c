#include "robots/pid.hpp"

#include <algorithm>

namespace mite::robots {

double pid_output(const PidGains& gains, PidMemory& memory, double error, double error_rate, double dt_s) {
  memory.integral += error * dt_s;
  if (gains.ki > 0.0) {
    const double bound = gains.integral_limit / gains.ki;
    memory.integral = std::clamp(memory.integral, -bound, bound);
  }
  memory.previous_error = error;
  memory.has_previous = true;
  return gains.kp * error + gains.ki * memory.integral + gains.kd * error_rate;
}

double pid_output_differenced(const PidGains& gains, PidMemory& memory, double error, double dt_s) {
  const double rate = memory.has_previous ? (error - memory.previous_error) / dt_s : 0.0;
  return pid_output(gains, memory, error, rate, dt_s);
}

}  // namespace mite::robots
