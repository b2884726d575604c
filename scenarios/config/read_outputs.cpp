#include "scenarios/config/read_outputs.hpp"

#include "scenarios/config/read_duration.hpp"

namespace mite::scenarios {

OutputsConfig read_outputs(ObjectReader outputs, const std::string& scenario_name) {
  OutputsConfig o;
  o.dir = outputs.string("dir", "out/" + scenario_name);
  o.trace = outputs.boolean("trace", false);
  o.state_interval = read_duration(outputs, "state_interval_s", 0.01, Range::left_open(1e-7, 1e6), false);
  o.energy_interval = read_duration(outputs, "energy_interval_s", 0.1, Range::left_open(1e-6, 1e6), false);
  o.frames = static_cast<int>(outputs.integer("frames", 0, 0, 100000));
  o.kitti = outputs.boolean("kitti", false);
  outputs.finish();
  return o;
}

}  // namespace mite::scenarios
