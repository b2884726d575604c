#include "autonomy/navigate/slipd_mask_io.hpp"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "sim/output_file.hpp"
#include "sim/bounded_file.hpp"
#include "sim/printable.hpp"

namespace mite::navigate {

namespace {

constexpr const char* kMagic = "mite-slipd-mask";
constexpr int kVersion = 1;

// Bad input (exit 2): the file (escaped) and line; messages never quote the file's text.
[[noreturn]] void fail(const std::filesystem::path& path, int line, const std::string& what) {
  std::string where = sim::printable(path.string());
  if (line > 0) where += ":" + std::to_string(line);
  throw sim::BadInputFile(where + ": " + what);
}

std::string format_number(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

bool parse_double(const std::string& token, double& out) {
  const char* begin = token.data();
  const char* end = begin + token.size();
  auto [ptr, ec] = std::from_chars(begin, end, out);
  return ec == std::errc() && ptr == end;
}

}  // namespace

void save_slipd_mask(const std::filesystem::path& path, const SlipdMask& mask) {
  const auto problems = mask.validate();
  if (!problems.empty()) fail(path, 0, "refusing to save an invalid mask: " + problems.front());
  std::ostringstream out;
  out << kMagic << ' ' << kVersion << '\n';
  out << "patch_size " << mask.patch_size << '\n';
  out << "leak " << format_number(mask.leak) << '\n';
  const int n = mask.patch_size;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      if (x > 0) out << ' ';
      out << format_number(mask.weights[static_cast<std::size_t>(y * n + x)]);
    }
    out << '\n';
  }
  sim::write_file_atomic(path.string(), out.str());
}

SlipdMask load_slipd_mask(const std::filesystem::path& path, int expected_patch_size) {
  return parse_slipd_mask(sim::read_file_bounded(path, kMaxSlipdMaskBytes), path, expected_patch_size);
}

SlipdMask parse_slipd_mask(const std::string& text, const std::filesystem::path& path, int expected_patch_size) {
  std::istringstream in(text);

  std::string line;
  int line_number = 0;
  auto next_content_line = [&]() -> bool {
    while (std::getline(in, line)) {
      ++line_number;
      const auto first = line.find_first_not_of(" \t\r");
      if (first == std::string::npos || line[first] == '#') continue;
      return true;
    }
    return false;
  };

  if (!next_content_line()) fail(path, line_number, "empty file, expected '" + std::string(kMagic) + " 1'");
  {
    std::istringstream header(line);
    std::string magic;
    int version = 0;
    header >> magic >> version;
    if (magic != kMagic) fail(path, line_number, "not a Leaky-SLIPD mask file (expected '" + std::string(kMagic) + " 1')");
    if (version != kVersion) fail(path, line_number, "unsupported mask format version " + std::to_string(version));
  }

  SlipdMask mask;
  auto read_key = [&](const std::string& key, std::string& value) {
    if (!next_content_line()) fail(path, line_number, "unexpected end of file, expected '" + key + "'");
    std::istringstream fields(line);
    std::string name;
    fields >> name >> value;
    std::string extra;
    if (name != key || value.empty() || (fields >> extra)) fail(path, line_number, "expected '" + key + " <value>'");
  };
  std::string value;
  read_key("patch_size", value);
  {
    int n = 0;
    auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
    if (ec != std::errc() || ptr != value.data() + value.size() || n < 3 || n > 31 || n % 2 == 0) {
      fail(path, line_number, "patch_size must be an odd integer in [3, 31]");
    }
    mask.patch_size = n;
  }
  if (expected_patch_size > 0 && mask.patch_size != expected_patch_size) {
    fail(path, line_number, "mask has patch_size " + std::to_string(mask.patch_size) + ", expected " +
                                std::to_string(expected_patch_size));
  }
  read_key("leak", value);
  if (!parse_double(value, mask.leak) || !(mask.leak >= 0.0 && mask.leak < 1.0)) {
    fail(path, line_number, "leak must be a number in [0, 1)");
  }

  const auto expected = static_cast<std::size_t>(mask.patch_size) * static_cast<std::size_t>(mask.patch_size);
  while (next_content_line()) {
    std::istringstream fields(line);
    std::string token;
    while (fields >> token) {
      double w = 0.0;
      if (!parse_double(token, w)) fail(path, line_number, "weight " + std::to_string(mask.weights.size() + 1) + " is not a number");
      mask.weights.push_back(w);
      if (mask.weights.size() > expected) {
        fail(path, line_number, "too many weights: expected " + std::to_string(expected) + " (patch_size " +
                                    std::to_string(mask.patch_size) + " squared)");
      }
    }
  }
  if (mask.weights.size() != expected) {
    fail(path, line_number, "wrong mask size: expected " + std::to_string(expected) + " weights (patch_size " +
                                std::to_string(mask.patch_size) + " squared), got " + std::to_string(mask.weights.size()));
  }
  const auto problems = mask.validate();
  if (!problems.empty()) fail(path, 0, problems.front());
  return mask;
}

}  // namespace mite::navigate
