#include "autonomy/classify/trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <stdexcept>

#include "autonomy/nn/loss.hpp"
#include "autonomy/nn/memory.hpp"
#include "sim/numeric_divergence.hpp"

namespace mite::classify {
namespace {

std::unique_ptr<nn::Optimizer> make_optimizer(nn::Layer& model, const TrainConfig& config) {
  if (config.optimizer == OptimizerKind::adam) return std::make_unique<nn::Adam>(nn::parameters_of(model), config.adam);
  return std::make_unique<nn::Sgd>(nn::parameters_of(model), config.sgd);
}

double learning_rate_at(const TrainConfig& config, double base, double epoch) {
  switch (config.schedule) {
    case ScheduleKind::constant: return base;
    case ScheduleKind::step: return nn::StepSchedule{base, config.step_epochs, config.step_gamma}.at(epoch);
    case ScheduleKind::cosine: return nn::CosineSchedule{base, static_cast<double>(config.epochs)}.at(epoch);
  }
  return base;
}

}  // namespace

StepResult train_step(nn::Layer& model, nn::Optimizer& optimizer, const nn::Tensor& batch,
                      std::span<const std::int64_t> labels) {
  nn::zero_gradients(model);
  const nn::Tensor logits = model.forward(batch, nn::Mode::train);
  const nn::CrossEntropyResult loss = nn::softmax_cross_entropy(logits, labels);
  model.backward(loss.grad);
  optimizer.step();
  return {loss.loss, loss.correct};
}

void augment(nn::Tensor& batch, const Augmentation& a, float background, float pixel_scale, sim::RandomStream& random) {
  if (batch.rank() != 4) throw std::invalid_argument("augment expects an NCHW batch");
  const std::int64_t n = batch.dim(0), c = batch.dim(1), h = batch.dim(2), w = batch.dim(3);
  std::vector<float> image(static_cast<std::size_t>(c * h * w));
  for (std::int64_t b = 0; b < n; ++b) {
    float* x = batch.data() + b * c * h * w;
    // Draw every random choice for the image up front, in a fixed order.
    const std::int64_t dy = a.crop_padding ? random.uniform_int(-a.crop_padding, a.crop_padding) : 0;
    const std::int64_t dx = a.crop_padding ? random.uniform_int(-a.crop_padding, a.crop_padding) : 0;
    const bool flip = a.horizontal_flip && random.bernoulli(0.5);
    if (dy || dx || flip) {
      std::copy(x, x + c * h * w, image.begin());
      for (std::int64_t ch = 0; ch < c; ++ch)
        for (std::int64_t y = 0; y < h; ++y)
          for (std::int64_t xx = 0; xx < w; ++xx) {
            const std::int64_t sy = y + dy, sx0 = flip ? w - 1 - xx : xx, sx = sx0 + dx;
            x[(ch * h + y) * w + xx] = (sy >= 0 && sy < h && sx >= 0 && sx < w)
                                           ? image[static_cast<std::size_t>((ch * h + sy) * w + sx)]
                                           : background;
          }
    }
    if (a.noise_sigma > 0.0) {
      const float sigma = static_cast<float>(a.noise_sigma) * pixel_scale;
      for (std::int64_t i = 0; i < c * h * w; ++i) x[i] += sigma * static_cast<float>(random.normal());
    }
  }
}

EvalReport evaluate(nn::Layer& model, const ImageDataset& data, const Preprocess& preprocess, std::int64_t batch_size) {
  if (batch_size <= 0) throw std::invalid_argument("evaluate: batch size must be positive");
  EvalReport report;
  report.images = data.size();
  std::vector<std::int64_t> correct(static_cast<std::size_t>(data.classes)), seen(static_cast<std::size_t>(data.classes));
  std::vector<std::int64_t> indices;
  for (std::int64_t start = 0; start < data.size(); start += batch_size) {
    indices.resize(static_cast<std::size_t>(std::min(batch_size, data.size() - start)));
    std::iota(indices.begin(), indices.end(), start);
    const nn::Tensor logits = model.forward(make_batch(data, indices, preprocess), nn::Mode::inference);
    // A NaN (weights, or a preprocess that divides by zero) would make argmax pick class 0 and
    // the accuracy look merely poor: stop instead, as a run does (exit 3).
    for (std::size_t i = 0; i < logits.values().size(); ++i) {
      if (!std::isfinite(logits.values()[i])) {
        const std::size_t classes = logits.values().size() / indices.size();
        throw sim::NumericDivergence("network output is not finite: image " + std::to_string(start + static_cast<std::int64_t>(i / classes)) +
                                     ", logit " + std::to_string(i % classes) + " of " + std::to_string(classes) + " is " +
                                     (std::isnan(logits.values()[i]) ? "nan" : "inf"));
      }
    }
    const std::vector<std::int64_t> predicted = nn::argmax_rows(logits);
    for (std::size_t i = 0; i < indices.size(); ++i) {
      const std::size_t label = data.labels[static_cast<std::size_t>(indices[i])];
      ++seen[label];
      correct[label] += predicted[i] == static_cast<std::int64_t>(label);
    }
  }
  std::int64_t total = 0;
  for (std::size_t k = 0; k < seen.size(); ++k) {
    total += correct[k];
    report.per_class.push_back(seen[k] ? static_cast<double>(correct[k]) / static_cast<double>(seen[k]) : 0.0);
  }
  report.top1 = data.size() ? static_cast<double>(total) / static_cast<double>(data.size()) : 0.0;
  return report;
}

std::vector<EpochReport> train_classifier(nn::Layer& model, const ImageDataset& train, const ImageDataset* test,
                                          const TrainConfig& config, const TrainProgress& progress) {
  nn::retain_freed_memory();
  if (config.epochs <= 0 || config.batch_size < 2) {
    throw std::invalid_argument("training needs at least one epoch and a batch of at least 2");
  }
  const std::int64_t images = config.train_limit > 0 ? std::min(config.train_limit, train.size()) : train.size();
  if (images < 2) throw std::invalid_argument("training needs at least 2 images");
  auto optimizer = make_optimizer(model, config);
  const double base_rate = optimizer->learning_rate();
  sim::RandomStream order_random(config.seed, "classify/train/order");
  sim::RandomStream augment_random(config.seed, "classify/train/augment");
  const Preprocess& pre = config.preprocess;
  const float background = (0.0f - pre.mean) / pre.std, pixel_scale = 1.0f / (255.0f * pre.std);

  std::vector<std::int64_t> order(static_cast<std::size_t>(images));
  std::iota(order.begin(), order.end(), 0);
  // A last batch of one would break batch statistics; it is dropped.
  const std::int64_t batches = (images + config.batch_size - 1) / config.batch_size -
                               (images % config.batch_size == 1 ? 1 : 0);
  std::vector<EpochReport> reports;
  for (std::int64_t epoch = 0; epoch < config.epochs; ++epoch) {
    // Fisher-Yates with our own stream, so the order is the same on every platform.
    for (std::int64_t i = images - 1; i > 0; --i) {
      std::swap(order[static_cast<std::size_t>(i)], order[order_random.uniform_index(static_cast<std::uint64_t>(i + 1))]);
    }
    EpochReport report;
    report.epoch = epoch + 1;
    double loss_sum = 0.0;
    std::int64_t correct = 0, seen = 0;
    const auto start = std::chrono::steady_clock::now();
    for (std::int64_t b = 0; b < batches; ++b) {
      const std::int64_t first = b * config.batch_size, count = std::min(config.batch_size, images - first);
      const std::span<const std::int64_t> indices(order.data() + first, static_cast<std::size_t>(count));
      const double rate = learning_rate_at(config, base_rate, static_cast<double>(epoch) +
          (config.schedule == ScheduleKind::cosine ? static_cast<double>(b) / static_cast<double>(batches) : 0.0));
      optimizer->set_learning_rate(rate);
      if (b == 0) report.learning_rate = rate;
      nn::Tensor batch = make_batch(train, indices, pre);
      augment(batch, config.augmentation, background, pixel_scale, augment_random);
      const std::vector<std::int64_t> labels = batch_labels(train, indices);
      const StepResult step = train_step(model, *optimizer, batch, labels);
      loss_sum += step.loss * static_cast<double>(count);
      correct += step.correct;
      seen += count;
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      report.loss = loss_sum / static_cast<double>(seen);
      report.accuracy = static_cast<double>(correct) / static_cast<double>(seen);
      report.images_per_second = seconds > 0 ? static_cast<double>(seen) / seconds : 0.0;
      if (progress) progress(report, b + 1, batches);
    }
    if (test) report.test_accuracy = evaluate(model, *test, pre).top1;
    reports.push_back(report);
  }
  return reports;
}

}  // namespace mite::classify
