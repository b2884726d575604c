#pragma once

#include <stdexcept>
#include <string>

namespace mite::sim {

// A simulated quantity became NaN or infinite (or left the range it can be represented in).
// Not bad input: the run itself went wrong, so a runner stops and reports a simulation failure
// (exit code 3) instead of writing results. Physics, robot models and energy bookkeeping throw
// it, or a type derived from it, wherever they meet such a value.
class NumericDivergence : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace mite::sim
