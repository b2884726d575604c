#include "scenarios/output_files.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

namespace mite::scenarios {

std::string temp_name_for(const std::string& path) {
  const std::filesystem::path p(path);
  std::string name(1, '.');  // hidden, so a listing never shows a half-written file
  name.append(p.filename().string()).append(".tmp").append(std::to_string(::getpid()));
  return (p.parent_path() / name).string();
}

void commit_file(const std::string& temp_path, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(temp_path, path, ec);
  if (ec) {
    std::filesystem::remove(temp_path, ec);
    throw std::runtime_error("cannot write " + path + ": " + ec.message());
  }
}

void write_file_atomic(const std::string& path, const std::string& content) {
  const std::string temp = temp_name_for(path);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot create " + temp);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      std::remove(temp.c_str());
      throw std::runtime_error("cannot write " + temp);
    }
  }
  commit_file(temp, path);
}

bool usable_in_file_names(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find_first_of(std::string("/\\\0", 3)) == std::string::npos;
}

std::string file_name_problem(const std::string& name) {
  const std::string quoted = nlohmann::json(name).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return "expected a non-empty name without path separators (and not \".\" or \"..\"), got " + quoted;
}

}  // namespace mite::scenarios
