#pragma once
// `--seed N` on every command that takes one (run, render, learn, filter-study): the same rule as
// the scenario's /seed key, a decimal integer in [0, 2^64 - 1] written as JSON writes it (no
// sign, no leading zero, no exponent, no hex). CLI11 alone would take "-1" as 2^64 - 1, clamp
// 2^64 to 2^64 - 1 and read "0x10" as 16; a refusal is a parse error, exit 2.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

namespace mite::scenarios {

// The seed `text` spells, or nothing if it breaks the rule above.
std::optional<std::uint64_t> parse_seed(std::string_view text);
// "expected an integer in [0, 18446744073709551615], got \"TEXT\"" (the /seed key's message).
std::string seed_problem(std::string_view text);

inline CLI::Option* add_seed_option(CLI::App* command, std::optional<std::uint64_t>& seed, const std::string& description) {
  return command
      ->add_option_function<std::string>(
          "--seed",
          [&seed](const std::string& text) {
            const auto value = parse_seed(text);
            if (!value) throw CLI::ValidationError("--seed", seed_problem(text));
            seed = *value;
          },
          description)
      ->type_name("UINT64");
}

}  // namespace mite::scenarios
