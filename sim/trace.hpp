#pragma once
// The trace of a run: every executed event may be recorded as (time, source, kind, values);
// every record and every physics-state sample feeds one running hash, so two runs agree
// bit for bit exactly when their trace hashes agree. Records go to trace.jsonl on request.
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "sim/output_file.hpp"
#include "sim/state_hash.hpp"
#include "sim/time.hpp"

namespace mite::sim {

class Trace {
 public:
  Trace() = default;
  Trace(const Trace&) = delete;
  Trace& operator=(const Trace&) = delete;

  // Starts writing records as JSON lines to `path`, created new (sim/output_file.hpp: never
  // through a link). The caller keeps it out of sight until the run succeeded (the runner
  // writes it in the run's staging folder), so a failed run leaves no half trace behind.
  void write_jsonl(const std::string& path);
  // Writes what is buffered and stops writing (throws std::runtime_error if it cannot).
  void close();

  void record(Time t, std::string_view source, std::string_view kind, std::span<const double> values = {});
  void record(Time t, std::string_view source, std::string_view kind, std::initializer_list<double> values) {
    record(t, source, kind, std::span<const double>(values.begin(), values.size()));
  }
  // Mixes state (for example all body poses) into the hash without a record line.
  StateHash& state() { return hash_; }

  std::uint64_t hash() const { return hash_.value(); }
  std::uint64_t records() const { return records_; }

 private:
  StateHash hash_;
  std::uint64_t records_ = 0;
  std::optional<OutputFile> out_;
};

}  // namespace mite::sim
