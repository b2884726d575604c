#pragma once
// A packet radio link, as the robot's device: it splits a message into packets, loses each
// transmission with a fixed probability (drawn from the robot's radio stream, so loss is
// reproducible by seed) and retransmits up to max_retries times. It counts what went on the
// air; energy/ prices the bits (radio_tx_usage) and applies the end-to-end networking
// overhead factor of the cost model, to energy and air time alike.
#include <cstdint>

#include "sim/problems.hpp"
#include "sim/random.hpp"
#include "sim/device_params.hpp"
#include "sim/time.hpp"

namespace mite::robots {

// The link's rates (sim/device_params.hpp: the paper's 1 Mbit/s, no header bits, an IEEE 802.15.4
// frame of 127 bytes, no latency) are what placement estimates see; loss and retries are the
// device's own.
struct RadioParams : sim::LinkParams {
  double loss_probability = 0.0;  // per transmission of a packet, in [0, 1)
  int max_retries = 3;            // IEEE 802.15.4 macMaxFrameRetries default

  sim::Problems validate() const;  // the link's, then loss_probability and max_retries
};

struct Transmission {
  std::int64_t packets = 0;            // packets the message needs
  std::int64_t packets_delivered = 0;  // sent in order: delivery stops at the first packet that exhausts its retries
  std::int64_t attempts = 0;           // transmissions on the air, first tries and retries
  std::int64_t lost = 0;               // transmissions lost
  std::int64_t retries = 0;            // attempts beyond each packet's first
  std::int64_t bits_sent = 0;          // header + payload bits of every attempt
  bool delivered = false;              // every packet arrived (true for an empty message)
  sim::Time airtime = 0;               // bits_sent / bitrate, rounded up to a nanosecond
  sim::Time duration = 0;              // airtime + latency
};

// Sends `payload_bits` (>= 0, else std::invalid_argument). Draws one Bernoulli per attempt.
Transmission transmit(const RadioParams& radio, std::int64_t payload_bits, sim::RandomStream& loss);

}  // namespace mite::robots
