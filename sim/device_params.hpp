#pragma once
// Device parameters more than one floor needs, as plain data, defined once here below them all
// (../shared/DESIGN.md: arrows only point down, and robots/, energy/ and autonomy/ may not depend
// on one another): a processor's operations per second and a radio link's bits per second,
// packets and latency (robots/ gives each robot kind its values, energy/ turns counts into time
// with them for placement estimates), and a PID term's gains (robots/ runs the controller,
// autonomy/locomote searches the gains).
#include <cstdint>

#include "sim/problems.hpp"
#include "sim/time.hpp"

namespace mite::sim {

// A processor's throughput. No defaults: each robot kind has its own (robots/devices.hpp), the
// base station the scenario's.
struct ProcessorParams {
  double macs_per_second = 0.0;             // MACs of any precision per second, > 0
  double elementwise_ops_per_second = 0.0;  // element-wise ops and comparisons per second, > 0

  Problems validate() const;  // both finite and > 0
};

// A radio link. Defaults are the paper's (1 Mbit/s, its arithmetic counts no header bits) and
// an IEEE 802.15.4-sized frame (127 bytes = 1016 bits of payload; assumption).
struct LinkParams {
  double bitrate_bps = 1e6;                     // bits on the air per second, in [1, 1e12]
  std::int64_t header_bits_per_packet = 0;      // in [0, 1e6], added to every packet
  std::int64_t payload_bits_per_packet = 1016;  // in [1, 1e9], payload bits carried per packet
  Time latency = 0;                             // >= 0, one way, added to every transfer

  Problems validate() const;
};

// One PID term's gains.
struct PidGains {
  double kp = 0.0;
  double ki = 0.0;
  double kd = 0.0;
  double integral_limit = 1.0;  // |ki * integral| never exceeds this (anti-windup), output units

  Problems validate() const;  // all in [0, 1e9]
};

}  // namespace mite::sim
