#include "render/label_stats.hpp"

#include <algorithm>
#include <map>

namespace mite::render {

std::vector<ObjectCoverage> object_coverage(const LabelImage& labels) {
  // An ordered map keeps the result independent of hashing.
  std::map<std::uint32_t, ObjectCoverage> by_object;
  // Neighbouring pixels mostly see the same object: count a run of equal ids, then add it.
  auto add_run = [&](std::uint32_t object, std::uint32_t class_id, std::uint64_t pixels) {
    if (object == 0 || pixels == 0) return;
    ObjectCoverage& entry = by_object[object];
    entry.object_id = object;
    entry.class_id = class_id;
    entry.pixels += pixels;
  };
  const std::size_t count = labels.object_id.size();
  std::size_t run_start = 0;
  for (std::size_t i = 1; i <= count; ++i) {
    if (i < count && labels.object_id[i] == labels.object_id[run_start]) continue;
    add_run(labels.object_id[run_start], labels.class_id[i - 1], i - run_start);
    run_start = i;
  }
  std::vector<ObjectCoverage> coverage;
  coverage.reserve(by_object.size());
  for (const auto& [object, entry] : by_object) coverage.push_back(entry);
  std::stable_sort(coverage.begin(), coverage.end(),
                   [](const ObjectCoverage& a, const ObjectCoverage& b) { return a.pixels > b.pixels; });
  return coverage;
}

}  // namespace mite::render
