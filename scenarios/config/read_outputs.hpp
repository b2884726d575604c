#pragma once
// Scenario keys of what a run writes besides report.json (/outputs): the folder, the trace,
// the sampling intervals of the state and energy series, PNG frames and the KITTI export.
#include <string>

#include "scenarios/config/config.hpp"
#include "scenarios/config/json_reader.hpp"

namespace mite::scenarios {

// `scenario_name` names the default folder, out/NAME.
OutputsConfig read_outputs(ObjectReader outputs, const std::string& scenario_name);

}  // namespace mite::scenarios
