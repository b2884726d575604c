#pragma once
// The paper's data-filtering experiment on plain data: for each dataset size, M models trained on
// the k-means representative subset and M on random subsets of the same size, all scored on the
// same validation transitions (one-step prediction error). The scenario layer supplies the
// simulated quadrotor data and writes the table and plot.
#include <Eigen/Dense>
#include <vector>

#include "autonomy/locomote/data_filter.hpp"
#include "autonomy/locomote/gp_dynamics.hpp"
#include "autonomy/locomote/model_trainer.hpp"
#include "autonomy/locomote/op_counts.hpp"
#include "sim/problems.hpp"
#include "sim/random.hpp"

namespace mite::locomote {

struct FilterStudyParams {
  std::vector<int> subset_sizes = {2000, 1000, 500, 250};
  int models_per_size = 25;      // M
  bool include_full_data = true;  // also M models on all the data, the unfiltered reference
  int kmeans_iterations = 100;
  bool standardise = true;

  sim::Problems validate() const;
  // validate() plus: every size no larger than the data.
  sim::Problems validate_for(Eigen::Index row_count) const;
};

enum class SubsetKind { full, filtered, random };

struct FilterStudyPoint {
  int size = 0;
  SubsetKind kind = SubsetKind::full;
  std::vector<double> validation_errors;  // one per model: mean squared one-step error per state value
  double mean_error = 0.0;
  double error_spread = 0.0;              // standard deviation over the models
  OpCounts filter_ops;                    // k-means (filtered points only)
  OpCounts training_ops;
};

// The filtered subset of each size is computed once (k-means is the filter, the models vary by
// initialisation); each random-subset model gets its own subset, so the spread includes the
// luck of the draw. Order: full (if requested), then per size filtered and random.
std::vector<FilterStudyPoint> run_filter_study(const Transitions& data, const Transitions& validation,
                                               const FilterStudyParams& params, const ModelTrainer& trainer,
                                               sim::RandomStream& rng);

// Mean squared one-step prediction error per state value.
double one_step_error(const DynamicsModel& model, const Transitions& validation);

}  // namespace mite::locomote
