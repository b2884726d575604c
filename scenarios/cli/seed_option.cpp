#include "scenarios/cli/seed_option.hpp"

#include <charconv>

#include <nlohmann/json.hpp>

namespace mite::scenarios {

std::optional<std::uint64_t> parse_seed(std::string_view text) {
  if (text.empty() || (text.size() > 1 && text[0] == '0')) return std::nullopt;
  for (char c : text)
    if (c < '0' || c > '9') return std::nullopt;
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;  // beyond 2^64 - 1
  return value;
}

std::string seed_problem(std::string_view text) {
  const std::string quoted = nlohmann::json(std::string(text)).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return "expected an integer in [0, 18446744073709551615], got " + quoted;
}

}  // namespace mite::scenarios
