#include "energy/usage.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "sim/numeric_divergence.hpp"

namespace mite::energy {

std::string_view category_name(Category category) {
  switch (category) {
    case Category::compute: return "compute";
    case Category::sensing: return "sensing";
    case Category::radio: return "radio";
    case Category::actuation: return "actuation";
    case Category::idle: return "idle";
  }
  throw std::invalid_argument("unknown energy category");
}

std::optional<Category> category_from_name(std::string_view name) {
  for (Category category : kAllCategories)
    if (category_name(category) == name) return category;
  return std::nullopt;
}

std::string_view unit_name(Unit unit) {
  switch (unit) {
    case Unit::mac_fp32: return "mac_fp32";
    case Unit::mac_int8: return "mac_int8";
    case Unit::mac_ternary: return "mac_ternary";
    case Unit::elementwise_op: return "elementwise_op";
    case Unit::comparison: return "comparison";
    case Unit::pixel_read: return "pixel_read";
    case Unit::range_reading: return "range_reading";
    case Unit::bit_sent: return "bit_sent";
    case Unit::bit_received: return "bit_received";
    case Unit::mechanical_femtojoule: return "mechanical_fJ";
    case Unit::nanosecond: return "ns";
  }
  throw std::invalid_argument("unknown energy unit");
}

Unit mac_unit(Precision precision) {
  switch (precision) {
    case Precision::fp32: return Unit::mac_fp32;
    case Precision::int8: return Unit::mac_int8;
    case Precision::ternary: return Unit::mac_ternary;
  }
  throw std::invalid_argument("unknown precision");
}

std::int64_t bits_on_air(std::int64_t bits_sent, double networking_overhead) {
  if (bits_sent < 0) throw std::invalid_argument("bits sent must be >= 0");
  const double bits = std::round(static_cast<double>(bits_sent) * networking_overhead);
  if (!(bits >= 0.0 && bits < 9.2233720368547758e18))
    throw std::overflow_error("bits on the air do not fit in int64");
  return static_cast<std::int64_t>(bits);
}

Femtojoules price(const Usage& usage, const CostModel& model) {
  if (usage.count < 0)
    throw std::invalid_argument(std::string(category_name(usage.category)) + "/" + usage.component +
                                ": negative count " + std::to_string(usage.count));
  const auto count = static_cast<double>(usage.count);
  switch (usage.unit) {
    case Unit::mac_fp32:
      return round_to_femtojoules(count * (model.mac_fp32_pj * kFemtojoulesPerPicojoule));
    case Unit::mac_int8:
      return round_to_femtojoules(count * (model.mac_int8_pj * kFemtojoulesPerPicojoule));
    case Unit::mac_ternary:
      return round_to_femtojoules(count * (model.mac_ternary_pj * kFemtojoulesPerPicojoule));
    case Unit::elementwise_op:
      return round_to_femtojoules(count * (model.elementwise_op_pj * kFemtojoulesPerPicojoule));
    case Unit::comparison:
      return round_to_femtojoules(count * (model.comparison_pj * kFemtojoulesPerPicojoule));
    case Unit::pixel_read:
      return round_to_femtojoules(count * (model.pixel_read_nj * kFemtojoulesPerNanojoule));
    case Unit::range_reading:
      return round_to_femtojoules(count * (model.range_reading_nj * kFemtojoulesPerNanojoule));
    case Unit::bit_sent:
      return round_to_femtojoules(
          static_cast<double>(bits_on_air(usage.count, model.networking_overhead)) *
          (model.radio_tx_nj_per_bit * kFemtojoulesPerNanojoule));
    case Unit::bit_received:
      return round_to_femtojoules(count * (model.radio_rx_nj_per_bit * kFemtojoulesPerNanojoule));
    case Unit::mechanical_femtojoule:
      return round_to_femtojoules(count / model.actuator_efficiency);
    case Unit::nanosecond:
      throw std::invalid_argument(std::string(category_name(usage.category)) + "/" + usage.component +
                                  ": a duration is priced by its draw's watts, not by the cost model");
  }
  throw std::invalid_argument("unknown energy unit");
}

Usage compute_usage(std::string component, Precision precision, std::int64_t macs) {
  return Usage{Category::compute, std::move(component), mac_unit(precision), macs};
}

Usage elementwise_usage(std::string component, std::int64_t ops) {
  return Usage{Category::compute, std::move(component), Unit::elementwise_op, ops};
}

Usage comparison_usage(std::string component, std::int64_t comparisons) {
  return Usage{Category::compute, std::move(component), Unit::comparison, comparisons};
}

Usage pixel_read_usage(std::string component, std::int64_t pixels) {
  return Usage{Category::sensing, std::move(component), Unit::pixel_read, pixels};
}

Usage range_reading_usage(std::string component, std::int64_t readings) {
  return Usage{Category::sensing, std::move(component), Unit::range_reading, readings};
}

Usage radio_tx_usage(std::int64_t bits_sent) {
  return Usage{Category::radio, "tx", Unit::bit_sent, bits_sent};
}

Usage radio_rx_usage(std::int64_t bits_received) {
  return Usage{Category::radio, "rx", Unit::bit_received, bits_received};
}

Usage mechanical_work_usage(std::string component, double work_j) {
  if (!std::isfinite(work_j)) throw sim::NumericDivergence(component + ": mechanical work is not finite");
  if (work_j < 0.0) throw std::invalid_argument(component + ": mechanical work must be >= 0 J");
  return Usage{Category::actuation, std::move(component), Unit::mechanical_femtojoule,
               femtojoules_from_joules(work_j)};
}

std::vector<Usage> compute_usages(const std::string& component, const sim::OpCounts& work) {
  std::vector<Usage> usages;
  if (work.macs_fp32 != 0) usages.push_back(compute_usage(component, Precision::fp32, work.macs_fp32));
  if (work.macs_int8 != 0) usages.push_back(compute_usage(component, Precision::int8, work.macs_int8));
  if (work.macs_ternary != 0)
    usages.push_back(compute_usage(component, Precision::ternary, work.macs_ternary));
  if (work.elementwise_ops != 0) usages.push_back(elementwise_usage(component, work.elementwise_ops));
  if (work.comparisons != 0) usages.push_back(comparison_usage(component, work.comparisons));
  return usages;
}

Femtojoules price_all(const std::vector<Usage>& usages, const CostModel& model) {
  Femtojoules total = 0;
  for (const Usage& usage : usages) total = checked_add(total, price(usage, model));
  return total;
}

}  // namespace mite::energy
