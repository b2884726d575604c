#include "autonomy/classify/array_eval.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "autonomy/nn/npy.hpp"

namespace mite::classify {
namespace {

constexpr std::int64_t kBatch = 64;  // images per forward pass (the logits do not depend on it)

}  // namespace

nlohmann::json evaluate_images(const Classifier& classifier, const nn::Tensor& images, const std::string& source) {
  const nn::Shape& s = images.shape();
  const ModelSpec& spec = classifier.spec;
  if (s.size() != 4) {
    throw std::invalid_argument(source + ": array of shape " + nn::shape_string(s) + "; expected (N, C, H, W)");
  }
  const std::int64_t n = s[0], channels = s[1], h = s[2], w = s[3];
  const std::int64_t size = spec.input_size;
  if (channels != spec.input_channels || h > size || w > size || h < 1 || w < 1) {
    throw std::invalid_argument(source + ": array of shape " + nn::shape_string(s) + "; " + display_name(spec) +
                                " takes (N, " + std::to_string(spec.input_channels) + ", H, W) with H and W in [1, " +
                                std::to_string(size) + "]");
  }
  const Preprocess& p = classifier.preprocess;
  const std::int64_t top = (size - h) / 2, left = (size - w) / 2;
  nlohmann::json logits = nlohmann::json::array(), argmax = nlohmann::json::array();
  for (std::int64_t start = 0; start < n; start += kBatch) {
    const std::int64_t count = std::min(kBatch, n - start);
    nn::Tensor batch({count, channels, size, size}, (0.0f - p.mean) / p.std);
    for (std::int64_t b = 0; b < count; ++b)
      for (std::int64_t c = 0; c < channels; ++c)
        for (std::int64_t y = 0; y < h; ++y)
          for (std::int64_t x = 0; x < w; ++x)
            batch.at(b, c, y + top, x + left) = (images.at(start + b, c, y, x) - p.mean) / p.std;
    // Eval mode: BatchNorm from the running statistics, unfolded, as PyTorch's model.eval().
    const nn::Tensor out = classifier.model->forward(batch, nn::Mode::inference);
    const std::int64_t classes = out.shape()[1];
    for (std::int64_t b = 0; b < count; ++b) {
      std::vector<float> row(out.values().begin() + b * classes, out.values().begin() + (b + 1) * classes);
      argmax.push_back(std::max_element(row.begin(), row.end()) - row.begin());
      logits.push_back(row);
    }
  }
  return {{"model", display_name(spec)},
          {"images", n},
          {"preprocess", {{"pad_to", size}, {"mean", p.mean}, {"std", p.std}}},
          {"logits", logits},
          {"argmax", argmax}};
}

nlohmann::json evaluate_array(const std::string& weights_path, const std::string& npy_path) {
  const Classifier classifier = load_classifier(weights_path);
  const nn::Tensor images = nn::read_npy_f32(npy_path);
  nlohmann::json result = evaluate_images(classifier, images, npy_path);
  result["weights"] = weights_path;
  result["input"] = npy_path;
  return result;
}

std::string array_evaluation_text(const nlohmann::json& evaluation) {
  std::ostringstream text;
  text << evaluation.at("model").get<std::string>() << " on " << evaluation.at("images").get<std::int64_t>()
       << " images of " << evaluation.at("input").get<std::string>() << "\n";
  const nlohmann::json& logits = evaluation.at("logits");
  for (std::size_t i = 0; i < logits.size(); ++i) {
    text << "  " << i << ": argmax " << evaluation.at("argmax")[i].get<std::int64_t>() << ", logits";
    for (const auto& v : logits[i]) {
      char number[32];
      std::snprintf(number, sizeof number, " %.6g", v.get<double>());
      text << number;
    }
    text << "\n";
  }
  return text.str();
}

}  // namespace mite::classify
