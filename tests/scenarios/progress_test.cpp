// The progress lines of `mite run` and `mite train`: drawn only on a terminal (`script` gives
// the command a pseudo-terminal), silenced by --quiet; and the training curves' picture.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "scenarios/cli/progress.hpp"
#include "scenarios/report/training_view.hpp"
#include "tests/support/process.hpp"

namespace mite::testing {
namespace {

namespace fs = std::filesystem;

ProcessResult on_terminal(const std::string& command) {
  return run_process({"/usr/bin/script", "-qec", command, "/dev/null"});
}

TEST(ProgressText, SimulationRateAndEta) {
  // 3 of 12 simulated seconds in 0.5 wall seconds: 6x real time, 9 s left take 1.5 s.
  EXPECT_EQ(scenarios::simulation_progress_text(3.0, 12.0, 0.5), "sim 3.0/12.0 s, 6.0x real time, ETA 2 s");
  EXPECT_EQ(scenarios::simulation_progress_text(0.0, 12.0, 0.0), "sim 0.0/12.0 s, 0.0x real time, ETA ?");
}

TEST(ProgressText, TrainingEtaCountsTheBatchesLeft) {
  classify::EpochReport r;
  r.epoch = 1;
  r.loss = 0.5;
  r.accuracy = 0.25;
  r.images_per_second = 128;
  // Epoch 1 of 2 at batch 2 of 4: 2 + 4 batches of 64 left at 128 images/s = 3 s.
  EXPECT_EQ(scenarios::training_progress_text(r, 2, 4, 2, 64),
            "epoch 1/2, batch 2/4, loss 0.5000, accuracy 25.0 %, 128 images/s, ETA 3 s");
}

TEST(RunProgress, ShownOnATerminalUnlessQuiet) {
  ASSERT_TRUE(fs::exists("/usr/bin/script")) << "util-linux's script is needed to give mite a terminal";
  const std::string dir = make_temp_dir("run_progress");
  const std::string run = std::string(MITE_BINARY) + " run " + MITE_SOURCE_DIR + "/scenarios/examples/tumble.json --out ";
  const auto shown = on_terminal(run + dir + "/shown");
  ASSERT_EQ(shown.exit_code, 0) << shown.out << shown.err;
  EXPECT_NE(shown.out.find("x real time, ETA"), std::string::npos) << shown.out;
  EXPECT_NE(shown.out.find("\r\033[K"), std::string::npos) << "the line is cleared before the summary";
  const auto quiet = on_terminal(run + dir + "/quiet --quiet");
  ASSERT_EQ(quiet.exit_code, 0) << quiet.out << quiet.err;
  EXPECT_EQ(quiet.out.find("real time, ETA"), std::string::npos) << quiet.out;
  const auto piped = run_process({MITE_BINARY, "run", std::string(MITE_SOURCE_DIR) + "/scenarios/examples/tumble.json", "--out",
                                  dir + "/piped"});
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(piped.err.find("real time, ETA"), std::string::npos) << "no progress line into a pipe: " << piped.err;
  // The report does not depend on whether the line was drawn.
  const auto hash = [&](const std::string& out) {
    return nlohmann::json::parse(read_text_file(dir + "/" + out + "/report.json")).at("trace_hash");
  };
  EXPECT_EQ(hash("shown"), hash("piped"));
  EXPECT_EQ(hash("quiet"), hash("piped"));
}

// PNG signature, then the IHDR chunk's big-endian width and height.
std::pair<int, int> png_size(const std::string& path) {
  const std::string bytes = read_text_file(path);
  if (bytes.size() < 24 || bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return {0, 0};
  const auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(bytes[at]) << 24) | (static_cast<unsigned char>(bytes[at + 1]) << 16) |
           (static_cast<unsigned char>(bytes[at + 2]) << 8) | static_cast<unsigned char>(bytes[at + 3]);
  };
  return {static_cast<int>(be32(16)), static_cast<int>(be32(20))};
}

TEST(TrainProgress, LiveLineOnATerminalPeriodicLinesElsewhereAndThePlot) {
  const std::string dir = make_temp_dir("train_progress");
  const auto config = [&](const std::string& out) {
    const nlohmann::json train = {
        {"model", {{"family", "microbotnet"}, {"width", 0.25}, {"input_channels", 1}, {"input_size", 32}, {"classes", 10}}},
        {"dataset", {{"name", "fashion-mnist"}, {"train_limit", 256}, {"test_limit", 64}}},
        {"training", {{"epochs", 2}, {"batch_size", 64}, {"learning_rate", 0.05}, {"seed", 1}}},
        {"output", dir + "/" + out},
        {"progress_every", 1}};
    const std::string path = dir + "/" + out + ".json";
    std::ofstream(path) << train.dump();
    return path;
  };
  const auto live = on_terminal(std::string(MITE_BINARY) + " train " + config("live"));
  ASSERT_EQ(live.exit_code, 0) << live.out;
  EXPECT_NE(live.out.find("epoch 1/2, batch 1/4, loss"), std::string::npos) << live.out;
  EXPECT_NE(live.out.find("epoch 2/2: loss"), std::string::npos) << "each epoch's line stays: " << live.out;
  EXPECT_EQ(live.out.find("epoch 1/2 batch 1/4 lr"), std::string::npos) << "no log lines beside the live line";

  const auto logged = run_process({MITE_BINARY, "train", config("logged")});
  ASSERT_EQ(logged.exit_code, 0) << logged.err;
  EXPECT_NE(logged.err.find("epoch 1/2 batch 1/4 lr"), std::string::npos) << logged.err;
  EXPECT_EQ(logged.err.find("\033[K"), std::string::npos) << "no terminal control codes into a pipe";

  const auto quiet = on_terminal(std::string(MITE_BINARY) + " train --quiet " + config("quiet"));
  ASSERT_EQ(quiet.exit_code, 0) << quiet.out;
  EXPECT_EQ(quiet.out.find("images/s"), std::string::npos) << quiet.out;
  EXPECT_NE(quiet.out.find("training.png"), std::string::npos) << quiet.out;

  for (const char* out : {"live", "logged", "quiet"}) {
    EXPECT_EQ(png_size(dir + "/" + out + "/training.png"), std::make_pair(800, 360)) << out;
  }
}

TEST(TrainingPlot, RefusesAMalformedCsvNamingTheLine) {
  const std::string dir = make_temp_dir("training_plot");
  EXPECT_THROW(scenarios::write_training_plot(dir), std::runtime_error) << "no training.csv";
  std::ofstream(dir + "/training.csv") << "epoch,learning_rate,train_loss,train_accuracy,test_accuracy,images_per_second\n"
                                       << "1,0.1,0.6,0.7,0.8,500\n2,0.1,nan,0.7,0.8,500\n";
  try {
    scenarios::write_training_plot(dir);
    FAIL() << "a NaN loss was plotted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("training.csv:3"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir + "/training.png"));
  std::ofstream(dir + "/training.csv") << "epoch,learning_rate,train_loss,train_accuracy,test_accuracy,images_per_second\n"
                                       << "1,0.1,0.6,0.7,0.8,500\n";
  EXPECT_EQ(scenarios::write_training_plot(dir), dir + "/training.png");
  EXPECT_EQ(png_size(dir + "/training.png"), std::make_pair(800, 360));
}

}  // namespace
}  // namespace mite::testing
