#include "autonomy/navigate/slipd_training.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "sim/random.hpp"

namespace mite::navigate {

std::size_t PatchPairs::count() const {
  const auto area = static_cast<std::size_t>(patch_size) * static_cast<std::size_t>(patch_size);
  return area == 0 ? 0 : first.size() / area;
}

PatchPairs extract_patch_pairs(const cv::Mat& image1, const cv::Mat& image2,
                               const std::vector<cv::Point2f>& points1,
                               const std::vector<cv::Point2f>& points2, int patch_size) {
  if (image1.type() != CV_8UC1 || image2.type() != CV_8UC1) {
    throw std::invalid_argument("extract_patch_pairs: expected 8-bit single-channel images");
  }
  if (points1.size() != points2.size()) throw std::invalid_argument("extract_patch_pairs: point lists differ in length");
  if (patch_size < 3 || patch_size % 2 == 0) throw std::invalid_argument("extract_patch_pairs: patch_size must be odd and >= 3");
  PatchPairs pairs;
  pairs.patch_size = patch_size;
  const int r = patch_size / 2;
  auto inside = [r](const cv::Mat& image, int x, int y) {
    return x - r >= 0 && y - r >= 0 && x + r < image.cols && y + r < image.rows;
  };
  auto append = [&](const cv::Mat& image, int cx, int cy, std::vector<float>& out) {
    for (int y = cy - r; y <= cy + r; ++y) {
      const unsigned char* row = image.ptr<unsigned char>(y);
      for (int x = cx - r; x <= cx + r; ++x) out.push_back(static_cast<float>(slipd_input(row[x])));
    }
  };
  for (std::size_t i = 0; i < points1.size(); ++i) {
    const int x1 = static_cast<int>(std::lround(points1[i].x));
    const int y1 = static_cast<int>(std::lround(points1[i].y));
    const int x2 = static_cast<int>(std::lround(points2[i].x));
    const int y2 = static_cast<int>(std::lround(points2[i].y));
    if (!inside(image1, x1, y1) || !inside(image2, x2, y2)) continue;
    append(image1, x1, y1, pairs.first);
    append(image2, x2, y2, pairs.second);
  }
  return pairs;
}

sim::Problems SlipdTrainParams::validate() const {
  sim::Problems problems;
  if (patch_size < 3 || patch_size > 31 || patch_size % 2 == 0) {
    problems.push_back("patch_size: expected an odd integer in [3, 31], got " + std::to_string(patch_size));
  }
  if (!(leak >= 0.0 && leak < 1.0)) problems.push_back("leak: expected a number in [0, 1), got " + sim::format_number(leak));
  sim::require_non_negative(problems, "l1_weight", l1_weight);
  sim::require_non_negative(problems, "kl_weight", kl_weight);
  sim::require_positive(problems, "learning_rate", learning_rate);
  sim::require_at_least(problems, "epochs", epochs, 0);
  sim::require_at_least(problems, "finetune_epochs", finetune_epochs, 0);
  sim::require_at_least(problems, "batch_size", batch_size, 2);
  if (nonzeros < 1 || (patch_size > 0 && nonzeros > patch_size * patch_size)) {
    problems.push_back("nonzeros: expected an integer in [1, patch_size^2], got " + std::to_string(nonzeros));
  }
  return problems;
}

namespace {

double leaky_slope(double z, double leak) { return z > 0.0 ? 1.0 : leak; }

void normalise(std::vector<double>& w) {
  double norm2 = 0.0;
  for (double v : w) norm2 += v * v;
  if (norm2 <= 0.0) return;
  const double inv = 1.0 / std::sqrt(norm2);
  for (double& v : w) v *= inv;
}

double kl_to_standard_normal(double mean, double variance) {
  return 0.5 * (variance + mean * mean - 1.0 - std::log(variance));
}

constexpr double kMinVariance = 1e-12;

// One SGD step on the pairs indexed by batch; `support` (when non-empty) freezes the zero taps.
void sgd_step(std::vector<double>& w, const PatchPairs& pairs, const std::vector<std::size_t>& order,
              std::size_t begin, std::size_t end, const SlipdTrainParams& params,
              const std::vector<bool>& support, std::uint64_t& macs) {
  const std::size_t area = w.size();
  const std::size_t b = end - begin;
  const std::size_t m = 2 * b;
  std::vector<double> s1(b), s2(b);
  SlipdMask mask{params.patch_size, params.leak, w};
  for (std::size_t k = 0; k < b; ++k) {
    const std::size_t i = order[begin + k];
    s1[k] = slipd_score(mask, pairs.first.data() + i * area);
    s2[k] = slipd_score(mask, pairs.second.data() + i * area);
  }
  double mean = 0.0;
  for (std::size_t k = 0; k < b; ++k) mean += s1[k] + s2[k];
  mean /= static_cast<double>(m);
  double variance = 0.0;
  for (std::size_t k = 0; k < b; ++k) variance += (s1[k] - mean) * (s1[k] - mean) + (s2[k] - mean) * (s2[k] - mean);
  variance = std::max(variance / static_cast<double>(m), kMinVariance);

  // dLoss/ds for every score: squared-difference term plus the KL term.
  const double kl_var = params.kl_weight * 0.5 * (1.0 - 1.0 / variance) * 2.0 / static_cast<double>(m);
  const double kl_mean = params.kl_weight * 0.5 * 2.0 * mean / static_cast<double>(m);
  std::vector<double> grad(area, 0.0);
  for (std::size_t k = 0; k < b; ++k) {
    const std::size_t i = order[begin + k];
    const float* x1 = pairs.first.data() + i * area;
    const float* x2 = pairs.second.data() + i * area;
    const double diff = s1[k] - s2[k];
    const double g1 = 2.0 * diff / static_cast<double>(b) + kl_var * (s1[k] - mean) + kl_mean;
    const double g2 = -2.0 * diff / static_cast<double>(b) + kl_var * (s2[k] - mean) + kl_mean;
    for (std::size_t j = 0; j < area; ++j) {
      if (!support.empty() && !support[j]) continue;
      grad[j] += g1 * leaky_slope(w[j] * x1[j], params.leak) * x1[j] +
                 g2 * leaky_slope(w[j] * x2[j], params.leak) * x2[j];
    }
  }
  macs += 4 * b * area;

  const double shrink = params.learning_rate * params.l1_weight;
  for (std::size_t j = 0; j < area; ++j) {
    if (!support.empty() && !support[j]) continue;
    double v = w[j] - params.learning_rate * grad[j];
    if (support.empty()) {
      const double magnitude = std::max(std::fabs(v) - shrink, 0.0);
      v = v < 0.0 ? -magnitude : magnitude;
    }
    w[j] = v;
  }
  normalise(w);
}

SlipdObjective objective_of(const std::vector<double>& w, const PatchPairs& pairs, const SlipdTrainParams& params);

void run_epochs(std::vector<double>& w, const PatchPairs& pairs, const SlipdTrainParams& params, int epochs,
                const std::vector<bool>& support, sim::RandomStream& rng, std::uint64_t& macs,
                std::vector<SlipdObjective>& history) {
  std::vector<std::size_t> order(pairs.count());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto batch = static_cast<std::size_t>(params.batch_size);
  for (int epoch = 0; epoch < epochs; ++epoch) {
    for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.uniform_index(i)]);
    for (std::size_t begin = 0; begin + 2 <= order.size(); begin += batch) {
      sgd_step(w, pairs, order, begin, std::min(begin + batch, order.size()), params, support, macs);
    }
    history.push_back(objective_of(w, pairs, params));
  }
}

}  // namespace

namespace {
SlipdObjective objective_of(const std::vector<double>& w, const PatchPairs& pairs, const SlipdTrainParams& params) {
  return slipd_objective(SlipdMask{params.patch_size, params.leak, w}, pairs, params);
}
}  // namespace

SlipdObjective slipd_objective(const SlipdMask& mask, const PatchPairs& pairs, const SlipdTrainParams& params) {
  SlipdObjective objective;
  const std::size_t count = pairs.count();
  if (count == 0) throw std::invalid_argument("slipd_objective: no patch pairs");
  const std::size_t area = mask.weights.size();
  double sum = 0.0, sum_sq = 0.0, diff_sq = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    const double a = slipd_score(mask, pairs.first.data() + i * area);
    const double b = slipd_score(mask, pairs.second.data() + i * area);
    sum += a + b;
    sum_sq += a * a + b * b;
    diff_sq += (a - b) * (a - b);
  }
  const double m = 2.0 * static_cast<double>(count);
  const double mean = sum / m;
  const double variance = std::max(sum_sq / m - mean * mean, kMinVariance);
  for (double w : mask.weights) objective.l1 += std::fabs(w);
  objective.score_difference = diff_sq / static_cast<double>(count);
  objective.kl = kl_to_standard_normal(mean, variance);
  objective.total = params.l1_weight * objective.l1 + objective.score_difference + params.kl_weight * objective.kl;
  return objective;
}

SlipdTrainResult train_slipd(const PatchPairs& pairs, const SlipdTrainParams& params) {
  auto problems = params.validate();
  if (!problems.empty()) throw std::invalid_argument("train_slipd: " + problems.front());
  if (pairs.patch_size != params.patch_size) throw std::invalid_argument("train_slipd: patch pairs have a different patch_size");
  if (pairs.count() < 2) throw std::invalid_argument("train_slipd: need at least 2 patch pairs");

  const std::size_t area = static_cast<std::size_t>(params.patch_size) * static_cast<std::size_t>(params.patch_size);
  sim::RandomStream rng(params.seed, "navigate/slipd/train");
  std::vector<double> w(area);
  for (double& v : w) v = rng.normal();
  normalise(w);

  SlipdTrainResult result;
  result.mask = SlipdMask{params.patch_size, params.leak, w};
  result.initial = slipd_objective(result.mask, pairs, params);

  run_epochs(w, pairs, params, params.epochs, {}, rng, result.training_macs, result.history);
  result.mask.weights = w;
  result.dense = slipd_objective(result.mask, pairs, params);

  // Prune to the largest-magnitude taps (ties to the lower index, so the result is unique).
  std::vector<std::size_t> rank(area);
  std::iota(rank.begin(), rank.end(), std::size_t{0});
  std::stable_sort(rank.begin(), rank.end(), [&](std::size_t a, std::size_t b) { return std::fabs(w[a]) > std::fabs(w[b]); });
  std::vector<bool> support(area, false);
  for (int k = 0; k < params.nonzeros; ++k) support[rank[static_cast<std::size_t>(k)]] = true;
  for (std::size_t j = 0; j < area; ++j) {
    if (!support[j]) w[j] = 0.0;
  }
  // A pruned tap that happens to be exactly 0 would be frozen; give it a tiny value to train.
  for (std::size_t j = 0; j < area; ++j) {
    if (support[j] && w[j] == 0.0) w[j] = 1e-6;
  }
  normalise(w);
  run_epochs(w, pairs, params, params.finetune_epochs, support, rng, result.training_macs, result.history);
  for (std::size_t j = 0; j < area; ++j) {
    if (support[j] && w[j] == 0.0) w[j] = 1e-12;  // keep ||w||_0 exactly `nonzeros`
  }
  result.mask.weights = w;
  result.final = slipd_objective(result.mask, pairs, params);
  return result;
}

SlipdMask random_sparse_mask(int patch_size, int nonzeros, double leak, std::uint64_t seed) {
  if (patch_size < 3 || patch_size % 2 == 0 || nonzeros < 1 || nonzeros > patch_size * patch_size) {
    throw std::invalid_argument("random_sparse_mask: bad patch_size or nonzeros");
  }
  const std::size_t area = static_cast<std::size_t>(patch_size) * static_cast<std::size_t>(patch_size);
  sim::RandomStream rng(seed, "navigate/slipd/random_mask");
  std::vector<std::size_t> positions(area);
  std::iota(positions.begin(), positions.end(), std::size_t{0});
  for (std::size_t i = area; i > 1; --i) std::swap(positions[i - 1], positions[rng.uniform_index(i)]);
  SlipdMask mask{patch_size, leak, std::vector<double>(area, 0.0)};
  for (int k = 0; k < nonzeros; ++k) {
    double v = rng.normal();
    if (v == 0.0) v = 1.0;
    mask.weights[positions[static_cast<std::size_t>(k)]] = v;
  }
  normalise(mask.weights);
  return mask;
}

}  // namespace mite::navigate
