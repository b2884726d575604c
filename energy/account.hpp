#pragma once
// One robot's energy account: the ledger, the battery, and the constant-power draws running
// between events. Pure bookkeeping with no event queue: the runner tells it the current time
// with every call, and asks it when the battery will be empty so that it can schedule the
// depletion event at that exact nanosecond.
//
// Draws are booked lazily: between two calls nothing is stored, and a call at time t first
// books every active draw over [booked_until, t]. depletion_time() is therefore exact for the
// current draws and stays valid until the next call that changes a draw or charges energy.
#include <array>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "energy/cost_model.hpp"
#include "energy/ledger.hpp"
#include "energy/usage.hpp"
#include "energy/units.hpp"
#include "sim/problems.hpp"
#include "sim/time.hpp"

namespace mite::energy {

// The one rule for a battery's capacity, here and in the scenario reader: [1e-15, 9000] J.
// One femtojoule is the books' resolution; 9000 J keeps every total well inside int64
// femtojoules (about 9223 J).
inline constexpr double kMinBatteryCapacityJ = 1e-15;
inline constexpr double kMaxBatteryCapacityJ = 9000.0;

struct BatteryParams {
  double capacity_j = 0.0;  // J, in [kMinBatteryCapacityJ, kMaxBatteryCapacityJ]; no default
};

// Problems with `battery`, each starting with the field name; empty if usable.
sim::Problems validate(const BatteryParams& battery);

// Cumulative energy at one instant, for the energy-over-time CSV.
struct EnergySample {
  sim::Time time = 0;
  std::array<Femtojoules, kCategoryCount> by_category{};
  Femtojoules total = 0;
  std::optional<Femtojoules> battery_remaining;  // empty for an unlimited supply
};

class EnergyAccount {
 public:
  using DepletionCallback = std::function<void(sim::Time depleted_at)>;

  // An unlimited supply at `prices`: everything is booked, nothing ever depletes. The account
  // prices every charge with them (std::invalid_argument with the problems of validate()).
  explicit EnergyAccount(const CostModel& prices);
  // A full battery at time 0. Throws std::invalid_argument with the problems of validate().
  EnergyAccount(const CostModel& prices, const BatteryParams& battery);

  // Every call below takes the current simulated time; it must never decrease
  // (std::invalid_argument otherwise).

  // Sets the constant draw of (category, component) to `watts` (finite, >= 0) from `now` on;
  // 0 removes it. Booked in the ledger with unit `ns`. Once depleted, no draw is kept.
  void set_draw(sim::Time now, Category category, std::string_view component, double watts);
  // Prices `usage` at the account's prices, books it at `now` and returns the femtojoules booked:
  // its price, or, for the charge that empties the battery, what was left (its count cut in the
  // same share), and 0 once the battery is empty.
  Femtojoules charge(sim::Time now, const Usage& usage);
  Femtojoules charge(sim::Time now, const std::vector<Usage>& usages);

  // What `usage` costs at the account's prices: the one pricing function that charge() books by
  // and that a placement's on-board and offload estimates are made with (energy/placement.hpp),
  // so an estimate is what the charge will be.
  Femtojoules price(const Usage& usage) const;
  Femtojoules price(const std::vector<Usage>& usages) const;  // each rounded on its own, as booked
  const CostModel& prices() const { return prices_; }
  // Books draws up to `now`.
  void advance(sim::Time now);
  // advance(now), then the cumulative totals at `now`.
  EnergySample sample(sim::Time now);

  // The exact nanosecond at which the current draws empty the battery: booked up to it the
  // draws would deliver at least what is left (remaining becomes 0), one nanosecond earlier
  // remaining > 0. std::nullopt for an unlimited supply, when no
  // draw is active, when the draws would take longer than sim::kTimeMax, or once depleted.
  std::optional<sim::Time> depletion_time() const;

  // Callbacks run once, in registration order, when the battery first reaches 0 (from a draw,
  // at the exact crossing nanosecond, or from a discrete charge, at its time). Nothing is
  // drawn after that instant: the draw or charge that crosses zero gets only what was left,
  // every constant draw is switched off, and later draws and charges book nothing, so spent
  // never exceeds the capacity and remaining is never negative. Callbacks registered after
  // depletion are never run.
  void on_depleted(DepletionCallback callback);

  bool has_battery() const { return capacity_.has_value(); }
  bool depleted() const { return depleted_at_.has_value(); }
  std::optional<sim::Time> depleted_at() const { return depleted_at_; }
  // Battery capacity and remaining energy (>= 0) as booked up to booked_until(); 0 without a battery.
  Femtojoules capacity() const { return capacity_.value_or(0); }
  Femtojoules remaining() const { return remaining_; }
  // remaining() / capacity() clamped to [0, 1]; 1 for an unlimited supply.
  double battery_fraction() const;

  double draw_watts(Category category, std::string_view component) const;
  sim::Time booked_until() const { return booked_until_; }
  const Ledger& ledger() const { return ledger_; }

 private:
  void require_not_before(sim::Time now) const;
  // Books every draw over `duration`; `at_most` caps their sum (the crossing interval).
  void book_draws(sim::Time duration, std::optional<Femtojoules> at_most = std::nullopt);
  void book_draws_until(sim::Time now);
  void mark_depleted(sim::Time at);
  Femtojoules book_usage(sim::Time now, const Usage& usage, Femtojoules energy);
  void fire_pending_callbacks();
  std::vector<double> active_watts() const;

  CostModel prices_;
  Ledger ledger_;
  std::optional<Femtojoules> capacity_;
  Femtojoules remaining_ = 0;
  std::optional<sim::Time> depleted_at_;
  bool callbacks_pending_ = false;
  sim::Time booked_until_ = 0;
  std::map<std::pair<Category, std::string>, double> draws_;
  std::vector<DepletionCallback> callbacks_;
};

}  // namespace mite::energy
