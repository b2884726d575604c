// Weights trained in PyTorch load into mite and give PyTorch's outputs. The fixture in
// tests/classify/data/pytorch/ was written by scripts/pytorch/export_fixture.py (PyTorch 1.13.1,
// Debian 12's python3-torch) from the reference module scripts/pytorch/microbotnet.py: a
// MicroBotNet x0.32 state_dict (1 input channel, 10 classes, non-trivial BatchNorm statistics),
// four fixed inputs and PyTorch's eval-mode logits for them. torch is not needed to run this.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "autonomy/classify/models.hpp"
#include "autonomy/classify/train_job.hpp"
#include "autonomy/nn/safetensors.hpp"

namespace mite::classify {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Largest |mite - PyTorch| logit allowed. PyTorch's own float32 logits differ from its float64
// ones by 3.7e-7 on these inputs (the fixture records it); summation order differs between the
// two implementations, so allow a few hundred times that, still far below the logits' spread.
constexpr double kTolerance = 1e-4;

const fs::path kFixtureDir = fs::path(MITE_SOURCE_DIR) / "tests" / "classify" / "data" / "pytorch";
const fs::path kWeights = kFixtureDir / "microbotnet_x032_1ch.safetensors";

json read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  return json::parse(in);
}

nn::Shape shape_of(const json& j) { return j.get<nn::Shape>(); }

struct Fixture {
  nn::Tensor inputs;
  std::vector<float> logits;  // PyTorch, [n, classes] row-major
  std::int64_t classes = 0;
  std::vector<std::int64_t> argmax;
};

Fixture load_fixture() {
  const json j = read_json(kFixtureDir / "microbotnet_x032_1ch.json");
  Fixture f;
  f.inputs = nn::Tensor(shape_of(j.at("input_shape")), j.at("inputs").get<std::vector<float>>());
  f.logits = j.at("logits").get<std::vector<float>>();
  f.classes = j.at("logits_shape").at(1).get<std::int64_t>();
  f.argmax = j.at("argmax").get<std::vector<std::int64_t>>();
  return f;
}

std::vector<std::int64_t> argmax_rows(const std::vector<float>& logits, std::int64_t classes) {
  std::vector<std::int64_t> out;
  for (std::size_t row = 0; row + static_cast<std::size_t>(classes) <= logits.size(); row += static_cast<std::size_t>(classes)) {
    const auto begin = logits.begin() + static_cast<std::ptrdiff_t>(row);
    out.push_back(std::max_element(begin, begin + classes) - begin);
  }
  return out;
}

double max_abs_difference(const nn::Tensor& ours, const std::vector<float>& theirs) {
  if (static_cast<std::size_t>(ours.numel()) != theirs.size()) return INFINITY;
  double worst = 0.0;
  for (std::size_t i = 0; i < theirs.size(); ++i) {
    worst = std::max(worst, std::abs(static_cast<double>(ours[static_cast<std::int64_t>(i)]) - theirs[i]));
  }
  return worst;
}

// The loading path of `mite eval` and of a scenario's classify task.
nn::Tensor logits_of(const std::string& weights, const nn::Tensor& inputs, nn::Mode mode, bool fold) {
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

nn::NamedTensor& tensor_named(nn::SafetensorsFile& file, const std::string& name) {
  for (nn::NamedTensor& t : file.tensors)
    if (t.name == name) return t;
  throw std::runtime_error("no tensor " + name);
}

// Every state_dict key, shape and dtype of the PyTorch reference module, at several widths and
// input channel counts (x0.10 exercises the block without expansion conv, x1.50 the widened
// head), and its parameter count, equal mite's.
TEST(PytorchInterop, StateDictNamesShapesAndParameterCountsMatchTheReferenceModule) {
  const json models = read_json(kFixtureDir / "state_dicts.json").at("models");
  ASSERT_GE(models.size(), 4u);
  for (const json& m : models) {
    ModelSpec spec;
    spec.family = Family::microbotnet;
    spec.width = m.at("width").get<double>();
    spec.input_channels = m.at("input_channels").get<std::int64_t>();
    spec.classes = m.at("classes").get<std::int64_t>();
    auto model = build_model(spec);
    const std::vector<nn::StateEntry> ours = nn::state_of(*model);
    const json& theirs = m.at("state");
    SCOPED_TRACE(display_name(spec) + ", " + std::to_string(spec.input_channels) + " input channels");
    ASSERT_EQ(ours.size(), theirs.size());
    for (std::size_t i = 0; i < ours.size(); ++i) {
      EXPECT_EQ(ours[i].name, theirs[i].at(0).get<std::string>()) << "entry " << i;
      const bool counter = ours[i].counter != nullptr;
      EXPECT_EQ(counter ? "I64" : "F32", theirs[i].at(2).get<std::string>()) << ours[i].name;
      const nn::Shape shape = counter ? nn::Shape{} : ours[i].value->shape();
      EXPECT_EQ(shape, shape_of(theirs[i].at(1))) << ours[i].name;
    }
    EXPECT_EQ(nn::count_model(*model, input_shape(spec)).parameters, m.at("parameters").get<std::int64_t>());
  }
}

TEST(PytorchInterop, PytorchWeightsLoadThroughLoadClassifierWithTheirSpec) {
  const Classifier c = load_classifier(kWeights.string());
  EXPECT_EQ(c.spec.family, Family::microbotnet);
  EXPECT_DOUBLE_EQ(c.spec.width, 0.32);
  EXPECT_EQ(c.spec.input_channels, 1);
  EXPECT_EQ(c.spec.input_size, 32);
  EXPECT_EQ(c.spec.classes, 10);
  // The BatchNorm buffers are PyTorch's, not defaults.
  const nn::SafetensorsFile file = nn::read_safetensors(kWeights.string());
  const nn::NamedTensor* counter = file.find("features.5.conv.4.num_batches_tracked");
  ASSERT_NE(counter, nullptr);
  EXPECT_EQ(counter->dtype, nn::DType::i64);
  EXPECT_EQ(counter->i64, std::vector<std::int64_t>{6});
  for (const nn::StateEntry& e : nn::state_of(*c.model)) {
    if (e.name == "features.5.conv.4.running_var") {
      EXPECT_EQ(e.value->values(), file.find(e.name)->f32);
    }
    if (e.name == "features.5.conv.4.num_batches_tracked") {
      EXPECT_EQ(*e.counter, 6);
    }
  }
}

// The acceptance check: PyTorch's eval-mode logits, in mite's eval mode (BatchNorm from running
// statistics) and in its inference mode with BatchNorm folded into the convolutions.
TEST(PytorchInterop, LogitsMatchPytorchInEvalAndFoldedInference) {
  const Fixture f = load_fixture();
  ASSERT_EQ(f.inputs.shape(), (nn::Shape{4, 1, 32, 32}));
  // The fixture discriminates: the inputs do not all give the same class.
  ASSERT_GT(std::set<std::int64_t>(f.argmax.begin(), f.argmax.end()).size(), 1u);
  ASSERT_EQ(argmax_rows(f.logits, f.classes), f.argmax);
  for (const bool fold : {false, true}) {
    const nn::Mode mode = fold ? nn::Mode::inference : nn::Mode::eval;
    const nn::Tensor ours = logits_of(kWeights.string(), f.inputs, mode, fold);
    ASSERT_EQ(ours.shape(), (nn::Shape{4, f.classes}));
    const double diff = max_abs_difference(ours, f.logits);
    std::cout << (fold ? "BN-folded inference" : "eval") << ": max |mite - PyTorch| logit = " << diff << "\n";
    RecordProperty(fold ? "max_abs_diff_folded" : "max_abs_diff_eval", std::to_string(diff));
    EXPECT_LE(diff, kTolerance) << (fold ? "folded" : "eval");
    EXPECT_EQ(argmax_rows(ours.values(), f.classes), f.argmax) << (fold ? "folded" : "eval");
  }
}

// The comparison can fail: a copy of the file with one tensor changed slightly, or with two
// blocks' tensors swapped (a wrong mapping with every name and shape still valid), loads
// without complaint and gives logits outside the tolerance.
TEST(PytorchInterop, PerturbedOrMisMappedWeightsAreDetected) {
  const Fixture f = load_fixture();
  const nn::SafetensorsFile original = nn::read_safetensors(kWeights.string());

  {
    nn::SafetensorsFile copy = original;
    // One weight of an SE's second linear (the first one's ReLU can hide a change: a unit that is
    // off for every input, as fc.0's row 0 is here, ignores its weights).
    tensor_named(copy, "features.7.conv.5.fc.2.weight").f32[3] += 0.25f;
    TempFile file("perturbed");
    nn::write_safetensors(file.string(), copy);
    const double diff = max_abs_difference(logits_of(file.string(), f.inputs, nn::Mode::eval, false), f.logits);
    std::cout << "one SE weight changed by 0.25" << ": max |mite - PyTorch| logit = " << diff << "\n";
    EXPECT_GT(diff, kTolerance) << "one SE weight changed by 0.25";
  }
  {
    nn::SafetensorsFile copy = original;
    tensor_named(copy, "features.2.conv.4.running_var").f32[0] *= 1.01f;  // a BN statistic, +1 %
    TempFile file("running_var");
    nn::write_safetensors(file.string(), copy);
    const double diff = max_abs_difference(logits_of(file.string(), f.inputs, nn::Mode::inference, true), f.logits);
    std::cout << "one running_var changed by 1 %" << ": max |mite - PyTorch| logit = " << diff << "\n";
    EXPECT_GT(diff, kTolerance) << "one running_var changed by 1 %";
  }
  {
    // Blocks 8 and 9 have identical shapes: swapping their tensors is a mapping error that the
    // strict name/shape checks cannot see.
    nn::SafetensorsFile copy = original;
    for (nn::NamedTensor& t : copy.tensors) {
      if (t.name.rfind("features.8.", 0) == 0) {
        std::swap(t.f32, tensor_named(copy, "features.9." + t.name.substr(11)).f32);
      }
    }
    TempFile file("swapped");
    nn::write_safetensors(file.string(), copy);
    const double diff = max_abs_difference(logits_of(file.string(), f.inputs, nn::Mode::eval, false), f.logits);
    std::cout << "blocks 8 and 9 swapped" << ": max |mite - PyTorch| logit = " << diff << "\n";
    EXPECT_GT(diff, kTolerance) << "blocks 8 and 9 swapped";
  }
}

// mite's loader is strict about names, so a safetensors file that also carried the inputs would
// be refused: that is why the fixture keeps them in a separate JSON file.
TEST(PytorchInterop, ExtraTensorInTheWeightsFileIsRefused) {
  nn::SafetensorsFile copy = nn::read_safetensors(kWeights.string());
  copy.tensors.push_back({"inputs", nn::DType::f32, {1}, {0.0f}, {}});
  TempFile file("extra");
  nn::write_safetensors(file.string(), copy);
  try {
    load_classifier(file.string());
    FAIL() << "an unexpected tensor was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("inputs"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mite::classify
