// The classify task in the world: cards carrying Fashion-MNIST test images, a camera that
// sees them, a network trained for the test (one short epoch: the accuracy is not the point
// here, the bookkeeping is), scored against the label pass.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "tests/support/process.hpp"

using mite::testing::read_text_file;
using mite::testing::run_process;
using nlohmann::json;

namespace {

class ClassifyRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(mite::testing::make_temp_dir("classify"));
    const json train = {{"model", {{"family", "microbotnet"}, {"width", 0.32}, {"input_channels", 1}, {"input_size", 32}, {"classes", 10}}},
                        {"dataset", {{"name", "fashion-mnist"}, {"train_limit", 512}, {"test_limit", 64}}},
                        {"training", {{"epochs", 1}, {"batch_size", 64}, {"learning_rate", 0.05}, {"seed", 1}}},
                        {"output", *dir_ + "/model"},
                        {"progress_every", 0}};
    std::ofstream(*dir_ + "/train.json") << train.dump();
    const auto r = run_process({MITE_BINARY, "train", *dir_ + "/train.json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::string scenario = read_text_file(std::string(MITE_SOURCE_DIR) + "/tests/scenarios/data/classify_cards.json");
    scenario.replace(scenario.find("WEIGHTS"), 7, *dir_ + "/model/weights.safetensors");
    std::ofstream(*dir_ + "/scenario.json") << scenario;
  }
  static json run(const std::vector<std::string>& extra = {}) {
    const std::string out = mite::testing::make_temp_dir("classify_run") + "/out";
    std::vector<std::string> argv = {MITE_BINARY, "run", *dir_ + "/scenario.json", "--out", out};
    argv.insert(argv.end(), extra.begin(), extra.end());
    const auto r = run_process(argv);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return json::parse(read_text_file(out + "/report.json"));
  }
  static std::string* dir_;
};
std::string* ClassifyRun::dir_ = nullptr;

}  // namespace

TEST_F(ClassifyRun, AnswersAreScoredAgainstTheLabelPassAndPaidFor) {
  const json report = run();
  const json& robot = report["robots"][0];
  const json& c = robot["classification"][0];
  const auto frames = c["frames_classified"].get<std::int64_t>();
  ASSERT_GT(frames, 10);
  EXPECT_LE(frames, robot["camera"]["frames"].get<std::int64_t>());
  const double accuracy = c["accuracy"].get<double>();
  EXPECT_GE(accuracy, 0.0);
  EXPECT_LE(accuracy, 1.0);
  std::int64_t total = 0, diagonal = 0;
  for (std::size_t t = 0; t < c["confusion"].size(); ++t)
    for (std::size_t p = 0; p < c["confusion"][t].size(); ++p) {
      total += c["confusion"][t][p].get<std::int64_t>();
      if (t == p) diagonal += c["confusion"][t][p].get<std::int64_t>();
    }
  EXPECT_EQ(total, frames);
  EXPECT_EQ(diagonal, c["correct"].get<std::int64_t>());
  // Every frame with a card is an inference, paid for when it starts; its answer is scored when
  // it arrives, so the last one may still be on its way at the end.
  const auto inferences = c["frames_with_card"].get<std::int64_t>();
  EXPECT_GE(inferences, frames);
  EXPECT_LE(inferences, frames + 1);
  EXPECT_EQ(robot["tasks"][0]["invocations"], inferences);
  EXPECT_EQ(robot["tasks"][0]["delivered"], frames);
  // MicroBotNet x0.32 on a 1x32x32 input: 745,504 true MACs per inference (mite models).
  EXPECT_EQ(c["macs_per_inference"], 745504);
  for (const auto& e : robot["energy"]["components"])
    if (e["component"] == "classifier" && e["unit"] == "mac_fp32") {
      EXPECT_EQ(e["count"].get<std::int64_t>(), inferences * 745504);
    }
}

TEST_F(ClassifyRun, OffloadingChangesWhoPaysNotTheAnswers) {
  const json onboard = run();
  const json offload = run({"--set", "/robots/0/tasks/0/placement=\"offload\""});
  EXPECT_EQ(onboard["robots"][0]["classification"][0]["confusion"], offload["robots"][0]["classification"][0]["confusion"]);
  EXPECT_EQ(offload["robots"][0]["tasks"][0]["offloaded"], offload["robots"][0]["tasks"][0]["invocations"]);
  EXPECT_GT(offload["robots"][0]["energy"]["by_category"]["radio"].get<double>(), 0.0);
  EXPECT_EQ(offload["robots"][0]["energy"]["by_category"]["compute"].get<double>(), 0.0);
}

TEST_F(ClassifyRun, BadCardsAndWeightsAreRefusedWithTheirPath) {
  const std::pair<const char*, const char*> cases[] = {
      {"/robots/0/tasks/0/weights=\"missing.safetensors\"", "/robots/0/tasks/0/weights: "},
      {"/world/cards/0/image={\"index\": 10000}", "/world/cards/0/image/index: expected an integer in [0, 9999], got 10000"},
      {"/world/cards/0/image={\"file\": \"card.png\"}", "/world/cards/0/image/file: "},
      {"/world/cards/1/image={}", "/world/cards/1/image: expected either"},
      {"/world/cards/2/width_m=0", "/world/cards/2/width_m: expected a number in (0, 100], got 0"},
  };
  for (const auto& [set, expected] : cases) {
    const auto r = run_process({MITE_BINARY, "validate", *dir_ + "/scenario.json", "--set", set});
    EXPECT_EQ(r.exit_code, 2) << set;
    EXPECT_NE(r.err.find(expected), std::string::npos) << set << "\n" << r.err;
  }
}
