#include "scenarios/sweep/results_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "scenarios/run/output_files.hpp"

namespace mite::scenarios {
namespace {

std::runtime_error io_error(const std::string& what, const std::string& path) {
  return std::runtime_error("cannot " + what + " " + path + ": " + std::strerror(errno));
}

}  // namespace

ResultsLog::ResultsLog(std::string path) : path_(std::move(path)) {
  std::string text;
  {
    std::ifstream in(path_, std::ios::binary);
    std::ostringstream s;
    if (in) s << in.rdbuf();
    text = s.str();
  }
  const std::size_t complete = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
  std::size_t start = 0, line_number = 0;
  while (start < complete) {
    const std::size_t end = text.find('\n', start);
    ++line_number;
    ResultLine line{text.substr(start, end - start), {}};
    start = end + 1;
    if (line.text.empty()) continue;
    try {
      line.value = nlohmann::ordered_json::parse(line.text);
    } catch (const nlohmann::json::exception&) {
    }
    if (!line.value.is_object() || !line.value.contains("run") || !line.value["run"].is_string())
      throw std::runtime_error(path_ + ":" + std::to_string(line_number) + ": not a result line; the log is damaged");
    const std::string id = line.value["run"].get<std::string>();
    if (!lines_.emplace(id, std::move(line)).second)
      throw std::runtime_error(path_ + ":" + std::to_string(line_number) + ": run " + id + " appears twice");
  }
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);  // a link there is refused
  if (fd_ < 0) throw io_error("open", path_);
  if (complete < text.size()) {
    // The last line was torn by a kill during its write: drop it, its run is not finished.
    if (::ftruncate(fd_, static_cast<off_t>(complete)) != 0) throw io_error("truncate", path_);
    truncated_ = true;
  }
  if (::lseek(fd_, 0, SEEK_END) < 0) throw io_error("seek in", path_);
}

ResultsLog::~ResultsLog() {
  if (fd_ >= 0) ::close(fd_);
}

void ResultsLog::append(const nlohmann::ordered_json& line) {
  ResultLine entry{line.dump(), line};
  const std::string bytes = entry.text + "\n";
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw io_error("append to", path_);
    written += static_cast<std::size_t>(n);
  }
  lines_[line["run"].get<std::string>()] = std::move(entry);
}

void ResultsLog::rewrite_sorted() {
  std::string content;
  for (const auto& [id, line] : lines_) content += line.text + "\n";
  write_file_atomic(path_, content);
  // The old descriptor points at the replaced file; reopen so later appends go to the new one.
  ::close(fd_);
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_NOFOLLOW | O_CLOEXEC);
  if (fd_ < 0) throw io_error("open", path_);
}

}  // namespace mite::scenarios
