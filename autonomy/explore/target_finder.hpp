#pragma once
// Deciding that a card has been found: one classifier answer can be wrong, so a card counts as
// found only when k sightings of the same class, each confident enough, fall in one place.
#include <Eigen/Core>

#include <optional>
#include <vector>

#include "sim/op_counts.hpp"
#include "sim/time.hpp"

namespace mite::explore {

struct FinderParams {
  int frames_to_confirm = 3;     // k
  double min_confidence = 0.6;   // sightings below it are ignored
  double merge_radius_m = 0.3;   // a sighting joins a group whose mean lies within this distance
};

struct Sighting { sim::Time time = 0; int class_id = -1; double confidence = 0; Eigen::Vector3d position_m{0, 0, 0}; };
struct FoundCard { sim::Time time = 0; int class_id = -1; Eigen::Vector3d position_m{0, 0, 0}; int sightings = 0; };

// pending: groups of sightings of one class, in the order they were opened; found: confirmed cards
// in the order they were confirmed.
struct FinderState { std::vector<std::vector<Sighting>> pending; std::vector<FoundCard> found; };

struct FinderStep { std::optional<FoundCard> newly_found; sim::OpCounts ops; };

// A confident sighting near a found card of its class (within merge_radius_m) counts one more
// sighting of that card and finds nothing new. Otherwise it joins the pending group of its class
// whose mean is nearest (within merge_radius_m; ties to the older group) or opens a new one; the
// group that reaches frames_to_confirm sightings becomes a found card at the mean of its
// positions, time of the confirming sighting, and leaves pending. Sightings of other classes at
// the same place do not reset a group: agreement is counted, not required to be consecutive.
// Counting rule: 1 comparison for the confidence test; per found card and pending group looked
// at, 1 comparison (class); for those of the sighting's class, 3 element-wise ops (offsets) +
// 3 fp32 MACs (squared distance) + 1 comparison (radius) + 1 (nearest so far, groups only), and
// for a group its mean first (3 element-wise ops per member + 3 divisions); the confirmed card's
// mean likewise.
FinderStep add_sighting(FinderState&, const Sighting&, const FinderParams&);

}  // namespace mite::explore
