#include "autonomy/classify/frame_classifier.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "autonomy/nn/loss.hpp"

namespace mite::classify {
namespace {

struct Region {
  int x0, y0, x1, y1;  // half-open
};

Region clip(const FrameView& frame, const FrameCrop& crop) {
  const int x1 = crop.width > 0 ? crop.x + crop.width : frame.width;
  const int y1 = crop.height > 0 ? crop.y + crop.height : frame.height;
  Region r{std::max(0, crop.x), std::max(0, crop.y), std::min(frame.width, x1), std::min(frame.height, y1)};
  if (r.x0 >= r.x1 || r.y0 >= r.y1) throw std::invalid_argument("frame crop is empty or outside the frame");
  return r;
}

}  // namespace

nn::Tensor frame_to_input(const FrameView& frame, const FrameCrop& crop, const ModelSpec& spec,
                          const Preprocess& preprocess, const FrameInputOptions& options) {
  if (frame.channels != 1 && frame.channels != 3) throw std::invalid_argument("frames have 1 or 3 channels");
  if (frame.pixels.size() != static_cast<std::size_t>(frame.width) * frame.height * frame.channels) {
    throw std::invalid_argument("frame pixel buffer does not match its size");
  }
  const Region r = clip(frame, crop);
  const std::int64_t size = spec.input_size;
  const std::int64_t content = options.content_size > 0 ? std::min(options.content_size, size) : size;
  const std::int64_t border = (size - content) / 2;
  const float black = (0.0f - preprocess.mean) / preprocess.std;
  nn::Tensor input({1, spec.input_channels, size, size}, black);
  const double sx = static_cast<double>(r.x1 - r.x0) / static_cast<double>(content);
  const double sy = static_cast<double>(r.y1 - r.y0) / static_cast<double>(content);
  for (std::int64_t c = 0; c < spec.input_channels; ++c) {
    for (std::int64_t oy = 0; oy < content; ++oy) {
      // Area average over the source pixels whose top-left corner falls in the output cell
      // (at least one), a deterministic box filter in fixed order.
      const int y0 = r.y0 + static_cast<int>(std::floor(static_cast<double>(oy) * sy));
      const int y1 = std::max(y0 + 1, r.y0 + static_cast<int>(std::floor(static_cast<double>(oy + 1) * sy)));
      for (std::int64_t ox = 0; ox < content; ++ox) {
        const int x0 = r.x0 + static_cast<int>(std::floor(static_cast<double>(ox) * sx));
        const int x1 = std::max(x0 + 1, r.x0 + static_cast<int>(std::floor(static_cast<double>(ox + 1) * sx)));
        std::uint32_t sum = 0, count = 0;
        for (int y = y0; y < std::min(y1, r.y1); ++y)
          for (int x = x0; x < std::min(x1, r.x1); ++x) {
            const std::uint8_t* p = frame.pixels.data() + (static_cast<std::size_t>(y) * frame.width + x) * frame.channels;
            if (spec.input_channels == 1 && frame.channels == 3) {
              sum += p[0] + p[1] + p[2];
              count += 3;
            } else {
              sum += p[frame.channels == 3 ? c : 0];
              count += 1;
            }
          }
        const float value = static_cast<float>(sum) / static_cast<float>(std::max(1u, count)) / 255.0f;
        input.at(0, c, oy + border, ox + border) = (value - preprocess.mean) / preprocess.std;
      }
    }
  }
  return input;
}

FrameClassification classify_frame(Classifier& classifier, const FrameView& frame, const FrameCrop& crop,
                                   const FrameInputOptions& options) {
  FrameInputOptions effective = options;
  if (effective.content_size == 0) effective.content_size = classifier.content_size;
  const nn::Tensor input = frame_to_input(frame, crop, classifier.spec, classifier.preprocess, effective);
  const nn::Tensor logits = classifier.model->forward(input, nn::Mode::inference);
  FrameClassification result;
  result.label = nn::argmax_rows(logits).at(0);
  for (std::int64_t i = 0; i < logits.numel(); ++i) result.logits.push_back(logits[i]);
  double peak = logits[0], sum = 0.0;
  for (std::int64_t i = 1; i < logits.numel(); ++i) peak = std::max(peak, static_cast<double>(logits[i]));
  for (std::int64_t i = 0; i < logits.numel(); ++i) sum += std::exp(logits[i] - peak);
  for (std::int64_t i = 0; i < logits.numel(); ++i) result.probabilities.push_back(static_cast<float>(std::exp(logits[i] - peak) / sum));
  if (classifier.counted_shape != input.shape()) {
    classifier.counted = std::make_shared<const nn::ModelCounts>(nn::count_model(*classifier.model, input.shape()));
    classifier.counted_shape = input.shape();
  }
  result.network = classifier.counted;
  const Region r = clip(frame, crop);
  result.pixels_read = static_cast<std::int64_t>(r.x1 - r.x0) * (r.y1 - r.y0) * frame.channels;
  result.resample_adds = result.pixels_read + input.numel();
  return result;
}

}  // namespace mite::classify
