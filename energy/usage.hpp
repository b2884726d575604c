#pragma once
// What an activity reports it did ("count, don't charge"), and the one function that prices it.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "energy/cost_model.hpp"
#include "energy/units.hpp"
#include "sim/op_counts.hpp"

namespace mite::energy {

// Ledger categories, in report order.
enum class Category : std::uint8_t { compute, sensing, radio, actuation, idle };
inline constexpr std::size_t kCategoryCount = 5;
inline constexpr std::array<Category, kCategoryCount> kAllCategories = {
    Category::compute, Category::sensing, Category::radio, Category::actuation, Category::idle};

std::string_view category_name(Category category);
std::optional<Category> category_from_name(std::string_view name);

// What a count counts. `nanosecond` is the duration of a constant-power draw; it is priced by
// the draw's watts (EnergyAccount::set_draw), not by the cost model.
enum class Unit : std::uint8_t {
  mac_fp32,
  mac_int8,
  mac_ternary,
  elementwise_op,
  comparison,
  pixel_read,
  range_reading,  // one reading of a range sensor
  bit_sent,
  bit_received,
  mechanical_femtojoule,  // positive mechanical work delivered, in fJ
  nanosecond,
};

// Stable name used in reports: "mac_fp32", "pixel_read", "bit_sent", "mechanical_fJ", "ns", ...
std::string_view unit_name(Unit unit);
Unit mac_unit(Precision precision);

struct Usage {
  Category category = Category::compute;
  std::string component;  // e.g. "classifier", "camera", "tx", "leg2"
  Unit unit = Unit::mac_fp32;
  std::int64_t count = 0;  // >= 0
};

// Bits on the air for `bits_sent` payload+header bits: the nearest whole bit to
// bits_sent * overhead (halves away from zero). Both tx energy and air time use this.
std::int64_t bits_on_air(std::int64_t bits_sent, double networking_overhead);

// Joules of `usage` at `model`'s prices, rounded once to the nearest femtojoule:
//   MACs, element-wise ops, comparisons: count * pJ price;   pixels, range readings: count * nJ price;
//   bits sent: bits_on_air(count, overhead) * tx nJ/bit;   bits received: count * rx nJ/bit;
//   mechanical work: count / actuator_efficiency.
// Throws std::invalid_argument for a negative count or a `nanosecond` usage.
Femtojoules price(const Usage& usage, const CostModel& model);

// Convenience constructors for the usages activities report most.
Usage compute_usage(std::string component, Precision precision, std::int64_t macs);
Usage elementwise_usage(std::string component, std::int64_t ops);
Usage comparison_usage(std::string component, std::int64_t comparisons);
Usage pixel_read_usage(std::string component, std::int64_t pixels);
Usage range_reading_usage(std::string component, std::int64_t readings);
Usage radio_tx_usage(std::int64_t bits_sent);       // component "tx"
Usage radio_rx_usage(std::int64_t bits_received);   // component "rx"
// Positive mechanical work in joules, stored as the nearest femtojoule.
Usage mechanical_work_usage(std::string component, double work_j);

// One usage per non-zero count of `work`, in the order fp32, int8, ternary, element-wise,
// comparison.
std::vector<Usage> compute_usages(const std::string& component, const sim::OpCounts& work);

// Sum of the prices of `usages`, each rounded on its own (as the ledger books them).
Femtojoules price_all(const std::vector<Usage>& usages, const CostModel& model);

}  // namespace mite::energy
