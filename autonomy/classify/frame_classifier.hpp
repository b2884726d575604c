#pragma once
// Classifying a region of a camera frame with a trained network: crop, area-average resample to
// the network's input, normalise, forward. Takes plain pixels (row-major, interleaved channels,
// the layout of render::Image) and returns the answer with what it cost in operations.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "autonomy/classify/train_job.hpp"

namespace mite::classify {

struct FrameView {
  std::span<const std::uint8_t> pixels;  // height rows of width * channels bytes
  int width = 0;
  int height = 0;
  int channels = 1;  // 1 (grey) or 3 (RGB)
};

struct FrameCrop {
  int x = 0, y = 0;
  int width = 0, height = 0;  // 0 = to the frame's edge
};

struct FrameInputOptions {
  // The crop is resampled to content_size x content_size and centred in the network's input
  // with a black border: a network trained on 28x28 Fashion-MNIST padded to 32 wants 28.
  std::int64_t content_size = 0;  // 0 = the classifier's content_size (or the whole input)
};

struct FrameClassification {
  std::int64_t label = -1;
  std::vector<float> logits;         // the network's output, one per class
  std::vector<float> probabilities;  // softmax of the logits
  // MACs by precision, element-wise ops of the forward pass (the classifier's counts for this
  // input shape, shared with it)
  std::shared_ptr<const nn::ModelCounts> network;
  std::int64_t pixels_read = 0;      // crop pixels x channels
  std::int64_t resample_adds = 0;    // one per pixel read, plus one scale per input value
};

// The network input [1, c, s, s] for a crop of the frame. Grey networks on RGB frames use the
// channel mean; RGB networks on grey frames repeat the grey value. Throws on an empty crop.
nn::Tensor frame_to_input(const FrameView& frame, const FrameCrop& crop, const ModelSpec& spec,
                          const Preprocess& preprocess, const FrameInputOptions& options = {});

FrameClassification classify_frame(Classifier& classifier, const FrameView& frame, const FrameCrop& crop,
                                   const FrameInputOptions& options = {});

}  // namespace mite::classify
