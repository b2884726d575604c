// Weights trained in PyTorch load into mite and give PyTorch's outputs. The fixture in
// tests/classify/data/pytorch/ was written by scripts/pytorch/export_fixture.py (PyTorch 1.13.1,
// Debian 12's python3-torch) from the reference module scripts/pytorch/microbotnet.py: a
// MicroBotNet x0.32 state_dict in the authors' layout (1 input channel, 10 classes, non-trivial
// BatchNorm statistics), saved as the authors' checkpoints are and converted by
// scripts/pytorch/convert_authors_checkpoint.py, four fixed inputs and PyTorch's eval-mode
// logits for them. torch is not needed to run this.
#include <gtest/gtest.h>

#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "autonomy/classify/models.hpp"
#include "tests/classify/pytorch_fixture.hpp"

namespace mite::classify {
namespace {

using namespace interop;

const fs::path kWeights = kFixtureDir / "microbotnet_x032_1ch.safetensors";

Fixture load_fixture() { return interop::load_fixture(kFixtureDir / "microbotnet_x032_1ch.json"); }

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

// A tensor whose name differs from the layout (here the authors' lastBN spelled differently) is
// refused with both names in the message, not silently left at its initial value.
TEST(PytorchInterop, RenamedTensorIsRefused) {
  nn::SafetensorsFile copy = nn::read_safetensors(kWeights.string());
  tensor_named(copy, "features.3.conv.8.lastBN.weight").name = "features.3.conv.8.lastbn.weight";
  TempFile file("renamed");
  nn::write_safetensors(file.string(), copy);
  try {
    load_classifier(file.string());
    FAIL() << "a renamed tensor was accepted";
  } catch (const std::exception& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("missing features.3.conv.8.lastBN.weight"), std::string::npos) << message;
    EXPECT_NE(message.find("unexpected features.3.conv.8.lastbn.weight"), std::string::npos) << message;
  }
}

// Files mite wrote before it used the authors' names (the shipped Fashion-MNIST weights among
// them) hold features.N.conv.8.* for the residual blocks' projection BN: they still load, to the
// same logits; a file holding both spellings is refused (the old one is then unexpected).
TEST(PytorchInterop, FilesWithMitesEarlierNamesStillLoad) {
  const Fixture f = load_fixture();
  const nn::SafetensorsFile original = nn::read_safetensors(kWeights.string());
  nn::SafetensorsFile legacy = original;
  int renamed = 0;
  for (nn::NamedTensor& t : legacy.tensors) {
    const std::size_t at = t.name.find(".lastBN.");
    if (at == std::string::npos) continue;
    t.name.erase(at, 7);
    ++renamed;
  }
  EXPECT_EQ(renamed, 35);  // 7 residual blocks x 5 BN entries at x0.32
  EXPECT_LE(logits_error_of_copy(legacy, "legacy", f), kTolerance);

  nn::SafetensorsFile both = original;
  both.tensors.push_back(tensor_named(legacy, "features.3.conv.8.weight"));
  TempFile file("both");
  nn::write_safetensors(file.string(), both);
  EXPECT_THROW(load_classifier(file.string()), std::runtime_error);
}

// The exported files of many tools drop BatchNorm's num_batches_tracked; PyTorch loads them, so
// mite does too (the counter does not change the outputs).
TEST(PytorchInterop, NumBatchesTrackedIsOptional) {
  const Fixture f = load_fixture();
  nn::SafetensorsFile copy = nn::read_safetensors(kWeights.string());
  std::erase_if(copy.tensors, [](const nn::NamedTensor& t) { return t.name.ends_with("num_batches_tracked"); });
  EXPECT_LE(logits_error_of_copy(copy, "no_counters", f), kTolerance);
}

}  // namespace
}  // namespace mite::classify
