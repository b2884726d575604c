#pragma once
// `mite train CONFIG.json` and `mite eval WEIGHTS`: a validated training configuration, the run
// that writes weights + curves + report, and loading a trained classifier back with its spec.
#include <atomic>
#include <cstdint>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "autonomy/classify/models.hpp"
#include "autonomy/classify/trainer.hpp"
#include "autonomy/nn/op_counts.hpp"
#include "autonomy/nn/safetensors.hpp"
#include "sim/problems.hpp"

namespace mite::classify {

struct DatasetChoice {
  std::string name = "fashion-mnist";  // "fashion-mnist" or "cifar10"
  std::string directory;               // empty: the Debian location for Fashion-MNIST
  std::int64_t test_limit = 0;         // evaluate on the first n test images; 0 = all
};

struct TrainJob {
  ModelSpec model;
  DatasetChoice dataset;
  TrainConfig training;
  std::string output_directory = "mite-train";
  std::int64_t progress_every = 50;  // batches between progress lines; 0 = only epoch lines
  int threads = 1;                   // nn worker threads; the weights do not depend on it
  // Polled after every batch: once true, training stops with TrainingInterrupted, writing nothing.
  const std::atomic<bool>* interrupt = nullptr;
};

// Training stopped on TrainJob::interrupt (a signal, `mite train`); nothing was written.
class TrainingInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Every problem of a training config, each starting with its JSON pointer, e.g.
// "/training/batch_size: expected an integer in [2, 65536], got 0"; what() lists them one a line.
class TrainConfigError : public std::invalid_argument {
 public:
  explicit TrainConfigError(sim::Problems problems);
  const sim::Problems& problems() const { return problems_; }

 private:
  sim::Problems problems_;
};

// Validates every key (type, range, unknown keys with a did-you-mean) and throws
// TrainConfigError with all the problems found, as a scenario reports them. Keys and defaults:
// docs/MODELS.md. read_train_job adds the file's name to each problem.
TrainJob parse_train_job(const nlohmann::json& config);
TrainJob read_train_job(const std::string& path);

ImageDataset load_dataset(const DatasetChoice& choice, bool train);

struct TrainOutcome {
  std::vector<EpochReport> epochs;
  EvalReport test;
  std::string weights_path;
};

// Trains, prints progress lines to `log`, then writes into the output directory (created only
// then, so a job that fails or is interrupted leaves nothing): weights.safetensors
// (metadata: model spec, preprocessing, dataset and its image size, test accuracy), training.csv (one row per epoch),
// report.json (config, curves, final test and per-class accuracy). With `on_batch`, every batch
// is reported to it instead of the periodic batch lines in `log` (a live progress line).
TrainOutcome run_train_job(const TrainJob& job, std::ostream& log, const TrainProgress& on_batch = {});

// A trained network with what is needed to feed it.
struct Classifier {
  ModelSpec spec;
  Preprocess preprocess;
  std::unique_ptr<nn::Sequential> model;
  nlohmann::json metadata;
  std::int64_t content_size = 0;  // the training images' size inside the padded input (0 = all)
  // classify_frame's op counts for the last input shape it saw. They depend only on the layers
  // and the shape, and counting them again cost a fifth of the network's own forward pass.
  // Whatever changes `model` clears it (quantize_classifier does). Shared, so that each
  // result can hold it without copying its per-layer table.
  std::vector<std::int64_t> counted_shape;
  std::shared_ptr<const nn::ModelCounts> counted;
};
// Reads weights written by run_train_job (the spec comes from the file's metadata).
Classifier load_classifier(const std::string& weights_path);
// The same from a safetensors file already read; `source` names it in messages.
Classifier load_classifier(const nn::SafetensorsFile& file, const std::string& source);
// Top-1 and per-class accuracy on a dataset's test split, as JSON (what `mite eval --json` prints).
nlohmann::json evaluate_classifier(const std::string& weights_path, const DatasetChoice& dataset);

// The human-readable form of evaluate_classifier's JSON (what `mite eval` prints without --json).
std::string evaluation_text(const nlohmann::json& evaluation);

// Quantises the classifier to int8 (nn::quantize_int8), calibrated on the first
// `calibration_images` images of `calibration` in batches of 64.
void quantize_classifier(Classifier& classifier, const ImageDataset& calibration, std::int64_t calibration_images = 512);
// Float and int8 top-1 on the test split, calibrating on the training split: the accuracy change.
nlohmann::json evaluate_int8(const std::string& weights_path, const DatasetChoice& dataset,
                             std::int64_t calibration_images = 512);

}  // namespace mite::classify
