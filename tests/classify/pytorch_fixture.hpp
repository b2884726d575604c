#pragma once
// Helpers shared by the PyTorch interoperability tests: fixture files written by the scripts in
// scripts/pytorch/, logits comparison, and temporary weight files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "autonomy/classify/train_job.hpp"
#include "autonomy/nn/safetensors.hpp"

namespace mite::classify::interop {

namespace fs = std::filesystem;
using nlohmann::json;

// Largest |mite - PyTorch| logit allowed. PyTorch's own float32 logits differ from its float64
// ones by about 4e-7 on these inputs (the fixture records it); summation order differs between
// the two implementations, so allow a few hundred times that, still far below the logits' spread.
constexpr double kTolerance = 1e-4;

const fs::path kFixtureDir = fs::path(MITE_SOURCE_DIR) / "tests" / "classify" / "data" / "pytorch";

inline json read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  return json::parse(in);
}

inline nn::Shape shape_of(const json& j) { return j.get<nn::Shape>(); }

// Inputs and PyTorch's logits of one fixture JSON file.
struct Fixture {
  nn::Tensor inputs;
  std::vector<float> logits;  // PyTorch, [n, classes] row-major
  std::int64_t classes = 0;
  std::vector<std::int64_t> argmax;
};

inline Fixture load_fixture(const fs::path& path) {
  const json j = read_json(path);
  Fixture f;
  f.inputs = nn::Tensor(shape_of(j.at("input_shape")), j.at("inputs").get<std::vector<float>>());
  f.logits = j.at("logits").get<std::vector<float>>();
  f.classes = j.at("logits_shape").at(1).get<std::int64_t>();
  f.argmax = j.at("argmax").get<std::vector<std::int64_t>>();
  return f;
}

inline std::vector<std::int64_t> argmax_rows(const std::vector<float>& logits, std::int64_t classes) {
  std::vector<std::int64_t> out;
  for (std::size_t row = 0; row + static_cast<std::size_t>(classes) <= logits.size(); row += static_cast<std::size_t>(classes)) {
    const auto begin = logits.begin() + static_cast<std::ptrdiff_t>(row);
    out.push_back(std::max_element(begin, begin + classes) - begin);
  }
  return out;
}

inline double max_abs_difference(const nn::Tensor& ours, const std::vector<float>& theirs) {
  if (static_cast<std::size_t>(ours.numel()) != theirs.size()) return INFINITY;
  double worst = 0.0;
  for (std::size_t i = 0; i < theirs.size(); ++i) {
    worst = std::max(worst, std::abs(static_cast<double>(ours[static_cast<std::int64_t>(i)]) - theirs[i]));
  }
  return worst;
}

// The loading path of `mite eval` and of a scenario's classify task.
inline nn::Tensor logits_of(const std::string& weights, const nn::Tensor& inputs, nn::Mode mode, bool fold) {
  Classifier c = load_classifier(weights);
  if (fold) c.model->fold_batchnorm();
  return c.model->forward(inputs, mode);
}

class TempFile {
 public:
  explicit TempFile(const std::string& stem)
      : path_(fs::temp_directory_path() /
              ("mite_pytorch_" + stem + "_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
               ".safetensors")) {}
  ~TempFile() { fs::remove(path_); }
  std::string string() const { return path_.string(); }

 private:
  fs::path path_;
};

inline nn::NamedTensor& tensor_named(nn::SafetensorsFile& file, const std::string& name) {
  for (nn::NamedTensor& t : file.tensors)
    if (t.name == name) return t;
  throw std::runtime_error("no tensor " + name);
}

// Writes `file` to a temporary path and returns the logits of loading it.
inline double logits_error_of_copy(const nn::SafetensorsFile& file, const std::string& stem, const Fixture& f,
                                   nn::Mode mode = nn::Mode::eval) {
  TempFile temp(stem);
  nn::write_safetensors(temp.string(), file);
  return max_abs_difference(logits_of(temp.string(), f.inputs, mode, mode == nn::Mode::inference), f.logits);
}

}  // namespace mite::classify::interop
