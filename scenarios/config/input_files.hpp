#pragma once
// The files a scenario names (textures, card images, classifier weights, Leaky-SLIPD masks):
// where they are read from and what was read. A relative name resolves against the scenario
// file's folder; an absolute one is taken as it is. Either may lead anywhere the user running
// mite can read, so nothing is read silently: every file read is recorded with the JSON pointer
// of the key that names it, its resolved path (absolute, symbolic links and ".." resolved) and
// the sha256 of the bytes read, and the report lists them (report.json /scenario/inputs).
// Reads are bounded while reading (sim/bounded_file.hpp).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "scenarios/config/config.hpp"
#include "sim/bounded_file.hpp"

namespace mite::scenarios {

// A file a scenario names that is not there; its message already says where mite looked.
class MissingInputFile : public sim::BadInputFile {
 public:
  using sim::BadInputFile::BadInputFile;
};

class InputFiles {
 public:
  explicit InputFiles(std::filesystem::path base_dir) : base_dir_(std::move(base_dir)) {}

  // `file` as the scenario names it, resolved against the scenario's folder.
  std::string resolve(const std::string& file) const;
  // Reads the file named at `key` (at most max_bytes) and records it. Throws sim::BadInputFile;
  // MissingInputFile, naming the path a relative name resolved to, when there is no such file.
  std::vector<std::uint8_t> read(const std::string& key, const std::string& file, std::uint64_t max_bytes);
  // The same with the format's own bounded reader (nn::read_safetensors_bytes), given the path.
  std::vector<std::uint8_t> read(const std::string& key, const std::string& file,
                                 const std::function<std::vector<std::uint8_t>(const std::string&)>& read_bytes);
  // Records `key` naming a file read earlier under another key (the same resolved path); false
  // if that path was never read.
  bool record_again(const std::string& key, const std::string& file);

  const std::vector<InputFileRecord>& records() const { return records_; }

 private:
  std::filesystem::path base_dir_;
  std::vector<InputFileRecord> records_;
  std::map<std::string, std::string> sha256_of_;  // resolved path -> digest of what was read
};

}  // namespace mite::scenarios
