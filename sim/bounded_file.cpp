#include "sim/bounded_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "sim/printable.hpp"

namespace mite::sim {
namespace {

[[noreturn]] void refuse(const std::filesystem::path& path, const std::string& problem) {
  throw BadInputFile(printable(path.string()) + ": " + problem);
}

const char* kind_of(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "a file that grew";
}

}  // namespace

BoundedReader::BoundedReader(const std::filesystem::path& path, std::uint64_t max_bytes) : path_(path), max_bytes_(max_bytes) {
  // O_NONBLOCK so that opening a FIFO without a writer does not hang; cleared below.
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd_ < 0) {
    const int error = errno;
    if (error == ENOENT || error == ENOTDIR) refuse(path, "no such file");
    refuse(path, std::string("cannot be opened (") + std::strerror(error) + ")");
  }
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    const int error = errno;
    ::close(fd_);
    refuse(path, std::string("cannot be read (") + std::strerror(error) + ")");
  }
  mode_ = st.st_mode;
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (S_ISDIR(st.st_mode) || (S_ISREG(st.st_mode) && size > max_bytes)) {
    ::close(fd_);
    if (S_ISDIR(st.st_mode)) refuse(path, "is a directory, not a file");
    refuse(path, "file of " + std::to_string(size) + " bytes exceeds the limit of " + describe_bytes(max_bytes));
  }
  const int flags = ::fcntl(fd_, F_GETFL);
  if (flags >= 0) ::fcntl(fd_, F_SETFL, flags & ~O_NONBLOCK);
}

BoundedReader::~BoundedReader() {
  if (fd_ >= 0) ::close(fd_);
}

void BoundedReader::read_up_to(std::vector<std::uint8_t>& out, std::uint64_t count, bool stop_at_limit) {
  std::uint8_t chunk[1 << 16];
  while (count > 0) {
    const std::uint64_t room = max_bytes_ - consumed_;
    // One byte past the limit tells a stream that goes on from one that ends there.
    const std::uint64_t allowed = stop_at_limit ? room : room + 1;
    const auto want = static_cast<std::size_t>(std::min<std::uint64_t>({count, allowed, sizeof chunk}));
    if (want == 0) return;
    const ssize_t n = ::read(fd_, chunk, want);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EISDIR) refuse(path_, "is a directory, not a file");
      refuse(path_, std::string("cannot be read (") + std::strerror(errno) + ")");
    }
    if (n == 0) return;
    if (static_cast<std::uint64_t>(n) > room) {
      refuse(path_, "exceeds the limit of " + describe_bytes(max_bytes_) + " while reading (" + kind_of(mode_) +
                        "; stopped reading there)");
    }
    out.insert(out.end(), chunk, chunk + n);
    consumed_ += static_cast<std::uint64_t>(n);
    count -= static_cast<std::uint64_t>(n);
  }
}

void BoundedReader::read(std::vector<std::uint8_t>& out, std::uint64_t count) { read_up_to(out, count, false); }

void BoundedReader::read_rest(std::vector<std::uint8_t>& out) { read_up_to(out, UINT64_MAX, false); }

std::string describe_bytes(std::uint64_t bytes) {
  std::string text = std::to_string(bytes) + " bytes";
  if (bytes >= (1u << 20) && bytes % (1u << 20) == 0) text += " (" + std::to_string(bytes >> 20) + " MiB)";
  else if (bytes >= (1u << 10) && bytes % (1u << 10) == 0) text += " (" + std::to_string(bytes >> 10) + " KiB)";
  return text;
}

std::vector<std::uint8_t> read_bytes_bounded(const std::filesystem::path& path, std::uint64_t max_bytes) {
  BoundedReader reader(path, max_bytes);
  std::vector<std::uint8_t> out;
  reader.read_rest(out);
  return out;
}

std::string read_file_bounded(const std::filesystem::path& path, std::uint64_t max_bytes) {
  const std::vector<std::uint8_t> bytes = read_bytes_bounded(path, max_bytes);
  return std::string(bytes.begin(), bytes.end());
}

std::vector<std::uint8_t> read_prefix_bounded(const std::filesystem::path& path, std::uint64_t limit) {
  // A regular file longer than the prefix is fine: the reader's own limit is not the prefix's.
  BoundedReader reader(path, UINT64_MAX);
  std::vector<std::uint8_t> out;
  reader.read_up_to(out, limit, true);
  return out;
}

}  // namespace mite::sim
