// The zoo in the reference layouts: mite's state names equal those of each family's public
// PyTorch code (docs/MODELS.md), so files load both ways strictly; small baselines with
// non-trivial weights, saved as the authors' checkpoints are and converted by
// scripts/pytorch/convert_authors_checkpoint.py, give PyTorch's logits. Fixtures:
// tests/classify/data/pytorch/reference/, written by scripts/pytorch/export_reference_fixtures.py.
#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <vector>

#include "autonomy/classify/models.hpp"
#include "tests/classify/pytorch_fixture.hpp"

namespace mite::classify {
namespace {

using namespace interop;

const fs::path kReferenceDir = kFixtureDir / "reference";

ModelSpec spec_of(const json& model) {
  ModelSpec spec;
  spec.family = parse_family(model.at("family").get<std::string>());
  spec.width = model.at("width").get<double>();
  spec.input_channels = model.at("input_channels").get<std::int64_t>();
  spec.input_size = model.at("input_size").get<std::int64_t>();
  spec.classes = model.at("classes").get<std::int64_t>();
  return spec;
}

// What mite writes (nn::save_model's tensors) has exactly the reference module's keys, shapes
// and dtypes in its order, so PyTorch's strict load_state_dict accepts it; the parameter counts
// are the paper's.
TEST(ReferenceLayout, MitesFilesHoldExactlyTheReferenceKeys) {
  const json models = read_json(kReferenceDir / "state_dicts.json").at("models");
  ASSERT_EQ(models.size(), 9u);
  for (const json& m : models) {
    const ModelSpec spec = spec_of(m.at("model"));
    SCOPED_TRACE(display_name(spec));
    auto model = build_model(spec);
    const nn::SafetensorsFile ours = nn::state_to_safetensors(*model);
    const json& theirs = m.at("state");
    ASSERT_EQ(ours.tensors.size(), theirs.size());
    for (std::size_t i = 0; i < theirs.size(); ++i) {
      EXPECT_EQ(ours.tensors[i].name, theirs[i].at(0).get<std::string>()) << "entry " << i;
      EXPECT_EQ(ours.tensors[i].shape, shape_of(theirs[i].at(1))) << ours.tensors[i].name;
      EXPECT_EQ(nn::dtype_name(ours.tensors[i].dtype), theirs[i].at(2).get<std::string>()) << ours.tensors[i].name;
    }
    EXPECT_EQ(nn::count_model(*model, input_shape(spec)).parameters, m.at("parameters").get<std::int64_t>());
  }
}

// MobileNetV3-Small x0.10 (block 1 without expansion conv, squeeze-excite before its ReLU, a
// file without num_batches_tracked), MobileNet V1 and FD-MobileNet x0.125 in kuangliu's names.
TEST(ReferenceLayout, ConvertedCheckpointsGivePytorchsLogits) {
  for (const char* name : {"mobilenetv3_small_x010", "mobilenet_v1_x0125", "fd_mobilenet_x0125"}) {
    SCOPED_TRACE(name);
    const Fixture f = interop::load_fixture(kReferenceDir / (std::string(name) + ".json"));
    const std::string weights = (kReferenceDir / (std::string(name) + ".safetensors")).string();
    for (const bool fold : {false, true}) {
      const nn::Tensor ours = logits_of(weights, f.inputs, fold ? nn::Mode::inference : nn::Mode::eval, fold);
      const double diff = max_abs_difference(ours, f.logits);
      std::cout << name << (fold ? " BN-folded inference" : " eval") << ": max |mite - PyTorch| logit = " << diff
                << "\n";
      EXPECT_LE(diff, kTolerance);
      EXPECT_EQ(argmax_rows(ours.values(), f.classes), f.argmax);
    }
  }
  const nn::SafetensorsFile v3 = nn::read_safetensors((kReferenceDir / "mobilenetv3_small_x010.safetensors").string());
  for (const nn::NamedTensor& t : v3.tensors) EXPECT_FALSE(t.name.ends_with("num_batches_tracked")) << t.name;
  EXPECT_NE(v3.find("features.1.conv.2.fc.0.weight"), nullptr);  // the SE right after the depthwise BN
}

// Two MobileNet V1 blocks of identical shapes swapped: every name and shape is valid, the logits
// are not.
TEST(ReferenceLayout, SwappedBlocksAreDetected) {
  const Fixture f = interop::load_fixture(kReferenceDir / "mobilenet_v1_x0125.json");
  nn::SafetensorsFile copy = nn::read_safetensors((kReferenceDir / "mobilenet_v1_x0125.safetensors").string());
  for (nn::NamedTensor& t : copy.tensors) {
    if (t.name.rfind("layers.7.", 0) == 0) std::swap(t.f32, tensor_named(copy, "layers.8." + t.name.substr(9)).f32);
  }
  const double diff = logits_error_of_copy(copy, "v1_swapped", f);
  std::cout << "MobileNet V1 blocks 7 and 8 swapped: max |mite - PyTorch| logit = " << diff << "\n";
  EXPECT_GT(diff, kTolerance);
}

}  // namespace
}  // namespace mite::classify
