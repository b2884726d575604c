#include "energy/account.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "energy/draw.hpp"
#include "sim/problems.hpp"
#include "sim/numeric_divergence.hpp"

namespace mite::energy {

sim::Problems validate(const BatteryParams& battery) {
  if (!(std::isfinite(battery.capacity_j) && battery.capacity_j >= kMinBatteryCapacityJ &&
        battery.capacity_j <= kMaxBatteryCapacityJ))
    return {"capacity_j: expected a number in [" + sim::format_number(kMinBatteryCapacityJ) + ", " +
            sim::format_number(kMaxBatteryCapacityJ) + "] J, got " + sim::format_number(battery.capacity_j)};
  return {};
}

EnergyAccount::EnergyAccount(const CostModel& prices) : prices_(prices) {
  const sim::Problems problems = validate(prices_);
  if (!problems.empty()) throw std::invalid_argument("prices " + problems.front());
}

EnergyAccount::EnergyAccount(const CostModel& prices, const BatteryParams& battery) : EnergyAccount(prices) {
  const sim::Problems problems = validate(battery);
  if (!problems.empty()) throw std::invalid_argument("battery " + problems.front());
  capacity_ = femtojoules_from_joules(battery.capacity_j);
  remaining_ = *capacity_;
}

Femtojoules EnergyAccount::price(const Usage& usage) const { return energy::price(usage, prices_); }

Femtojoules EnergyAccount::price(const std::vector<Usage>& usages) const { return price_all(usages, prices_); }

void EnergyAccount::require_not_before(sim::Time now) const {
  if (now < booked_until_)
    throw std::invalid_argument("energy account: time went backwards (" + std::to_string(now) +
                                " ns after " + std::to_string(booked_until_) + " ns)");
}

std::vector<double> EnergyAccount::active_watts() const {
  std::vector<double> watts;
  watts.reserve(draws_.size());
  for (const auto& [key, w] : draws_) watts.push_back(w);
  return watts;
}

void EnergyAccount::book_draws(sim::Time duration, std::optional<Femtojoules> at_most) {
  if (duration == 0) return;
  // Price every draw before booking any, so an overflow leaves the account unchanged.
  std::vector<Femtojoules> energies;
  energies.reserve(draws_.size());
  Femtojoules sum = 0;
  for (const auto& [key, w] : draws_) {
    energies.push_back(energy_of_draw(w, duration));
    sum = checked_add(sum, energies.back());
  }
  if (at_most && sum > *at_most) {
    // The interval ends at the crossing nanosecond, whose last fraction the battery could not
    // supply: the draws get what was left, in booking order.
    Femtojoules left = *at_most;
    for (Femtojoules& e : energies) {
      e = std::min(e, left);
      left -= e;
    }
    sum = *at_most;
  }
  checked_add(ledger_.total(), sum);  // throws before anything is booked
  std::size_t i = 0;
  for (const auto& [key, w] : draws_)
    ledger_.record(key.first, key.second, Unit::nanosecond, duration, energies[i++]);
  if (capacity_) remaining_ = checked_add(remaining_, -sum);
}

void EnergyAccount::book_draws_until(sim::Time now) {
  require_not_before(now);
  const sim::Time duration = now - booked_until_;
  if (duration == 0 || draws_.empty()) {
    booked_until_ = now;
    return;
  }
  if (capacity_ && !depleted_at_) {
    const std::vector<double> watts = active_watts();
    if (delivers_at_least(watts, duration, remaining_)) {
      // The battery empties inside this interval: book up to the crossing nanosecond only.
      const sim::Time crossing = time_to_deliver(remaining_, watts).value();
      book_draws(crossing, remaining_);
      mark_depleted(booked_until_ + crossing);
      booked_until_ = now;
      return;
    }
  }
  book_draws(duration);
  booked_until_ = now;
}

void EnergyAccount::mark_depleted(sim::Time at) {
  depleted_at_ = at;
  draws_.clear();
  callbacks_pending_ = true;
}

void EnergyAccount::fire_pending_callbacks() {
  if (!callbacks_pending_) return;
  callbacks_pending_ = false;
  // Moved out first: a callback may register another, which must not run (it came too late).
  std::vector<DepletionCallback> callbacks = std::move(callbacks_);
  callbacks_.clear();
  for (const DepletionCallback& callback : callbacks) callback(*depleted_at_);
}

void EnergyAccount::set_draw(sim::Time now, Category category, std::string_view component, double watts) {
  const std::string who = std::string(category_name(category)) + "/" + std::string(component);
  if (!std::isfinite(watts)) throw sim::NumericDivergence(who + ": a constant draw is not finite: " + sim::format_number(watts) + " W");
  if (watts < 0.0) throw std::invalid_argument(who + ": a constant draw must be >= 0 W, got " + sim::format_number(watts));
  book_draws_until(now);
  std::pair<Category, std::string> key{category, std::string(component)};
  if (watts == 0.0 || depleted_at_) draws_.erase(key);  // an empty battery supplies no power
  else draws_[std::move(key)] = watts;
  fire_pending_callbacks();
}

Femtojoules EnergyAccount::book_usage(sim::Time now, const Usage& usage, Femtojoules energy) {
  if (!capacity_) {
    ledger_.record(usage.category, usage.component, usage.unit, usage.count, energy);
    return energy;
  }
  if (depleted_at_) return 0;  // an empty battery supplies nothing
  Femtojoules booked = energy;
  std::int64_t count = usage.count;
  if (energy >= remaining_) {
    // The charge that empties the battery gets what was left, and its count the same share
    // (rounded down): the rest of the work was never paid for.
    booked = remaining_;
    if (booked < energy)
      count = static_cast<std::int64_t>(static_cast<__int128>(usage.count) * booked / energy);
  }
  ledger_.record(usage.category, usage.component, usage.unit, count, booked);
  remaining_ -= booked;
  if (remaining_ == 0) mark_depleted(now);
  return booked;
}

Femtojoules EnergyAccount::charge(sim::Time now, const Usage& usage) {
  const Femtojoules energy = price(usage);
  book_draws_until(now);
  const Femtojoules booked = book_usage(now, usage, energy);
  fire_pending_callbacks();
  return booked;
}

Femtojoules EnergyAccount::charge(sim::Time now, const std::vector<Usage>& usages) {
  // Priced before anything is booked, so a bad usage leaves the account unchanged.
  std::vector<Femtojoules> energies;
  energies.reserve(usages.size());
  Femtojoules total = 0;
  for (const Usage& usage : usages) {
    energies.push_back(price(usage));
    total = checked_add(total, energies.back());
  }
  book_draws_until(now);
  Femtojoules booked = 0;
  for (std::size_t i = 0; i < usages.size(); ++i) booked += book_usage(now, usages[i], energies[i]);
  fire_pending_callbacks();
  return booked;
}

void EnergyAccount::advance(sim::Time now) {
  book_draws_until(now);
  fire_pending_callbacks();
}

EnergySample EnergyAccount::sample(sim::Time now) {
  advance(now);
  EnergySample out;
  out.time = now;
  out.by_category = ledger_.category_totals();
  out.total = ledger_.total();
  if (capacity_) out.battery_remaining = remaining_;
  return out;
}

std::optional<sim::Time> EnergyAccount::depletion_time() const {
  if (!capacity_ || depleted_at_ || draws_.empty()) return std::nullopt;
  const std::optional<sim::Time> duration = time_to_deliver(remaining_, active_watts());
  if (!duration || *duration > sim::kTimeMax - booked_until_) return std::nullopt;
  return booked_until_ + *duration;
}

void EnergyAccount::on_depleted(DepletionCallback callback) {
  if (depleted_at_ && !callbacks_pending_) return;
  callbacks_.push_back(std::move(callback));
}

double EnergyAccount::battery_fraction() const {
  if (!capacity_) return 1.0;
  if (remaining_ <= 0) return 0.0;
  return static_cast<double>(remaining_) / static_cast<double>(*capacity_);
}

double EnergyAccount::draw_watts(Category category, std::string_view component) const {
  auto it = draws_.find(std::pair<Category, std::string>{category, std::string(component)});
  return it == draws_.end() ? 0.0 : it->second;
}

}  // namespace mite::energy
