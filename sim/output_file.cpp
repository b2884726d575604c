#include "sim/output_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace mite::sim {
namespace {

std::runtime_error io_error(const std::string& what, const std::string& path, int error) {
  return std::runtime_error("cannot " + what + " " + path + ": " + std::strerror(error));
}

int open_new(const std::string& path) {
  return ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
}

// create_new_file, returning the open descriptor.
int create_new(const std::string& path, bool replace_own_temp) {
  int fd = open_new(path);
  if (fd < 0 && errno == EEXIST && replace_own_temp) {
    // unlink removes a symlink itself, never its target.
    if (::unlink(path.c_str()) != 0 && errno != ENOENT) throw io_error("replace", path, errno);
    fd = open_new(path);
  }
  if (fd < 0) throw io_error("create", path, errno);
  return fd;
}

void write_all(int fd, std::string_view bytes, const std::string& path) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw io_error("write", path, n < 0 ? errno : EIO);
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
}

void close_checked(int fd, const std::string& path) {
  if (::close(fd) != 0) throw io_error("write", path, errno);
}

// Writes `bytes` to `fd` and closes it, whatever happens.
void write_and_close(int fd, std::string_view bytes, const std::string& path) {
  try {
    write_all(fd, bytes, path);
  } catch (...) {
    ::close(fd);
    throw;
  }
  close_checked(fd, path);
}

}  // namespace

std::string temp_name_for(const std::string& path) {
  const std::filesystem::path p(path);
  std::string name(1, '.');
  name.append(p.filename().string()).append(".tmp").append(std::to_string(::getpid()));
  return (p.parent_path() / name).string();
}

void create_new_file(const std::string& path, bool replace_own_temp) { close_checked(create_new(path, replace_own_temp), path); }

void commit_file(const std::string& temp_path, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(temp_path, path, ec);
  if (ec) {
    std::filesystem::remove(temp_path, ec);
    throw std::runtime_error("cannot write " + path + ": " + ec.message());
  }
}

void write_file_atomic(const std::string& path, std::string_view content) {
  const std::string temp = temp_name_for(path);
  const int fd = create_new(temp, true);
  try {
    write_and_close(fd, content, temp);
  } catch (...) {
    std::remove(temp.c_str());
    throw;
  }
  commit_file(temp, path);
}

OutputFile::OutputFile(std::string path, std::size_t buffer_bytes) : path_(std::move(path)), buffer_bytes_(buffer_bytes) {
  create_new_file(path_);
  buffer_.reserve(buffer_bytes_);
}

void OutputFile::flush() {
  if (buffer_.empty()) return;
  const int fd = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) throw io_error("open", path_, errno);
  write_and_close(fd, buffer_, path_);
  buffer_.clear();
}

}  // namespace mite::sim
