#pragma once
// Training a Leaky-SLIPD mask (paper, "Unsupervised Keypoint Learning" and appendix): pairs of
// patches that see the same 3-D point in two frames should get the same score. SGD minimises
//     lambda * ||w||_1 + mean_i (f(w * x1_i) - f(w * x2_i))^2 + beta * KL(N(mu, s^2) || N(0, 1)),
// where mu and s^2 are the mean and variance of the batch's scores (the KL penalty keeps the
// scores spread like a standard normal, ruling out the trivial w = 0 / constant-score
// solutions), w is projected back to unit L2 norm after every step, and the L1 term is applied
// as a proximal soft-threshold. Afterwards w is pruned to its `nonzeros` largest-magnitude taps
// and fine-tuned on that fixed support.
#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "autonomy/navigate/slipd.hpp"
#include "sim/problems.hpp"

namespace mite::navigate {

// Corresponding patches, normalised with slipd_input, row-major, patch after patch.
struct PatchPairs {
  int patch_size = 7;
  std::vector<float> first;
  std::vector<float> second;

  std::size_t count() const;
};

// Patches around points1[i] in image1 and points2[i] in image2 (rounded to the nearest pixel);
// pairs whose patch leaves either image are skipped.
PatchPairs extract_patch_pairs(const cv::Mat& image1, const cv::Mat& image2,
                               const std::vector<cv::Point2f>& points1,
                               const std::vector<cv::Point2f>& points2, int patch_size);

struct SlipdTrainParams {
  int patch_size = 7;
  double leak = 0.01;
  double l1_weight = 1e-3;   // lambda
  double kl_weight = 0.1;    // beta
  double learning_rate = 0.05;
  int epochs = 40;
  int finetune_epochs = 20;  // after pruning, on the fixed support
  int batch_size = 64;
  int nonzeros = 8;          // ||w||_0 after pruning (paper: 8)
  std::uint64_t seed = 1;    // initial weights and batch order

  // Problems with the values, each naming the field; empty when valid.
  sim::Problems validate() const;
};

struct SlipdObjective {
  double l1 = 0.0;              // ||w||_1
  double score_difference = 0.0;  // mean squared score difference
  double kl = 0.0;              // KL of the fitted score normal to N(0, 1)
  double total = 0.0;           // l1_weight * l1 + score_difference + kl_weight * kl
};

// The objective over all pairs.
SlipdObjective slipd_objective(const SlipdMask& mask, const PatchPairs& pairs, const SlipdTrainParams& params);

struct SlipdTrainResult {
  SlipdMask mask;
  SlipdObjective initial;  // at the random unit-norm initial mask
  SlipdObjective dense;    // after the dense SGD phase, before pruning
  SlipdObjective final;    // after pruning and fine-tuning
  // The objective over all pairs after every epoch: `epochs` dense ones, then
  // `finetune_epochs` on the pruned support.
  std::vector<SlipdObjective> history;
  std::uint64_t training_macs = 0;  // forward + backward multiply-accumulates of all SGD steps
};

SlipdTrainResult train_slipd(const PatchPairs& pairs, const SlipdTrainParams& params);

// A unit-norm mask with `nonzeros` taps at random positions and random normal weights; the
// baseline a trained mask has to beat.
SlipdMask random_sparse_mask(int patch_size, int nonzeros, double leak, std::uint64_t seed);

}  // namespace mite::navigate
