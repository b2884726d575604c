#pragma once
// Uninitialised per-thread scratch for the kernels: every element is written before it is read,
// so nothing is zero-filled, and the block is kept between calls (grown when too small).
#include <cstddef>
#include <cstdint>
#include <memory>

namespace mite::nn {

class ScratchBuffer {
 public:
  float* get(std::int64_t n) {
    if (n > size_) {
      data_ = std::make_unique_for_overwrite<float[]>(static_cast<std::size_t>(n));
      size_ = n;
    }
    return data_.get();
  }

 private:
  std::unique_ptr<float[]> data_;
  std::int64_t size_ = 0;
};

}  // namespace mite::nn
