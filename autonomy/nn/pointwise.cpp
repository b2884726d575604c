#include "autonomy/nn/pointwise.hpp"

#include <algorithm>
#include <vector>

#include "autonomy/nn/gemm.hpp"
#include "autonomy/nn/parallel.hpp"
#include "autonomy/nn/scratch.hpp"
#include "autonomy/nn/small_copy.hpp"

namespace mite::nn {
namespace {

struct Piece {
  std::int64_t first, images;  // images [first, first + images)
};

struct Layout {
  std::int64_t batch, in, out, plane, per_piece, pieces;
  Piece piece(std::int64_t i) const {
    const std::int64_t first = i * per_piece;
    return {first, std::min(per_piece, batch - first)};
  }
};

Layout layout_of(const Tensor& input, const Tensor& weight) {
  Layout l{};
  l.batch = input.dim(0);
  l.in = input.dim(1);
  l.out = weight.dim(0);
  l.plane = input.dim(2) * input.dim(3);
  l.per_piece = pointwise_piece_images(l.plane);
  l.pieces = (l.batch + l.per_piece - 1) / l.per_piece;
  return l;
}

// [image][channel][pixel] of the piece's images -> [channel][image, pixel], or back.
void gather(const float* nchw, std::int64_t channels, std::int64_t plane, const Piece& piece, float* packed) {
  const std::int64_t columns = piece.images * plane;
  for (std::int64_t b = 0; b < piece.images; ++b) {
    const float* image = nchw + (piece.first + b) * channels * plane;
    for (std::int64_t c = 0; c < channels; ++c)
      copy_floats(image + c * plane, plane, packed + c * columns + b * plane);
  }
}

void scatter(const float* packed, std::int64_t channels, std::int64_t plane, const Piece& piece, float* nchw) {
  const std::int64_t columns = piece.images * plane;
  for (std::int64_t b = 0; b < piece.images; ++b) {
    float* image = nchw + (piece.first + b) * channels * plane;
    for (std::int64_t c = 0; c < channels; ++c)
      copy_floats(packed + c * columns + b * plane, plane, image + c * plane);
  }
}

}  // namespace

std::int64_t pointwise_piece_images(std::int64_t plane) {
  return plane >= kPointwisePieceColumns ? 1 : (kPointwisePieceColumns + plane - 1) / plane;
}

void pointwise_forward_batched(const Tensor& input, const Tensor& weight, const Tensor* bias, Tensor& output) {
  const Layout l = layout_of(input, weight);
  const Shape out_shape{l.batch, l.out, input.dim(2), input.dim(3)};
  if (output.shape() != out_shape) output = Tensor(out_shape);
  parallel_for(l.pieces, [&](std::int64_t i) {
    thread_local ScratchBuffer in_buffer, out_buffer;
    const Piece piece = l.piece(i);
    const std::int64_t columns = piece.images * l.plane;
    const float* x = input.data() + piece.first * l.in * l.plane;
    float* y = output.data() + piece.first * l.out * l.plane;
    if (piece.images > 1) {
      float* packed = in_buffer.get(l.in * columns);
      gather(input.data(), l.in, l.plane, piece, packed);
      x = packed;
      y = out_buffer.get(l.out * columns);
    }
    gemm(false, false, l.out, columns, l.in, weight.data(), x, y, false);
    if (bias) {
      for (std::int64_t c = 0; c < l.out; ++c) {
        const float value = (*bias)[c];
        for (std::int64_t j = 0; j < columns; ++j) y[c * columns + j] += value;
      }
    }
    if (piece.images > 1) scatter(y, l.out, l.plane, piece, output.data());
  });
}

void pointwise_backward_batched(const Tensor& input, const Tensor& weight, const Tensor& grad_output,
                                Tensor* grad_input, Tensor& grad_weight, Tensor* grad_bias) {
  const Layout l = layout_of(input, weight);
  if (grad_weight.shape() != weight.shape()) grad_weight = Tensor(weight.shape());
  if (grad_input && grad_input->shape() != input.shape()) *grad_input = Tensor(input.shape());
  if (grad_bias && grad_bias->numel() != l.out) *grad_bias = Tensor({l.out});
  // Per-piece parameter gradients, added in piece order below.
  std::vector<float> weight_parts(static_cast<std::size_t>(l.pieces * l.out * l.in));
  std::vector<float> bias_parts(static_cast<std::size_t>(grad_bias ? l.pieces * l.out : 0));
  parallel_for(l.pieces, [&](std::int64_t i) {
    thread_local ScratchBuffer in_buffer, grad_buffer, grad_in_buffer;
    const Piece piece = l.piece(i);
    const std::int64_t columns = piece.images * l.plane;
    const float* x = input.data() + piece.first * l.in * l.plane;
    const float* g = grad_output.data() + piece.first * l.out * l.plane;
    float* gx = grad_input ? grad_input->data() + piece.first * l.in * l.plane : nullptr;
    if (piece.images > 1) {
      float* packed_x = in_buffer.get(l.in * columns);
      float* packed_g = grad_buffer.get(l.out * columns);
      gather(input.data(), l.in, l.plane, piece, packed_x);
      gather(grad_output.data(), l.out, l.plane, piece, packed_g);
      x = packed_x;
      g = packed_g;
      if (gx) gx = grad_in_buffer.get(l.in * columns);
    }
    gemm(false, true, l.out, l.in, columns, g, x, weight_parts.data() + i * l.out * l.in, false);
    if (grad_bias) {
      for (std::int64_t c = 0; c < l.out; ++c) {
        float sum = 0.0f;
        for (std::int64_t j = 0; j < columns; ++j) sum += g[c * columns + j];
        bias_parts[static_cast<std::size_t>(i * l.out + c)] = sum;
      }
    }
    if (gx) {
      gemm(true, false, l.in, columns, l.out, weight.data(), g, gx, false);
      if (piece.images > 1) scatter(gx, l.in, l.plane, piece, grad_input->data());
    }
  });
  const std::int64_t per_part = l.out * l.in;
  for (std::int64_t i = 0; i < l.pieces; ++i) {
    const float* part = weight_parts.data() + i * per_part;
    for (std::int64_t j = 0; j < per_part; ++j) grad_weight[j] += part[j];
    if (grad_bias)
      for (std::int64_t c = 0; c < l.out; ++c) (*grad_bias)[c] += bias_parts[static_cast<std::size_t>(i * l.out + c)];
  }
}

}  // namespace mite::nn
