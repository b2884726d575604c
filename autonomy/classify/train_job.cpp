#include "autonomy/classify/train_job.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "autonomy/nn/parallel.hpp"
#include "autonomy/nn/quantize.hpp"
#include "autonomy/nn/safetensors.hpp"
#include "sim/output_file.hpp"
#include "sim/bounded_file.hpp"
#include "sim/numeric_divergence.hpp"
#include "sim/printable.hpp"
#include "sim/problems.hpp"
#include "sim/strict_json.hpp"

namespace mite::classify {
namespace {

using nlohmann::json;

// The ranges a model spec and its preprocessing may take, in a training config and in the
// metadata of weights (bounded before any model is built from them: docs/RELIABILITY.md).
struct Bounds {
  double lo, hi;
};
struct IntegerBounds {
  std::int64_t lo, hi;
};
constexpr Bounds kWidth{0.05, 4.0};
constexpr IntegerBounds kInputChannels{1, 3};
constexpr IntegerBounds kInputSize{8, 256};
constexpr IntegerBounds kClasses{2, 1000};
constexpr Bounds kDropout{-1.0, 0.95};
constexpr Bounds kMean{-10.0, 10.0};
constexpr Bounds kStd{1e-6, 10.0};
constexpr IntegerBounds kPadTo{1, 256};
constexpr IntegerBounds kContentSize{1, 256};

// Reads metadata fields of weights, refusing a missing, mistyped or out-of-range one by its
// name: sim::BadInputFile, with the range and never the file's value.
class MetadataFields {
 public:
  MetadataFields(const std::string& text, std::string source, std::string entry) : source_(std::move(source)), entry_(std::move(entry)) {
    try {
      object_ = sim::parse_json_strict<json>(text);
    } catch (const sim::StrictJsonError& e) {
      refuse(e.pointer(), e.problem());
    } catch (const json::exception& e) {
      refuse("", "not valid JSON: " + sim::json_error_summary(e.what()));
    }
    if (!object_.is_object()) refuse("", "not a JSON object");
  }
  double number(const std::string& key, Bounds b, std::optional<double> fallback = std::nullopt) const {
    const auto it = object_.find(key);
    if (it == object_.end() && fallback) return *fallback;
    if (it == object_.end() || !it->is_number() || !(it->get<double>() >= b.lo && it->get<double>() <= b.hi))
      refuse("/" + key, "expected a number in [" + sim::format_number(b.lo) + ", " + sim::format_number(b.hi) + "]");
    return it->get<double>();
  }
  std::int64_t integer(const std::string& key, IntegerBounds b) const {
    const auto it = object_.find(key);
    const bool in_range = it != object_.end() && it->is_number_integer() &&
                          (it->is_number_unsigned() ? it->get<std::uint64_t>() <= static_cast<std::uint64_t>(b.hi)
                                                    : it->get<std::int64_t>() >= b.lo && it->get<std::int64_t>() <= b.hi) &&
                          it->get<std::int64_t>() >= b.lo;
    if (!in_range)
      refuse("/" + key, "expected an integer in [" + std::to_string(b.lo) + ", " + std::to_string(b.hi) + "]");
    return it->get<std::int64_t>();
  }
  std::string text(const std::string& key) const {
    const auto it = object_.find(key);
    if (it == object_.end() || !it->is_string()) refuse("/" + key, "expected a string");
    return it->get<std::string>();
  }

 private:
  [[noreturn]] void refuse(const std::string& pointer, const std::string& problem) const {
    throw sim::BadInputFile(sim::printable(source_) + ": metadata " + entry_ + sim::printable(pointer) + ": " + problem);
  }
  json object_;
  std::string source_, entry_;
};
// A training config is a hand-written JSON file like a scenario.
constexpr std::uint64_t kMaxTrainConfigBytes = 16u << 20;

// A JSON object whose keys are checked against the allowed set. Every problem is added to
// `problems` and the read gives its fallback, so one pass reports all of them.
class Section {
 public:
  Section(const json& value, std::string pointer, std::vector<std::string> allowed, sim::Problems& problems)
      : pointer_(std::move(pointer)), problems_(problems) {
    if (!value.is_object()) {
      bad(pointer_.empty() ? "/" : pointer_, "an object", value);
      return;
    }
    value_ = &value;
    for (const auto& [key, item] : value.items()) {
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      const std::optional<std::string> best = sim::did_you_mean(key, allowed);
      problems_.push_back(path(key) + ": unknown key" + (best ? " (did you mean \"" + *best + "\"?)" : ""));
    }
  }
  bool has(const std::string& key) const { return value_ && value_->contains(key); }
  const json& at(const std::string& key) const { return value_->at(key); }

  double number(const std::string& key, double fallback, double lo, double hi) const {
    if (!has(key)) return fallback;
    const json& v = at(key);
    if (!v.is_number() || v.get<double>() < lo || v.get<double>() > hi)
      return bad(path(key), "a number in [" + sim::format_number(lo) + ", " + sim::format_number(hi) + "]", v), fallback;
    return v.get<double>();
  }
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) const {
    if (!has(key)) return fallback;
    const json& v = at(key);
    if (!v.is_number_integer() || v.get<std::int64_t>() < lo || v.get<std::int64_t>() > hi)
      return bad(path(key), "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", v), fallback;
    return v.get<std::int64_t>();
  }
  bool boolean(const std::string& key, bool fallback) const {
    if (!has(key)) return fallback;
    if (!at(key).is_boolean()) return bad(path(key), "true or false", at(key)), fallback;
    return at(key).get<bool>();
  }
  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& options) const {
    if (!has(key)) return fallback;
    const json& v = at(key);
    std::string list;
    for (const std::string& o : options) list += (list.empty() ? "" : ", ") + ("\"" + o + "\"");
    if (!v.is_string() || std::find(options.begin(), options.end(), v.get<std::string>()) == options.end())
      return bad(path(key), "one of " + list, v), fallback;
    return v.get<std::string>();
  }
  std::string text(const std::string& key, const std::string& fallback) const {
    if (!has(key)) return fallback;
    if (!at(key).is_string()) return bad(path(key), "a string", at(key)), fallback;
    return at(key).get<std::string>();
  }

 private:
  std::string path(const std::string& key) const { return pointer_ + "/" + key; }
  void bad(const std::string& pointer, const std::string& expected, const json& got) const {
    problems_.push_back(pointer + ": expected " + expected + ", got " + got.dump());
  }
  const json* value_ = nullptr;
  std::string pointer_;
  sim::Problems& problems_;
};

json spec_to_json(const ModelSpec& spec) {
  return {{"family", family_name(spec.family)}, {"width", spec.width}, {"input_channels", spec.input_channels},
          {"input_size", spec.input_size},      {"classes", spec.classes}, {"dropout", spec.dropout}};
}

json preprocess_to_json(const Preprocess& p) { return {{"pad_to", p.pad_to}, {"mean", p.mean}, {"std", p.std}}; }

std::string percent(double fraction) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << 100.0 * fraction << " %";
  return s.str();
}

}  // namespace

TrainConfigError::TrainConfigError(sim::Problems problems)
    : std::invalid_argument([&problems] {
        std::string text;
        for (const std::string& p : problems) text += (text.empty() ? "" : "\n") + p;
        return text;
      }()),
      problems_(std::move(problems)) {}

TrainJob parse_train_job(const json& config) {
  sim::Problems problems;
  const Section root(config, "", {"model", "dataset", "training", "augmentation", "normalisation", "output",
                                  "progress_every"}, problems);
  TrainJob job;
  if (root.has("model")) {
    const Section m(root.at("model"), "/model", {"family", "width", "input_channels", "input_size", "classes", "dropout"}, problems);
    job.model.family = parse_family(m.choice("family", "microbotnet",
                                             {"microbotnet", "mobilenetv3-small", "mobilenet-v1", "fd-mobilenet", "squeezenet"}));
    job.model.width = m.number("width", 0.32, kWidth.lo, kWidth.hi);
    job.model.input_channels = m.integer("input_channels", 1, kInputChannels.lo, kInputChannels.hi);
    job.model.input_size = m.integer("input_size", 32, kInputSize.lo, kInputSize.hi);
    job.model.classes = m.integer("classes", 10, kClasses.lo, kClasses.hi);
    job.model.dropout = m.number("dropout", -1.0, kDropout.lo, kDropout.hi);
  } else {
    job.model.input_channels = 1;
  }
  if (root.has("dataset")) {
    const Section d(root.at("dataset"), "/dataset", {"name", "directory", "train_limit", "test_limit"}, problems);
    job.dataset.name = d.choice("name", "fashion-mnist", {"fashion-mnist", "cifar10"});
    job.dataset.directory = d.text("directory", "");
    job.training.train_limit = d.integer("train_limit", 0, 0, 1'000'000'000);
    job.dataset.test_limit = d.integer("test_limit", 0, 0, 1'000'000'000);
  }
  if (root.has("training")) {
    const Section t(root.at("training"), "/training",
                    {"epochs", "batch_size", "optimizer", "learning_rate", "momentum", "weight_decay", "nesterov",
                     "schedule", "step_epochs", "gamma", "seed", "beta1", "beta2", "threads"}, problems);
    TrainConfig& c = job.training;
    c.epochs = t.integer("epochs", 1, 1, 10'000);
    c.batch_size = t.integer("batch_size", 128, 2, 65'536);
    c.optimizer = t.choice("optimizer", "sgd", {"sgd", "adam"}) == "adam" ? OptimizerKind::adam : OptimizerKind::sgd;
    const double default_rate = c.optimizer == OptimizerKind::adam ? 1e-3 : 0.1;
    const double rate = t.number("learning_rate", default_rate, 0.0, 10.0);
    c.sgd.learning_rate = c.adam.learning_rate = rate;
    c.sgd.momentum = t.number("momentum", 0.9, 0.0, 0.999);
    c.sgd.weight_decay = c.adam.weight_decay = t.number("weight_decay", 5e-4, 0.0, 1.0);
    c.sgd.nesterov = t.boolean("nesterov", false);
    c.adam.beta1 = t.number("beta1", 0.9, 0.0, 0.9999);
    c.adam.beta2 = t.number("beta2", 0.999, 0.0, 0.99999);
    const std::string schedule = t.choice("schedule", "cosine", {"constant", "step", "cosine"});
    c.schedule = schedule == "step" ? ScheduleKind::step : schedule == "constant" ? ScheduleKind::constant : ScheduleKind::cosine;
    c.step_epochs = t.integer("step_epochs", 50, 1, 10'000);
    c.step_gamma = t.number("gamma", 0.1, 0.0, 1.0);
    c.seed = static_cast<std::uint64_t>(t.integer("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
    job.threads = static_cast<int>(t.integer("threads", 1, 1, 64));
  }
  if (root.has("augmentation")) {
    const Section a(root.at("augmentation"), "/augmentation", {"crop_padding", "horizontal_flip", "noise_sigma"}, problems);
    job.training.augmentation.crop_padding = a.integer("crop_padding", 0, 0, 16);
    job.training.augmentation.horizontal_flip = a.boolean("horizontal_flip", false);
    job.training.augmentation.noise_sigma = a.number("noise_sigma", 0.0, 0.0, 255.0);
  }
  // Defaults: Fashion-MNIST's pixel mean and deviation; the image is padded to the model input.
  job.training.preprocess = {job.model.input_size, 0.2860f, 0.3530f};
  if (root.has("normalisation")) {
    const Section n(root.at("normalisation"), "/normalisation", {"mean", "std"}, problems);
    job.training.preprocess.mean = static_cast<float>(n.number("mean", 0.2860, kMean.lo, kMean.hi));
    job.training.preprocess.std = static_cast<float>(n.number("std", 0.3530, kStd.lo, kStd.hi));
  }
  job.output_directory = root.text("output", "mite-train");
  job.progress_every = root.integer("progress_every", 50, 0, 1'000'000);
  if (!problems.empty()) throw TrainConfigError(std::move(problems));
  return job;
}

TrainJob read_train_job(const std::string& path) {
  std::string text;
  try {
    text = sim::read_file_bounded(path, kMaxTrainConfigBytes);
  } catch (const sim::BadInputFile& e) {
    throw std::invalid_argument(e.what());
  }
  json config;
  try {
    config = sim::parse_json_strict<json>(text);
  } catch (const sim::StrictJsonError& e) {  // a duplicate key, an underflow: by path
    throw std::invalid_argument(sim::printable(path) + ": " + sim::printable(e.what()));
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(sim::printable(path) + ": byte " + std::to_string(e.byte) + ": not valid JSON: " +
                                sim::printable(e.what()));
  } catch (const json::exception& e) {  // a number beyond double
    throw std::invalid_argument(sim::printable(path) + ": not valid JSON: " + sim::printable(e.what()));
  }
  try {
    return parse_train_job(config);
  } catch (const TrainConfigError& e) {
    sim::Problems named;
    for (const std::string& p : e.problems()) named.push_back(sim::printable(path) + ": " + p);
    throw TrainConfigError(std::move(named));
  }
}

ImageDataset load_dataset(const DatasetChoice& choice, bool train) {
  if (choice.name == "cifar10") {
    if (choice.directory.empty()) throw std::invalid_argument("/dataset/directory: CIFAR-10 needs the directory of its .bin files");
    return load_cifar10(choice.directory, train);
  }
  ImageDataset data = load_fashion_mnist(choice.directory.empty() ? default_fashion_mnist_directory() : choice.directory, train);
  if (!train && choice.test_limit > 0 && choice.test_limit < data.size()) {
    data.labels.resize(static_cast<std::size_t>(choice.test_limit));
    data.pixels.resize(static_cast<std::size_t>(choice.test_limit * data.image_size()));
  }
  return data;
}

TrainOutcome run_train_job(const TrainJob& job, std::ostream& log, const TrainProgress& on_batch) {
  ImageDataset train = load_dataset(job.dataset, true);
  ImageDataset test = load_dataset(job.dataset, false);
  if (train.channels != job.model.input_channels) {
    throw std::invalid_argument("/model/input_channels: the dataset has " + std::to_string(train.channels) + " channels");
  }
  if (train.height > job.model.input_size) {
    throw std::invalid_argument("/model/input_size: smaller than the dataset's " + std::to_string(train.height) + " pixels");
  }
  auto model = build_initialised_model(job.model, job.training.seed);
  log << "training " << display_name(job.model) << " on " << job.dataset.name << " (" << train.size() << " images, "
      << job.training.epochs << " epochs, batch " << job.training.batch_size << ")\n";
  const std::int64_t every = job.progress_every;
  const auto progress = [&](const EpochReport& r, std::int64_t batch, std::int64_t batches) {
    if (job.interrupt && job.interrupt->load())
      throw TrainingInterrupted("interrupted in epoch " + std::to_string(r.epoch) + ", batch " + std::to_string(batch) + " of " +
                                std::to_string(batches) + "; nothing written");
    if (on_batch) {
      on_batch(r, batch, batches);
      return;
    }
    if (every > 0 && (batch % every == 0 || batch == batches)) {
      log << "epoch " << r.epoch << "/" << job.training.epochs << " batch " << batch << "/" << batches << " lr "
          << r.learning_rate << " loss " << std::fixed << std::setprecision(4) << r.loss << " acc " << percent(r.accuracy)
          << " " << std::setprecision(0) << r.images_per_second << " images/s" << std::defaultfloat << "\n";
    }
  };
  TrainOutcome outcome;
  // Restores the caller's thread count however training ends.
  struct ThreadScope {
    int saved = nn::thread_count();
    explicit ThreadScope(int threads) { nn::set_thread_count(threads); }
    ~ThreadScope() { nn::set_thread_count(saved); }
  } threads(job.threads);
  outcome.epochs = train_classifier(*model, train, &test, job.training, progress);
  outcome.test = evaluate(*model, test, job.training.preprocess);
  log << "test top-1 " << percent(outcome.test.top1) << " on " << outcome.test.images << " images\n";

  std::filesystem::create_directories(job.output_directory);
  outcome.weights_path = (std::filesystem::path(job.output_directory) / "weights.safetensors").string();
  nn::save_model(*model, outcome.weights_path,
                 {{"mite.model", spec_to_json(job.model).dump()},
                  {"mite.preprocess", preprocess_to_json(job.training.preprocess).dump()},
                  {"mite.dataset", job.dataset.name},
                  {"mite.dataset_image_size", std::to_string(train.height)},
                  {"mite.test_accuracy", std::to_string(outcome.test.top1)}});
  std::ostringstream csv;
  csv << "epoch,learning_rate,train_loss,train_accuracy,test_accuracy,images_per_second\n";
  json curves = json::array();
  for (const EpochReport& r : outcome.epochs) {
    csv << r.epoch << "," << r.learning_rate << "," << r.loss << "," << r.accuracy << ","
        << r.test_accuracy.value_or(0.0) << "," << r.images_per_second << "\n";
    curves.push_back({{"epoch", r.epoch}, {"learning_rate", r.learning_rate}, {"train_loss", r.loss},
                      {"train_accuracy", r.accuracy}, {"test_accuracy", r.test_accuracy.value_or(0.0)},
                      {"images_per_second", r.images_per_second}});
  }
  const json report = {{"model", spec_to_json(job.model)},
                       {"dataset", job.dataset.name},
                       {"seed", job.training.seed},
                       {"epochs", curves},
                       {"test", {{"images", outcome.test.images}, {"top1", outcome.test.top1}, {"per_class", outcome.test.per_class}}},
                       {"weights", outcome.weights_path}};
  // Each written whole, never through a link planted in the folder (sim/output_file.hpp).
  sim::write_file_atomic((std::filesystem::path(job.output_directory) / "training.csv").string(), csv.str());
  sim::write_file_atomic((std::filesystem::path(job.output_directory) / "report.json").string(), report.dump(2) + "\n");
  return outcome;
}

Classifier load_classifier(const std::string& weights_path) {
  return load_classifier(nn::read_safetensors(weights_path), weights_path);
}

Classifier load_classifier(const nn::SafetensorsFile& file, const std::string& weights_path) {
  if (!file.metadata.count("mite.model") || !file.metadata.count("mite.preprocess")) {
    throw sim::BadInputFile(sim::printable(weights_path) + ": no mite.model / mite.preprocess metadata (not written by mite train)");
  }
  // Every field is bounded before the model is built: a class count or width from the file
  // sizes every allocation that follows.
  Classifier c;
  const MetadataFields m(file.metadata.at("mite.model"), weights_path, "mite.model");
  try {
    c.spec.family = parse_family(m.text("family"));
  } catch (const std::invalid_argument&) {
    throw sim::BadInputFile(sim::printable(weights_path) + ": metadata mite.model/family: not a model family mite builds");
  }
  c.spec.width = m.number("width", kWidth);
  c.spec.input_channels = m.integer("input_channels", kInputChannels);
  c.spec.input_size = m.integer("input_size", kInputSize);
  c.spec.classes = m.integer("classes", kClasses);
  c.spec.dropout = m.number("dropout", kDropout, -1.0);
  const MetadataFields p(file.metadata.at("mite.preprocess"), weights_path, "mite.preprocess");
  c.preprocess = {p.integer("pad_to", kPadTo), static_cast<float>(p.number("mean", kMean)),
                  static_cast<float>(p.number("std", kStd))};
  if (file.metadata.count("mite.dataset_image_size")) {
    const std::string& text = file.metadata.at("mite.dataset_image_size");
    std::int64_t size = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), size);
    if (error != std::errc() || end != text.data() + text.size() || size < kContentSize.lo || size > kContentSize.hi)
      throw sim::BadInputFile(sim::printable(weights_path) + ": metadata mite.dataset_image_size: expected an integer in [" +
                              std::to_string(kContentSize.lo) + ", " + std::to_string(kContentSize.hi) + "]");
    c.content_size = size;
  }
  c.model = build_model(c.spec);
  nn::load_state(*c.model, with_legacy_names_updated(*c.model, file), weights_path);
  for (const auto& [key, value] : file.metadata) c.metadata[key] = value;
  return c;
}

nlohmann::json evaluate_classifier(const std::string& weights_path, const DatasetChoice& dataset) {
  Classifier c = load_classifier(weights_path);
  const ImageDataset test = load_dataset(dataset, false);
  const EvalReport r = evaluate(*c.model, test, c.preprocess);
  json per_class = json::object();
  for (std::size_t k = 0; k < r.per_class.size(); ++k) {
    per_class[k < test.class_names.size() ? test.class_names[k] : std::to_string(k)] = r.per_class[k];
  }
  return {{"weights", weights_path}, {"model", display_name(c.spec)}, {"dataset", dataset.name},
          {"images", r.images},      {"top1", r.top1},                 {"per_class", per_class}};
}

std::string evaluation_text(const nlohmann::json& evaluation) {
  std::ostringstream text;
  text << evaluation.at("model").get<std::string>() << " on " << evaluation.at("dataset").get<std::string>() << ": top-1 "
       << percent(evaluation.at("top1").get<double>()) << " of " << evaluation.at("images").get<std::int64_t>()
       << " images\n";
  for (const auto& [name, accuracy] : evaluation.at("per_class").items()) {
    text << "  " << std::left << std::setw(14) << name << std::right << percent(accuracy.get<double>()) << "\n";
  }
  return text.str();
}

void quantize_classifier(Classifier& classifier, const ImageDataset& calibration, std::int64_t calibration_images) {
  const std::int64_t n = std::min(calibration_images, calibration.size());
  if (n <= 0) throw std::invalid_argument("int8 calibration needs at least one image");
  std::vector<nn::Tensor> batches;
  std::vector<std::int64_t> indices;
  for (std::int64_t start = 0; start < n; start += 64) {
    indices.resize(static_cast<std::size_t>(std::min<std::int64_t>(64, n - start)));
    std::iota(indices.begin(), indices.end(), start);
    batches.push_back(make_batch(calibration, indices, classifier.preprocess));
  }
  nn::quantize_int8(*classifier.model, batches);
  classifier.counted_shape.clear();
}

nlohmann::json evaluate_int8(const std::string& weights_path, const DatasetChoice& dataset,
                             std::int64_t calibration_images) {
  Classifier c = load_classifier(weights_path);
  const ImageDataset test = load_dataset(dataset, false);
  const EvalReport float_report = evaluate(*c.model, test, c.preprocess);
  quantize_classifier(c, load_dataset(dataset, true), calibration_images);
  const EvalReport int8_report = evaluate(*c.model, test, c.preprocess);
  const nn::ModelCounts counts = nn::count_model(*c.model, input_shape(c.spec));
  return {{"weights", weights_path},
          {"model", display_name(c.spec)},
          {"dataset", dataset.name},
          {"images", test.size()},
          {"calibration_images", calibration_images},
          {"float_top1", float_report.top1},
          {"int8_top1", int8_report.top1},
          {"int8_macs", counts.ops.macs_int8}};
}

}  // namespace mite::classify
