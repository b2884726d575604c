// mite train / mite eval: config validation, a tiny end-to-end run, weights loading back.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "autonomy/classify/train_job.hpp"

namespace mite::classify {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string message_of(const json& config) {
  try {
    parse_train_job(config);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(TrainJob, DefaultsFollowThePaperRecipe) {
  const TrainJob job = parse_train_job(json::object());
  EXPECT_EQ(job.model.family, Family::microbotnet);
  EXPECT_DOUBLE_EQ(job.model.width, 0.32);
  EXPECT_EQ(job.model.input_channels, 1);
  EXPECT_EQ(job.training.optimizer, OptimizerKind::sgd);
  EXPECT_DOUBLE_EQ(job.training.sgd.momentum, 0.9);
  EXPECT_DOUBLE_EQ(job.training.sgd.weight_decay, 5e-4);
  EXPECT_EQ(job.training.preprocess.pad_to, 32);
}

TEST(TrainJob, RejectionsNameTheJsonPointer) {
  EXPECT_EQ(message_of({{"training", {{"batch_sise", 64}}}}), "/training/batch_sise: unknown key (did you mean \"batch_size\"?)");
  EXPECT_EQ(message_of({{"training", {{"batch_size", 1}}}}), "/training/batch_size: expected an integer in [2, 65536], got 1");
  EXPECT_EQ(message_of({{"model", {{"family", "resnet"}}}}).rfind("/model/family: expected one of \"microbotnet\"", 0), 0u);
  EXPECT_EQ(message_of({{"augmentation", {{"horizontal_flip", "yes"}}}}),
            "/augmentation/horizontal_flip: expected true or false, got \"yes\"");
  EXPECT_EQ(message_of({{"model", 3}}), "/model: expected an object, got 3");
}

TEST(TrainJob, EveryProblemIsReportedAtOnceAsInAScenario) {
  const json config = {{"progres_every", 1}, {"model", {{"width", 9.0}}}, {"training", {{"batch_sise", 64}, {"epochs", 0}}}};
  try {
    parse_train_job(config);
    FAIL() << "expected TrainConfigError";
  } catch (const TrainConfigError& e) {
    const sim::Problems expected{"/progres_every: unknown key (did you mean \"progress_every\"?)",
                                 "/model/width: expected a number in [0.05, 4], got 9.0",
                                 "/training/batch_sise: unknown key (did you mean \"batch_size\"?)",
                                 "/training/epochs: expected an integer in [1, 10000], got 0"};
    EXPECT_EQ(e.problems(), expected);
    EXPECT_EQ(std::string(e.what()), expected[0] + "\n" + expected[1] + "\n" + expected[2] + "\n" + expected[3]);
  }
}

void write_idx(const std::string& path, std::vector<std::uint32_t> dims, const std::vector<std::uint8_t>& values) {
  std::vector<std::uint8_t> b{0, 0, 0x08, static_cast<std::uint8_t>(dims.size())};
  for (std::uint32_t d : dims)
    for (int shift : {24, 16, 8, 0}) b.push_back(static_cast<std::uint8_t>(d >> shift));
  b.insert(b.end(), values.begin(), values.end());
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

TEST(TrainJob, TinyRunWritesWeightsThatLoadAndEvaluate) {
  const fs::path dir = fs::temp_directory_path() / "mite_classify_train_job";
  fs::remove_all(dir);
  fs::create_directories(dir / "data");
  // Two classes told apart by brightness.
  for (const char* split : {"train", "t10k"}) {
    const int n = 24;
    std::vector<std::uint8_t> pixels, labels;
    for (int i = 0; i < n; ++i) {
      labels.push_back(static_cast<std::uint8_t>(i % 2));
      for (int p = 0; p < 28 * 28; ++p) pixels.push_back(static_cast<std::uint8_t>(i % 2 ? 200 + p % 50 : p % 50));
    }
    write_idx((dir / "data" / (std::string(split) + "-images-idx3-ubyte")).string(), {n, 28, 28}, pixels);
    write_idx((dir / "data" / (std::string(split) + "-labels-idx1-ubyte")).string(), {n}, labels);
  }
  const json config = {{"model", {{"width", 0.25}}},
                       {"dataset", {{"directory", (dir / "data").string()}}},
                       {"training", {{"epochs", 2}, {"batch_size", 12}, {"optimizer", "adam"}, {"learning_rate", 0.01}, {"threads", 2}}},
                       {"output", (dir / "out").string()},
                       {"progress_every", 1}};
  std::ostringstream log;
  const TrainOutcome outcome = run_train_job(parse_train_job(config), log);
  EXPECT_NE(log.str().find("epoch 2/2 batch 2/2"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("images/s"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "out" / "training.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "report.json"));
  ASSERT_EQ(outcome.epochs.size(), 2u);

  const Classifier loaded = load_classifier(outcome.weights_path);
  EXPECT_EQ(loaded.spec.input_channels, 1);
  EXPECT_DOUBLE_EQ(loaded.spec.width, 0.25);
  EXPECT_EQ(loaded.content_size, 28);  // 28x28 images padded into the 32x32 input
  const json eval = evaluate_classifier(outcome.weights_path, {"fashion-mnist", (dir / "data").string(), 0});
  EXPECT_EQ(eval["images"], 24);
  EXPECT_DOUBLE_EQ(eval["top1"].get<double>(), outcome.test.top1);
  EXPECT_TRUE(eval["per_class"].contains("Trouser"));
  const std::string text = evaluation_text(eval);
  EXPECT_NE(text.find("MicroBotNet x0.25 on fashion-mnist: top-1 "), std::string::npos) << text;
  EXPECT_NE(text.find("  Ankle boot"), std::string::npos) << text;
  const json int8 = evaluate_int8(outcome.weights_path, {"fashion-mnist", (dir / "data").string(), 0}, 16);
  EXPECT_DOUBLE_EQ(int8["float_top1"].get<double>(), outcome.test.top1);
  EXPECT_EQ(int8["int8_macs"], nn::count_model(*loaded.model, input_shape(loaded.spec)).macs);
  // The int8 network answers like the float one on this easy task (at most 3 of 24 images differ).
  EXPECT_NEAR(int8["int8_top1"].get<double>(), outcome.test.top1, 3.0 / 24.0 + 1e-9) << int8.dump();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mite::classify
