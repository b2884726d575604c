#include "scenarios/run/output_files.hpp"

#include <nlohmann/json.hpp>

namespace mite::scenarios {

bool usable_in_file_names(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find_first_of(std::string("/\\\0", 3)) == std::string::npos;
}

std::string file_name_problem(const std::string& name) {
  const std::string quoted = nlohmann::json(name).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return "expected a non-empty name without path separators (and not \".\" or \"..\"), got " + quoted;
}

}  // namespace mite::scenarios
