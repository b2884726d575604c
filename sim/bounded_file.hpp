#pragma once
// Whole-file reads that are bounded while they read, whatever the file is (a regular file, a
// FIFO, a character device such as /dev/zero, a /proc file whose size reads as 0). Every file
// mite reads as input goes through here, so that no input can make it read or allocate more
// than the limit its format allows (docs/RELIABILITY.md, "Limits").
//
// It lives in sim/ because every layer that reads files (render, autonomy/nn, classify,
// navigate, scenarios) already depends on sim, and it needs nothing but the standard library
// and POSIX: autonomy/nn may use it without gaining a dependency.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace mite::sim {

// A file given as input cannot be used: missing, a directory, over its size limit, or malformed.
// It is bad input (exit code 2), not an internal error; the message names the file (escaped,
// see printable.hpp) and never quotes its bytes.
class BadInputFile : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "16777216 bytes (16 MiB)".
std::string describe_bytes(std::uint64_t bytes);

// The whole file, refusing (BadInputFile) a missing file, a directory, and any file of more than
// `max_bytes`: a regular file by its size before reading, anything else after reading at most
// max_bytes + 1 bytes. An empty file is returned as empty.
std::string read_file_bounded(const std::filesystem::path& path, std::uint64_t max_bytes);
std::vector<std::uint8_t> read_bytes_bounded(const std::filesystem::path& path, std::uint64_t max_bytes);

// At most the first `limit` bytes of the file (fewer if it is shorter); never an error for a
// longer file. Missing files and directories are refused as above.
std::vector<std::uint8_t> read_prefix_bounded(const std::filesystem::path& path, std::uint64_t limit);

// A file read in steps, for formats whose header says how much follows (safetensors): a stream
// that is refused by its first bytes is never read further. The same refusals as above; reading
// past max_bytes is refused as it happens.
class BoundedReader {
 public:
  BoundedReader(const std::filesystem::path& path, std::uint64_t max_bytes);
  ~BoundedReader();
  BoundedReader(const BoundedReader&) = delete;
  BoundedReader& operator=(const BoundedReader&) = delete;

  // Appends up to `count` bytes to `out` (fewer only at the end of the file).
  void read(std::vector<std::uint8_t>& out, std::uint64_t count);
  // Appends everything left, refusing more than max_bytes in all.
  void read_rest(std::vector<std::uint8_t>& out);

 private:
  // Reads up to `count` bytes; more than max_bytes in all is refused unless `stop_at_limit`.
  void read_up_to(std::vector<std::uint8_t>& out, std::uint64_t count, bool stop_at_limit);
  friend std::vector<std::uint8_t> read_prefix_bounded(const std::filesystem::path& path, std::uint64_t limit);

  std::filesystem::path path_;
  std::uint64_t max_bytes_;
  std::uint64_t consumed_ = 0;
  int fd_ = -1;
  unsigned mode_ = 0;
};

}  // namespace mite::sim
