#pragma once
// NumPy .npy arrays (format versions 1.0, 2.0 and 3.0): a magic string, a version, a header
// length, a Python-literal dict ('descr', 'fortran_order', 'shape'), then the raw data. Only what
// `mite eval --input` needs is accepted: little-endian float32 ('<f4'), C order. Every size is
// checked against the bytes present before anything is allocated; errors name the file and the
// byte offset and are std::invalid_argument (bad input).
#include <cstdint>
#include <span>
#include <string>

#include "autonomy/nn/tensor.hpp"

namespace mite::nn {

struct NpyLimits {
  std::uint64_t max_header_bytes = 64u << 10;  // NumPy itself writes a few hundred bytes at most
  std::uint64_t max_file_bytes = 1ull << 31;   // 2 GiB
  std::size_t max_dimensions = 8;
};

// The array as a tensor of its shape (a 0-d array is shape {}).
Tensor parse_npy_f32(std::span<const std::uint8_t> bytes, const std::string& source, const NpyLimits& limits = {});
Tensor read_npy_f32(const std::string& path, const NpyLimits& limits = {});

}  // namespace mite::nn
