#include "sim/device_params.hpp"

#include <string>

namespace mite::sim {

Problems ProcessorParams::validate() const {
  Problems problems;
  require_positive(problems, "macs_per_second", macs_per_second);
  require_positive(problems, "elementwise_ops_per_second", elementwise_ops_per_second);
  return problems;
}

Problems LinkParams::validate() const {
  Problems problems;
  require_in(problems, "bitrate_bps", bitrate_bps, 1.0, 1e12);
  require_int_in(problems, "header_bits_per_packet", header_bits_per_packet, 0, 1'000'000);
  require_int_in(problems, "payload_bits_per_packet", payload_bits_per_packet, 1, 1'000'000'000);
  if (latency < 0) problems.push_back("latency: expected a time >= 0, got " + std::to_string(latency) + " ns");
  return problems;
}

Problems PidGains::validate() const {
  Problems problems;
  require_in(problems, "kp", kp, 0.0, 1e9);
  require_in(problems, "ki", ki, 0.0, 1e9);
  require_in(problems, "kd", kd, 0.0, 1e9);
  require_in(problems, "integral_limit", integral_limit, 0.0, 1e9);
  return problems;
}

}  // namespace mite::sim
