#include "robots/radio.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mite::robots {

sim::Problems RadioParams::validate() const {
  sim::Problems problems = sim::LinkParams::validate();
  if (!(loss_probability >= 0.0 && loss_probability < 1.0))
    problems.push_back("loss_probability: expected a number in [0, 1), got " + sim::format_number(loss_probability));
  sim::require_int_in(problems, "max_retries", max_retries, 0, 100);
  return problems;
}

Transmission transmit(const RadioParams& radio, std::int64_t payload_bits, sim::RandomStream& loss) {
  if (payload_bits < 0) throw std::invalid_argument("transmit: negative payload bits");
  Transmission t;
  t.packets = (payload_bits + radio.payload_bits_per_packet - 1) / radio.payload_bits_per_packet;
  std::int64_t remaining = payload_bits;
  t.delivered = true;
  for (std::int64_t packet = 0; packet < t.packets; ++packet) {
    const std::int64_t frame = radio.header_bits_per_packet + std::min(remaining, radio.payload_bits_per_packet);
    remaining -= std::min(remaining, radio.payload_bits_per_packet);
    bool arrived = false;
    for (int attempt = 0; attempt <= radio.max_retries && !arrived; ++attempt) {
      ++t.attempts;
      if (attempt > 0) ++t.retries;
      t.bits_sent += frame;
      arrived = !loss.bernoulli(radio.loss_probability);
      if (!arrived) ++t.lost;
    }
    if (!arrived) {
      t.delivered = false;
      break;
    }
    ++t.packets_delivered;
  }
  t.airtime = sim::duration_for(t.bits_sent, radio.bitrate_bps);
  t.duration = t.airtime + radio.latency;
  return t;
}

}  // namespace mite::robots
