#pragma once
// `mite sweep --expect-results FILE`: a sweep's results.jsonl checked against one recorded
// earlier (a CI's golden sweep). Result lines hold no wall-clock time, so the same binary,
// sweep file and scenario give the same lines: any difference is a change of results.
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenarios/sweep/results_log.hpp"

namespace mite::scenarios {

// The recorded results by run id. Throws InputError naming the file (and line) when it is
// missing, unreadable, or not result lines (as `mite sweep` writes them).
std::map<std::string, nlohmann::ordered_json> read_expected_results(const std::string& path);

// One message per run whose line differs from the recorded one (naming the fields that differ,
// the trace hash first), that the record lacks, or that the record has and the sweep has not.
// Empty when everything matches.
std::vector<std::string> compare_results(const std::map<std::string, nlohmann::ordered_json>& expected,
                                         const std::map<std::string, ResultLine>& actual);

}  // namespace mite::scenarios
