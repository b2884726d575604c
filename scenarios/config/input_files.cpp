#include "scenarios/config/input_files.hpp"

#include <string_view>

#include "sim/bounded_file.hpp"
#include "sim/printable.hpp"
#include "sim/sha256.hpp"

namespace mite::scenarios {

std::string InputFiles::resolve(const std::string& file) const {
  namespace fs = std::filesystem;
  const fs::path named(file);
  const fs::path joined = named.is_absolute() ? named : base_dir_ / named;
  std::error_code ec;
  const fs::path absolute = fs::absolute(joined, ec);
  if (ec) return joined.lexically_normal().string();
  const fs::path canonical = fs::weakly_canonical(absolute, ec);  // links and ".." resolved where they exist
  return (ec ? absolute.lexically_normal() : canonical).string();
}

std::vector<std::uint8_t> InputFiles::read(const std::string& key, const std::string& file, std::uint64_t max_bytes) {
  return read(key, file, [max_bytes](const std::string& path) { return sim::read_bytes_bounded(path, max_bytes); });
}

std::vector<std::uint8_t> InputFiles::read(const std::string& key, const std::string& file,
                                           const std::function<std::vector<std::uint8_t>(const std::string&)>& read_bytes) {
  const std::string path = resolve(file);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {  // a dangling link too: say where mite looked
    const bool relative = !std::filesystem::path(file).is_absolute();
    throw MissingInputFile("no such file: " + sim::printable(file) +
                            (relative ? " (resolved against the scenario's folder to " + sim::printable(path) + ")" : ""));
  }
  std::vector<std::uint8_t> bytes = read_bytes(path);
  const std::string digest =
      sim::sha256_hex(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  sha256_of_[path] = digest;
  records_.push_back({key, path, digest});
  return bytes;
}

bool InputFiles::record_again(const std::string& key, const std::string& file) {
  const std::string path = resolve(file);
  const auto it = sha256_of_.find(path);
  if (it == sha256_of_.end()) return false;
  records_.push_back({key, path, it->second});
  return true;
}

}  // namespace mite::scenarios
