#include "energy/series_csv.hpp"

#include "sim/problems.hpp"

namespace mite::energy {

std::string energy_csv_header() {
  std::string line = "time_ns,time_s";
  for (Category category : kAllCategories) line.append(",").append(category_name(category)).append("_j");
  return line + ",total_j,battery_remaining_j\n";
}

std::string energy_csv_row(const EnergySample& sample) {
  std::string line = std::to_string(sample.time) + ',' + sim::format_number(sim::to_seconds(sample.time));
  for (Femtojoules fj : sample.by_category) line.append(",").append(sim::format_number(joules_from_femtojoules(fj)));
  line.append(",").append(sim::format_number(joules_from_femtojoules(sample.total))).append(",");
  if (sample.battery_remaining) line.append(sim::format_number(joules_from_femtojoules(*sample.battery_remaining)));
  return line + '\n';
}

void write_energy_csv(std::ostream& out, std::span<const EnergySample> samples) {
  out << energy_csv_header();
  for (const EnergySample& sample : samples) out << energy_csv_row(sample);
}

}  // namespace mite::energy
