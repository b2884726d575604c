#pragma once
// Writing output files so that nothing planted where a file is about to go can redirect it.
// Every file is created new (open with O_CREAT | O_EXCL | O_NOFOLLOW): a symlink, or any other
// file, already at that name makes the creation fail instead of being written through. A file
// written whole goes to a temporary name first and is renamed onto its final name, which
// replaces whatever entry is there (a planted link included) without following it.
#include <cstddef>
#include <string>
#include <string_view>

namespace mite::sim {

// The temporary name for `path`: ".NAME.tmp<PID>" beside it. Hidden, so a listing never shows
// a half-written file; the PID tells a live writer's file from a killed one's
// (scenarios/run/output_dir.hpp cleans the latter).
std::string temp_name_for(const std::string& path);

// Creates `path` as a new, empty file (mode 0666 less the umask); throws std::runtime_error
// naming it if anything exists there. `replace_own_temp`: when `path` is this process's own
// temporary name (temp_name_for, so no live process can be writing it: a killed earlier
// process with the same PID left it, or someone planted it), it is unlinked and created again.
void create_new_file(const std::string& path, bool replace_own_temp = false);

// Writes `content` to `path` whole or not at all: to temp_name_for(path), created new, then
// renamed onto `path`. Throws std::runtime_error naming the file.
void write_file_atomic(const std::string& path, std::string_view content);
// Renames a finished temporary file onto `path` (removing the temporary if that fails).
void commit_file(const std::string& temp_path, const std::string& path);

// A file created new and written in pieces, for series that grow with simulated time: bytes
// gather in a buffer and are appended once `buffer_bytes` have, by opening the file again
// (O_WRONLY | O_APPEND | O_NOFOLLOW) and closing it. No descriptor stays open between flushes,
// so a run may write one such file per robot whatever the number of robots.
class OutputFile {
 public:
  OutputFile(std::string path, std::size_t buffer_bytes);
  OutputFile(OutputFile&&) = default;
  OutputFile& operator=(OutputFile&&) = default;
  ~OutputFile() = default;  // unflushed bytes are dropped: a run that did not finish keeps nothing

  void write(std::string_view bytes) {
    buffer_.append(bytes);
    if (buffer_.size() >= buffer_bytes_) flush();
  }
  void flush();  // throws std::runtime_error naming the file
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::size_t buffer_bytes_;
  std::string buffer_;
};

}  // namespace mite::sim
