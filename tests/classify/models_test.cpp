// Every count of the spec's tables (specs/microbotnet.md), computed from the built networks.
#include <gtest/gtest.h>

#include "autonomy/classify/models.hpp"

namespace mite::classify {
namespace {

nn::ModelCounts counts_of(const ModelSpec& spec) { return nn::count_model(*build_model(spec), input_shape(spec)); }

TEST(Div8, FollowsTheReferenceRounding) {
  EXPECT_EQ(div8(16 * 0.32), 8);
  EXPECT_EQ(div8(72 * 0.32), 24);
  EXPECT_EQ(div8(576 * 0.32), 184);
  EXPECT_EQ(div8(184 * 0.32), 56);
  EXPECT_EQ(div8(576 * 0.25), 144);
  EXPECT_EQ(div8(21.0), 24);  // 21 -> 24 (nearest multiple)
  EXPECT_EQ(div8(44.0), 48);  // 44 + 4 = 48
  EXPECT_EQ(div8(11.0), 16);  // 8 < 0.9 * 11, so one more step
}

struct TableRow {
  Family family;
  double width;
  std::int64_t paper_macs;
  std::int64_t params;
};

class PaperTable : public ::testing::TestWithParam<TableRow> {};

TEST_P(PaperTable, PaperConventionMacsAndParametersMatch) {
  const TableRow row = GetParam();
  ModelSpec spec;
  spec.family = row.family;
  spec.width = row.width;
  const nn::ModelCounts counts = counts_of(spec);
  EXPECT_EQ(counts.paper_macs, row.paper_macs) << display_name(spec);
  EXPECT_EQ(counts.parameters, row.params) << display_name(spec);
}

INSTANTIATE_TEST_SUITE_P(
    Spec, PaperTable,
    ::testing::Values(TableRow{Family::microbotnet, 0.25, 697'662, 160'162},
                      TableRow{Family::microbotnet, 0.32, 932'886, 236'658},
                      TableRow{Family::microbotnet, 1.00, 6'597'218, 2'044'298},
                      TableRow{Family::mobilenet_v3_small, 0.25, 2'540'820, 124'050},
                      TableRow{Family::mobilenet_v3_small, 1.00, 18'891'842, 1'518'594},
                      TableRow{Family::mobilenet_v1, 0.25, 3'539'456, 215'642},
                      TableRow{Family::mobilenet_v1, 1.00, 47'187'968, 3'217'226},
                      TableRow{Family::fd_mobilenet, 0.25, 1'029'888, 128'730},
                      TableRow{Family::fd_mobilenet, 1.00, 11'983'872, 1'886'538}));

TEST(PaperTable, SqueezeNetCountedOnceAndAsPublished) {
  ModelSpec spec;
  spec.family = Family::squeezenet;
  const nn::ModelCounts counts = counts_of(spec);
  EXPECT_EQ(counts.parameters, 730'314);
  EXPECT_EQ(counts.paper_macs, 23'902'378);
  std::int64_t duplicate = 0;
  for (const nn::LayerCount& layer : counts.layers)
    if (layer.name == thop_double_counted_layer(spec)) duplicate = layer.paper_macs;
  EXPECT_EQ(duplicate, 10);
  EXPECT_EQ(counts.paper_macs + duplicate, 23'902'388);
}

TEST(MicroBotNet, X032PartsMatchTheSpec) {
  const nn::ModelCounts counts = counts_of(ModelSpec{});
  std::int64_t conv = 0, linear_macs = 0, linear_paper = 0, pools = 0, batchnorm = 0;
  for (const nn::LayerCount& layer : counts.layers) {
    if (layer.kind == "conv2d") conv += layer.paper_macs;
    if (layer.kind == "linear") {
      linear_macs += layer.macs;
      linear_paper += layer.paper_macs;
    }
    if (layer.kind == "adaptive_avg_pool") pools += layer.paper_macs;
    if (layer.kind == "batchnorm") batchnorm += layer.paper_macs;
  }
  EXPECT_EQ(conv, 694'144);
  EXPECT_EQ(linear_macs, 88'224);
  EXPECT_EQ(linear_paper, 2 * 88'224 - 1'290);
  EXPECT_EQ(pools, 7'840);
  EXPECT_EQ(batchnorm, 2 * 27'872);
  EXPECT_EQ(counts.macs, 782'368);
  EXPECT_EQ(counts.elementwise.at("batchnorm"), 27'872);
}

TEST(MicroBotNet, SpatialSizesAndOutputShape) {
  auto model = build_model(ModelSpec{});
  EXPECT_EQ(model->output_shape({1, 3, 32, 32}), (nn::Shape{1, 10}));
  ModelSpec gray;
  gray.input_channels = 1;
  gray.input_size = 28;
  EXPECT_EQ(build_model(gray)->output_shape({2, 1, 28, 28}), (nn::Shape{2, 10}));
  ModelSpec tiny;  // SqueezeNet's second max pool needs at least 3x3
  tiny.family = Family::squeezenet;
  tiny.input_size = 4;
  EXPECT_THROW(build_model(tiny), std::invalid_argument);
}

TEST(MicroBotNet, StateNamesFollowTheReferenceStateDict) {
  auto model = build_model(ModelSpec{});
  std::vector<std::string> names;
  for (const nn::StateEntry& e : nn::state_of(*model)) names.push_back(e.name);
  auto has = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) != names.end(); };
  EXPECT_EQ(names.front(), "features.0.0.weight");
  EXPECT_TRUE(has("features.0.1.running_var"));
  EXPECT_TRUE(has("features.1.conv.3.weight"));       // block 1 depthwise
  EXPECT_FALSE(has("features.1.conv.5.fc.0.weight"));  // block 1 has no SE
  EXPECT_TRUE(has("features.2.conv.5.fc.0.weight"));
  EXPECT_TRUE(has("features.2.conv.5.fc.2.weight"));
  EXPECT_TRUE(has("features.10.conv.8.lastBN.num_batches_tracked"));  // residual: the authors' lastBN
  EXPECT_FALSE(has("features.10.conv.8.num_batches_tracked"));
  EXPECT_TRUE(has("features.6.conv.8.running_mean"));  // stride 2, no shortcut: a plain BN
  EXPECT_TRUE(has("features.11.1.running_mean"));
  EXPECT_TRUE(has("features.13.weight"));
  EXPECT_EQ(names[names.size() - 2], "classifier.1.weight");
  EXPECT_EQ(names.back(), "classifier.1.bias");
}

TEST(Zoo, FamilyNamesRoundTrip) {
  for (Family f : {Family::microbotnet, Family::mobilenet_v3_small, Family::mobilenet_v1, Family::fd_mobilenet,
                   Family::squeezenet})
    EXPECT_EQ(parse_family(family_name(f)), f);
  EXPECT_THROW(parse_family("resnet"), std::invalid_argument);
}

TEST(Zoo, EveryModelRunsForward) {
  for (Family f : {Family::microbotnet, Family::mobilenet_v3_small, Family::mobilenet_v1, Family::fd_mobilenet,
                   Family::squeezenet}) {
    ModelSpec spec;
    spec.family = f;
    spec.width = 0.25;
    auto model = build_initialised_model(spec, 1);
    nn::Tensor x(input_shape(spec), 0.5f);
    const nn::Tensor y = model->forward(x, nn::Mode::inference);
    EXPECT_EQ(y.numel(), 10) << family_name(f);
  }
}

}  // namespace
}  // namespace mite::classify
