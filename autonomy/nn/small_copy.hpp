#pragma once
// Copies of a few floats, as the kernels make per image and channel of the small maps (1x1, 2x2
// and 4x4 planes). std::copy turns every one into a call to memmove; fixed sizes compile to a
// few moves instead.
#include <algorithm>
#include <cstdint>
#include <cstring>

namespace mite::nn {

inline void copy_floats(const float* from, std::int64_t n, float* to) {
  switch (n) {
    case 1: *to = *from; return;
    case 4: std::memcpy(to, from, 4 * sizeof(float)); return;
    case 16: std::memcpy(to, from, 16 * sizeof(float)); return;
    default: std::copy(from, from + n, to); return;
  }
}

}  // namespace mite::nn
