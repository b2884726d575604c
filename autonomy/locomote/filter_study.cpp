#include "autonomy/locomote/filter_study.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace mite::locomote {

sim::Problems FilterStudyParams::validate() const {
  sim::Problems problems;
  if (subset_sizes.empty()) problems.push_back("subset_sizes: expected at least one size, got none");
  for (std::size_t i = 0; i < subset_sizes.size(); ++i)
    sim::require_at_least(problems, "subset_sizes/" + std::to_string(i), subset_sizes[i], 1);
  sim::require_at_least(problems, "models_per_size", models_per_size, 1);
  sim::require_at_least(problems, "kmeans_iterations", kmeans_iterations, 1);
  return problems;
}

sim::Problems FilterStudyParams::validate_for(Eigen::Index row_count) const {
  sim::Problems problems = validate();
  for (std::size_t i = 0; i < subset_sizes.size(); ++i)
    sim::require_at_most_available(problems, "subset_sizes/" + std::to_string(i), subset_sizes[i], row_count, "transitions");
  return problems;
}

double one_step_error(const DynamicsModel& model, const Transitions& validation) {
  const Eigen::MatrixXd predicted = model.predict_batch(validation.states, validation.actions);
  const Eigen::MatrixXd error = predicted - validation.next_states;
  double sum = 0.0;
  for (Eigen::Index j = 0; j < error.cols(); ++j)
    for (Eigen::Index i = 0; i < error.rows(); ++i) sum += error(i, j) * error(i, j);
  return sum / static_cast<double>(error.size());
}

std::vector<FilterStudyPoint> run_filter_study(const Transitions& data, const Transitions& validation,
                                               const FilterStudyParams& params, const ModelTrainer& trainer,
                                               sim::RandomStream& rng) {
  sim::Problems problems;
  sim::append_nested(problems, "data", data.validate());
  sim::append_nested(problems, "validation", validation.validate());
  sim::append_nested(problems, "params", params.validate_for(data.size()));
  sim::throw_if_any(problems, "run_filter_study");
  if (validation.states.cols() != data.states.cols() || validation.actions.cols() != data.actions.cols())
    throw std::invalid_argument("run_filter_study: validation widths differ from the data");

  auto train_and_score = [&](FilterStudyPoint& point, const Transitions& subset) {
    const auto model = trainer(subset, rng, point.training_ops);
    point.validation_errors.push_back(one_step_error(*model, validation));
  };
  auto summarise = [](FilterStudyPoint& point) {
    const auto m = static_cast<double>(point.validation_errors.size());
    double sum = 0.0;
    for (double e : point.validation_errors) sum += e;
    point.mean_error = sum / m;
    double squares = 0.0;
    for (double e : point.validation_errors) squares += (e - point.mean_error) * (e - point.mean_error);
    point.error_spread = std::sqrt(squares / m);
  };

  std::vector<FilterStudyPoint> points;
  if (params.include_full_data) {
    FilterStudyPoint full{static_cast<int>(data.size()), SubsetKind::full, {}, 0.0, 0.0, {}, {}};
    for (int m = 0; m < params.models_per_size; ++m) train_and_score(full, data);
    summarise(full);
    points.push_back(std::move(full));
  }
  const Eigen::MatrixXd rows = data.state_action_rows();
  for (int size : params.subset_sizes) {
    FilterStudyPoint filtered{size, SubsetKind::filtered, {}, 0.0, 0.0, {}, {}};
    const DataFilterResult kept =
        representative_subset(rows, DataFilterParams{size, params.kmeans_iterations, params.standardise}, rng);
    filtered.filter_ops = kept.ops;
    const Transitions representative = data.subset(kept.kept_rows);
    for (int m = 0; m < params.models_per_size; ++m) train_and_score(filtered, representative);
    summarise(filtered);
    points.push_back(std::move(filtered));

    FilterStudyPoint random{size, SubsetKind::random, {}, 0.0, 0.0, {}, {}};
    for (int m = 0; m < params.models_per_size; ++m)
      train_and_score(random, data.subset(random_subset(data.size(), size, rng)));
    summarise(random);
    points.push_back(std::move(random));
  }
  return points;
}

}  // namespace mite::locomote
