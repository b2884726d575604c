#include "autonomy/explore/target_finder.hpp"

namespace mite::explore {
namespace {

// True when `position` lies within radius of `centre`, counted by the rule in the header.
bool near(const Eigen::Vector3d& position, const Eigen::Vector3d& centre, double radius, double& distance_sq,
          sim::OpCounts& ops) {
  distance_sq = (position - centre).squaredNorm();
  ops.elementwise_ops += 3;
  ops.macs_fp32 += 3;
  ++ops.comparisons;
  return distance_sq <= radius * radius;
}

Eigen::Vector3d mean_position(const std::vector<Sighting>& group, sim::OpCounts& ops) {
  ops.elementwise_ops += 3 * static_cast<std::int64_t>(group.size()) + 3;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Sighting& sighting : group) sum += sighting.position_m;
  return sum / static_cast<double>(group.size());
}

}  // namespace

FinderStep add_sighting(FinderState& state, const Sighting& sighting, const FinderParams& params) {
  FinderStep step;
  ++step.ops.comparisons;
  if (!(sighting.confidence >= params.min_confidence)) return step;
  double distance_sq = 0;
  for (FoundCard& card : state.found) {
    ++step.ops.comparisons;
    if (card.class_id != sighting.class_id) continue;
    if (near(sighting.position_m, card.position_m, params.merge_radius_m, distance_sq, step.ops)) {
      ++card.sightings;
      return step;
    }
  }
  std::size_t best = state.pending.size();
  double best_sq = 0;
  for (std::size_t i = 0; i < state.pending.size(); ++i) {
    ++step.ops.comparisons;
    if (state.pending[i].front().class_id != sighting.class_id) continue;
    const Eigen::Vector3d mean = mean_position(state.pending[i], step.ops);
    if (!near(sighting.position_m, mean, params.merge_radius_m, distance_sq, step.ops)) continue;
    ++step.ops.comparisons;
    if (best == state.pending.size() || distance_sq < best_sq) {
      best = i;
      best_sq = distance_sq;
    }
  }
  if (best == state.pending.size()) state.pending.emplace_back();
  std::vector<Sighting>& group = state.pending[best];
  group.push_back(sighting);
  if (static_cast<int>(group.size()) < params.frames_to_confirm) return step;
  FoundCard card{sighting.time, sighting.class_id, mean_position(group, step.ops), static_cast<int>(group.size())};
  state.pending.erase(state.pending.begin() + static_cast<std::ptrdiff_t>(best));
  state.found.push_back(card);
  step.newly_found = card;
  return step;
}

}  // namespace mite::explore
