#include "scenarios/train/classifier_commands.hpp"

#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "autonomy/classify/array_eval.hpp"
#include "autonomy/classify/model_table.hpp"
#include "autonomy/classify/train_job.hpp"
#include "scenarios/cli/exit_codes.hpp"
#include "scenarios/cli/progress.hpp"
#include "scenarios/cli/stop_signals.hpp"
#include "scenarios/config/load.hpp"
#include "scenarios/report/training_view.hpp"
#include "scenarios/train/slipd_train.hpp"

namespace mite::scenarios {
namespace {

struct TrainArgs {
  bool models_json = false;
  std::string train_config;
  bool train_quiet = false;
  std::string eval_weights, eval_dataset = "fashion-mnist", eval_directory;
  bool eval_json = false, eval_int8 = false;
  std::int64_t eval_limit = 0;
  std::string eval_input;
};

}  // namespace

std::vector<RegisteredCommand> add_trainer_commands(CLI::App& app) {
  auto a = std::make_shared<TrainArgs>();
  auto* models = app.add_subcommand("models", "List the classifier zoo: parameters, true MACs, element-wise ops, "
                                              "paper-convention MACs and activation memory");
  models->add_flag("--json", a->models_json, "Print the table as JSON");

  auto* train = app.add_subcommand("train", "Train a classifier from a config (model, dataset, schedule, augmentation, seed; "
                                            "writes weights.safetensors, training.csv and report.json), or a Leaky-SLIPD "
                                            "mask from a config with \"kind\": \"slipd\" (writes mask.txt; docs/MODELS.md)");
  train->add_option("CONFIG", a->train_config, "Training config JSON, e.g. models/microbotnet-x032-fashion-mnist.json")->required();
  train->add_flag("--quiet", a->train_quiet, "No progress: neither the live line (on a terminal) nor the periodic batch lines");

  auto* eval = app.add_subcommand("eval", "Top-1 and per-class accuracy of trained weights on a dataset's test split");
  eval->add_option("WEIGHTS", a->eval_weights, "weights.safetensors written by mite train")->required();
  eval->add_option("--dataset", a->eval_dataset, "fashion-mnist (Debian's copy) or cifar10")
      ->check(CLI::IsMember({"fashion-mnist", "cifar10"}));
  eval->add_option("--directory", a->eval_directory, "Dataset folder (required for cifar10: its .bin files)");
  eval->add_option("--limit", a->eval_limit, "Evaluate only the first N test images")->check(CLI::NonNegativeNumber);
  eval->add_flag("--int8", a->eval_int8, "Also quantise to int8 (calibrated on 512 training images) and report both accuracies");
  eval->add_flag("--json", a->eval_json, "Print JSON");
  eval->add_option("--input", a->eval_input,
                   "Instead of a dataset's accuracy, the logits and argmax of every image in a float32 .npy array "
                   "(N, C, H, W), preprocessed only as the weights' metadata says (docs/MODELS.md)");

  return {
      {models,
       [a] {
             if (a->models_json)
               std::printf("%s\n", classify::model_table_json().dump(2).c_str());
             else
               std::printf("%s", classify::model_table_text().c_str());
             return kExitOk;
       }},
      {train,
       [a] {
             // A missing file, a directory, /dev/zero: refused by the bounded reader, by name.
             if (is_slipd_train_config(a->train_config)) return run_slipd_train_command(a->train_config, std::cerr);
             classify::TrainJob job;
             try {
               job = classify::read_train_job(a->train_config);
             } catch (const classify::TrainConfigError& e) {
               throw InputError(e.problems());  // every problem, each naming the file and JSON pointer
             } catch (const std::invalid_argument& e) {
               throw InputError({e.what()});  // read_train_job names the file
             }
             if (a->train_quiet) job.progress_every = 0;
             job.interrupt = &stop_requested();
             catch_stop_signals();
             StatusLine line(a->train_quiet);
             classify::TrainProgress on_batch;
             if (line.shown())
               on_batch = [&](const classify::EpochReport& r, std::int64_t batch, std::int64_t batches) {
                 if (batch == batches) {  // the epoch's line stays
                   line.clear();
                   std::fprintf(stderr, "epoch %lld/%lld: loss %.4f, train accuracy %.2f %%, %.0f images/s\n",
                                static_cast<long long>(r.epoch), static_cast<long long>(job.training.epochs), r.loss,
                                100.0 * r.accuracy, r.images_per_second);
                   return;
                 }
                 if (!line.due()) return;
                 line.show(training_progress_text(r, batch, batches, job.training.epochs, job.training.batch_size));
               };
             const auto outcome = classify::run_train_job(job, std::cerr, on_batch);
             line.clear();
             write_training_plot(job.output_directory);
             std::fprintf(stderr, "wrote weights.safetensors (test top-1 %.2f %%), training.csv, training.png and report.json to %s\n",
                          100.0 * outcome.test.top1, job.output_directory.c_str());
             return kExitOk;
       }},
      {eval,
       [a] {
             classify::DatasetChoice dataset;
             dataset.name = a->eval_dataset;
             dataset.directory = a->eval_directory;
             dataset.test_limit = a->eval_limit;
             nlohmann::json result;
             try {
               if (!a->eval_input.empty()) {
                 result = classify::evaluate_array(a->eval_weights, a->eval_input);
                 std::printf("%s", a->eval_json ? (result.dump(2) + "\n").c_str() : classify::array_evaluation_text(result).c_str());
                 return kExitOk;
               }
               result = a->eval_int8 ? classify::evaluate_int8(a->eval_weights, dataset) : classify::evaluate_classifier(a->eval_weights, dataset);
             } catch (const std::invalid_argument& e) {
               throw InputError({e.what()});
             }
             if (a->eval_json || a->eval_int8)
               std::printf("%s\n", result.dump(2).c_str());
             else
               std::printf("%s", classify::evaluation_text(result).c_str());
             return kExitOk;
       }},
  };
}

}  // namespace mite::scenarios
