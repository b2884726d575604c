#include "scenarios/input_paths.hpp"

#include <filesystem>

namespace mite::scenarios {

std::string resolve_input_path(const std::string& base_dir, const std::string& file) {
  const std::filesystem::path p(file);
  return (p.is_absolute() ? p : std::filesystem::path(base_dir) / p).string();
}

bool input_file_exists(Problems& problems, const std::string& json_path, const std::string& given, const std::string& resolved) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(resolved, ec)) return true;
  if (fs::path(given).is_absolute()) {
    problems.add(json_path, "no such file: " + given);
  } else {
    const fs::path absolute = fs::absolute(resolved, ec);
    problems.add(json_path, "no such file: " + given + " (resolved against the scenario's folder to " +
                                (ec ? resolved : absolute.lexically_normal().string()) + ")");
  }
  return false;
}

}  // namespace mite::scenarios
