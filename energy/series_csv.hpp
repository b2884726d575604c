#pragma once
// The energy-over-time CSV: one row per EnergySample, cumulative joules per category.
#include <ostream>
#include <span>
#include <string>

#include "energy/account.hpp"

namespace mite::energy {

// Header "time_ns,time_s,compute_j,sensing_j,radio_j,actuation_j,idle_j,total_j,battery_remaining_j"
// then one line per sample. Joules are the shortest decimal that reads back to the same double
// (std::to_chars), so the file is byte-identical across runs; the battery column is empty for
// an unlimited supply.
void write_energy_csv(std::ostream& out, std::span<const EnergySample> samples);

// The same file in pieces, for writing it while the run lasts: the header line, and one
// sample's line (each ends in '\n').
std::string energy_csv_header();
std::string energy_csv_row(const EnergySample& sample);

}  // namespace mite::energy
