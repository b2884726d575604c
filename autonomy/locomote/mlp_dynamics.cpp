#include "autonomy/locomote/mlp_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "sim/strict_json.hpp"

#include "autonomy/nn/optim.hpp"
#include "autonomy/nn/safetensors.hpp"

namespace mite::locomote {
namespace {

std::unique_ptr<nn::Sequential> make_network(std::int64_t inputs, const std::vector<int>& hidden, std::int64_t outputs) {
  auto net = std::make_unique<nn::Sequential>();
  std::int64_t width = inputs;
  for (int units : hidden) {
    net->add(std::make_unique<nn::Linear>(width, units, true));
    net->add(std::make_unique<nn::ActivationLayer>(nn::Activation::relu));
    width = units;
  }
  net->add(std::make_unique<nn::Linear>(width, outputs, true));
  return net;
}

// PyTorch's default Linear initialisation, U(-1/sqrt(in), 1/sqrt(in)) for weights and biases:
// nn's N(0, 0.01) suits the classifier but leaves a small regression MLP's output near zero.
void initialise_uniform(nn::Sequential& net, sim::RandomStream& rng) {
  for (std::size_t i = 0; i < net.size(); ++i) {
    auto* linear = dynamic_cast<nn::Linear*>(&net.child(i));
    if (!linear) continue;
    const double bound = 1.0 / std::sqrt(static_cast<double>(linear->in_features()));
    for (std::int64_t k = 0; k < linear->weight.numel(); ++k) linear->weight[k] = static_cast<float>(rng.uniform(-bound, bound));
    for (std::int64_t k = 0; k < linear->bias.numel(); ++k) linear->bias[k] = static_cast<float>(rng.uniform(-bound, bound));
  }
}

nn::Tensor rows_to_tensor(const Eigen::MatrixXf& rows, const std::vector<Eigen::Index>& order, std::size_t begin,
                          std::size_t end) {
  nn::Tensor t({static_cast<std::int64_t>(end - begin), rows.cols()});
  for (std::size_t r = begin; r < end; ++r)
    for (Eigen::Index j = 0; j < rows.cols(); ++j)
      t[static_cast<std::int64_t>(r - begin) * rows.cols() + j] = rows(order[r], j);
  return t;
}

std::uint64_t u64(std::int64_t v) { return static_cast<std::uint64_t>(v); }

}  // namespace

sim::Problems MlpDynamicsParams::validate() const {
  sim::Problems problems;
  if (hidden_units.empty()) problems.push_back("hidden_units: expected at least one hidden layer, got none");
  for (std::size_t i = 0; i < hidden_units.size(); ++i)
    sim::require_at_least(problems, "hidden_units/" + std::to_string(i), hidden_units[i], 1);
  sim::require_at_least(problems, "ensemble_size", ensemble_size, 1);
  sim::require_at_least(problems, "epochs", epochs, 1);
  sim::require_at_least(problems, "batch_size", batch_size, 1);
  sim::require_positive(problems, "learning_rate", learning_rate);
  sim::require_non_negative(problems, "weight_decay", weight_decay);
  if (probabilistic)
    sim::require_ordered(problems, "min_log_variance", min_log_variance, "max_log_variance", max_log_variance);
  return problems;
}

void MlpDynamicsEnsemble::set_forward_cost(nn::Sequential& member) {
  const nn::ModelCounts per_sample = nn::count_model(member, {1, state_dimension_ + action_dimension_});
  forward_cost_.multiply_accumulates = u64(per_sample.macs);
  forward_cost_.elementwise = u64(per_sample.elementwise_total);
}

namespace {

constexpr const char* kEnsembleFormat = "mite.mlp_dynamics_ensemble/1";

nlohmann::json standardiser_json(const Standardiser& s) {
  nlohmann::json mean = nlohmann::json::array(), scale = nlohmann::json::array();
  for (Eigen::Index i = 0; i < s.mean.size(); ++i) mean.push_back(s.mean(i));
  for (Eigen::Index i = 0; i < s.scale.size(); ++i) scale.push_back(s.scale(i));
  return {{"mean", mean}, {"scale", scale}};
}

Standardiser standardiser_from_json(const nlohmann::json& j, Eigen::Index features) {
  const auto& mean = j.at("mean");
  const auto& scale = j.at("scale");
  if (!mean.is_array() || !scale.is_array() || static_cast<Eigen::Index>(mean.size()) != features ||
      static_cast<Eigen::Index>(scale.size()) != features)
    throw std::invalid_argument("expected " + std::to_string(features) + " means and scales");
  Standardiser s;
  s.mean.resize(features);
  s.scale.resize(features);
  for (Eigen::Index i = 0; i < features; ++i) {
    s.mean(i) = mean.at(static_cast<std::size_t>(i)).get<double>();
    s.scale(i) = scale.at(static_cast<std::size_t>(i)).get<double>();
    if (!std::isfinite(s.mean(i)) || !(s.scale(i) > 0.0)) throw std::invalid_argument("a mean or scale is not finite and positive");
  }
  return s;
}

}  // namespace

void MlpDynamicsEnsemble::save(const std::string& path) const { nn::write_safetensors(path, to_safetensors()); }

MlpDynamicsEnsemble MlpDynamicsEnsemble::load(const std::string& path) {
  return from_safetensors(nn::read_safetensors(path), path);
}

nn::SafetensorsFile MlpDynamicsEnsemble::to_safetensors() const {
  nn::SafetensorsFile file;
  for (std::size_t m = 0; m < members_.size(); ++m) {
    nn::SafetensorsFile member = nn::state_to_safetensors(*members_[m]);
    for (auto& t : member.tensors) {
      t.name = "member." + std::to_string(m) + "." + t.name;
      file.tensors.push_back(std::move(t));
    }
  }
  std::vector<int> hidden;
  for (std::size_t i = 0; i + 1 < members_.front()->size(); i += 2)
    hidden.push_back(static_cast<int>(dynamic_cast<const nn::Linear&>(members_.front()->child(i)).out_features()));
  const nlohmann::json settings = {{"state_dimension", state_dimension_}, {"action_dimension", action_dimension_},
                                   {"ensemble_size", members_.size()},    {"hidden_units", hidden},
                                   {"probabilistic", probabilistic_},    {"min_log_variance", min_log_variance_},
                                   {"max_log_variance", max_log_variance_}, {"inputs", standardiser_json(inputs_)},
                                   {"deltas", standardiser_json(deltas_)}};
  file.metadata = {{"mite.format", kEnsembleFormat}, {"mite.model", settings.dump()}};
  return file;
}

MlpDynamicsEnsemble MlpDynamicsEnsemble::from_safetensors(const nn::SafetensorsFile& file, const std::string& path) {
  const auto format = file.metadata.find("mite.format");
  if (format == file.metadata.end() || format->second != kEnsembleFormat || !file.metadata.count("mite.model"))
    throw std::invalid_argument(path + ": not an MLP dynamics ensemble (metadata mite.format is not " + kEnsembleFormat + ")");
  MlpDynamicsEnsemble model;
  std::vector<int> hidden;
  std::int64_t members = 0;
  try {
    const nlohmann::json j = sim::parse_json_strict<nlohmann::json>(file.metadata.at("mite.model"));
    model.state_dimension_ = j.at("state_dimension").get<Eigen::Index>();
    model.action_dimension_ = j.at("action_dimension").get<Eigen::Index>();
    members = j.at("ensemble_size").get<std::int64_t>();
    hidden = j.at("hidden_units").get<std::vector<int>>();
    model.probabilistic_ = j.at("probabilistic").get<bool>();
    model.min_log_variance_ = j.at("min_log_variance").get<double>();
    model.max_log_variance_ = j.at("max_log_variance").get<double>();
    // Bounded before anything is built from them.
    if (model.state_dimension_ < 1 || model.state_dimension_ > 4096 || model.action_dimension_ < 0 ||
        model.action_dimension_ > 4096 || members < 1 || members > 1024 || hidden.empty() || hidden.size() > 64 ||
        std::any_of(hidden.begin(), hidden.end(), [](int h) { return h < 1 || h > 65536; }))
      throw std::invalid_argument("dimensions, ensemble size or hidden units out of range");
    model.inputs_ = standardiser_from_json(j.at("inputs"), model.state_dimension_ + model.action_dimension_);
    model.deltas_ = standardiser_from_json(j.at("deltas"), model.state_dimension_);
  } catch (const sim::StrictJsonError& e) {  // a key twice, an underflow
    throw std::invalid_argument(path + ": mite.model metadata " + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(path + ": malformed mite.model metadata: " + sim::json_error_summary(e.what()));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": mite.model metadata: " + e.what());
  }
  const std::int64_t head = model.probabilistic_ ? 2 * model.state_dimension_ : model.state_dimension_;
  std::vector<nn::SafetensorsFile> parts(static_cast<std::size_t>(members));
  for (const auto& t : file.tensors) {
    std::size_t m = 0, used = 0;
    const std::string prefix = "member.";
    bool ok = t.name.rfind(prefix, 0) == 0;
    if (ok) {
      try {
        m = std::stoul(t.name.substr(prefix.size()), &used);
      } catch (const std::exception&) {
        ok = false;
      }
    }
    const std::size_t dot = prefix.size() + used;
    if (!ok || m >= parts.size() || dot >= t.name.size() || t.name[dot] != '.')
      throw std::invalid_argument(path + ": tensor \"" + t.name + "\" is not member.K.NAME with K < " + std::to_string(members));
    nn::NamedTensor renamed = t;
    renamed.name = t.name.substr(dot + 1);
    parts[m].tensors.push_back(std::move(renamed));
  }
  for (std::size_t m = 0; m < parts.size(); ++m) {
    auto net = make_network(model.state_dimension_ + model.action_dimension_, hidden, head);
    try {
      nn::load_state(*net, parts[m], path + " (member " + std::to_string(m) + ")");
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(e.what());
    }
    if (m == 0) model.set_forward_cost(*net);
    model.members_.push_back(std::move(net));
  }
  return model;
}

MlpDynamicsEnsemble::MlpDynamicsEnsemble(MlpDynamicsEnsemble&&) noexcept = default;
MlpDynamicsEnsemble& MlpDynamicsEnsemble::operator=(MlpDynamicsEnsemble&&) noexcept = default;
MlpDynamicsEnsemble::~MlpDynamicsEnsemble() = default;

MlpDynamicsEnsemble MlpDynamicsEnsemble::train(const Transitions& data, const MlpDynamicsParams& params,
                                               sim::RandomStream& rng) {
  sim::Problems problems;
  sim::append_nested(problems, "data", data.validate());
  sim::append_nested(problems, "params", params.validate());
  sim::throw_if_any(problems, "MlpDynamicsEnsemble::train");

  MlpDynamicsEnsemble model;
  model.state_dimension_ = data.states.cols();
  model.action_dimension_ = data.actions.cols();
  model.probabilistic_ = params.probabilistic;
  model.min_log_variance_ = params.min_log_variance;
  model.max_log_variance_ = params.max_log_variance;
  const Eigen::MatrixXd raw_inputs = data.state_action_rows();
  const Eigen::MatrixXd raw_deltas = data.next_states - data.states;
  model.inputs_ = fit_standardiser(raw_inputs);
  model.deltas_ = fit_standardiser(raw_deltas);
  const Eigen::MatrixXf inputs = model.inputs_.apply(raw_inputs).cast<float>();
  const Eigen::MatrixXf targets = model.deltas_.apply(raw_deltas).cast<float>();
  const Eigen::Index n = data.size();
  const std::int64_t in = inputs.cols(), out = targets.cols();
  const std::int64_t head = params.probabilistic ? 2 * out : out;  // means, then log variances

  for (int m = 0; m < params.ensemble_size; ++m) {
    auto net = make_network(in, params.hidden_units, head);
    initialise_uniform(*net, rng);
    const nn::ModelCounts per_sample = nn::count_model(*net, {1, in});
    if (m == 0) model.set_forward_cost(*net);
    nn::Adam adam(nn::parameters_of(*net), nn::AdamParams{params.learning_rate, 0.9, 0.999, 1e-8, params.weight_decay});

    std::vector<Eigen::Index> sample(static_cast<std::size_t>(n));
    if (params.bootstrap) {
      for (auto& row : sample) row = static_cast<Eigen::Index>(rng.uniform_index(static_cast<std::uint64_t>(n)));
    } else {
      std::iota(sample.begin(), sample.end(), Eigen::Index{0});
    }
    std::vector<double> losses;
    const auto batch = static_cast<std::size_t>(params.batch_size);
    for (int epoch = 0; epoch < params.epochs; ++epoch) {
      for (std::size_t i = sample.size(); i > 1; --i) std::swap(sample[i - 1], sample[rng.uniform_index(i)]);
      double epoch_sum = 0.0;
      for (std::size_t begin = 0; begin < sample.size(); begin += batch) {
        const std::size_t end = std::min(begin + batch, sample.size());
        const auto rows = static_cast<std::int64_t>(end - begin);
        nn::zero_gradients(*net);
        const nn::Tensor prediction = net->forward(rows_to_tensor(inputs, sample, begin, end), nn::Mode::train);
        const nn::Tensor target = rows_to_tensor(targets, sample, begin, end);
        nn::Tensor grad(prediction.shape());
        double batch_sum = 0.0;
        const double per_value = 1.0 / static_cast<double>(rows * out);
        for (std::int64_t r = 0; r < rows; ++r) {
          for (std::int64_t j = 0; j < out; ++j) {
            const std::int64_t mean_at = r * head + j;
            const double error = static_cast<double>(prediction[mean_at]) - static_cast<double>(target[r * out + j]);
            if (!params.probabilistic) {
              batch_sum += error * error;
              grad[mean_at] = static_cast<float>(2.0 * per_value * error);
              continue;
            }
            const std::int64_t log_variance_at = mean_at + out;
            const double raw = static_cast<double>(prediction[log_variance_at]);
            const double log_variance = std::clamp(raw, params.min_log_variance, params.max_log_variance);
            const double precision = std::exp(-log_variance);
            batch_sum += 0.5 * (error * error * precision + log_variance);
            grad[mean_at] = static_cast<float>(per_value * error * precision);
            const bool inside = raw > params.min_log_variance && raw < params.max_log_variance;
            grad[log_variance_at] = inside ? static_cast<float>(0.5 * per_value * (1.0 - error * error * precision)) : 0.0f;
          }
        }
        net->backward(grad);
        adam.step();
        epoch_sum += batch_sum;
        // Forward once, backward twice as many products (weights and inputs); per parameter Adam
        // does about 4 multiply-adds (moments, update) and 3 element-wise ops (sqrt, divide, add).
        model.training_ops_.multiply_accumulates +=
            u64(3 * rows * per_sample.macs + rows * out + 4 * per_sample.parameters);
        model.training_ops_.elementwise += u64(2 * rows * per_sample.elementwise_total + 3 * per_sample.parameters +
                                               (params.probabilistic ? rows * out : 0));
      }
      losses.push_back(epoch_sum / static_cast<double>(sample.size() * static_cast<std::size_t>(out)));
    }
    model.epoch_losses_.push_back(std::move(losses));
    model.members_.push_back(std::move(net));
  }
  return model;
}

Eigen::MatrixXf MlpDynamicsEnsemble::standardised_inputs(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const {
  if (states.rows() != actions.rows() || states.cols() != state_dimension_ || actions.cols() != action_dimension_)
    throw std::invalid_argument("MlpDynamicsEnsemble: state or action dimension differs from the training data");
  Eigen::MatrixXd raw(states.rows(), states.cols() + actions.cols());
  raw << states, actions;
  return inputs_.apply(raw).cast<float>();
}

std::vector<MlpDynamicsEnsemble::MemberOutput> MlpDynamicsEnsemble::run_members(const Eigen::MatrixXd& states,
                                                                               const Eigen::MatrixXd& actions) const {
  const Eigen::MatrixXf inputs = standardised_inputs(states, actions);
  std::vector<Eigen::Index> order(static_cast<std::size_t>(inputs.rows()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  const nn::Tensor batch = rows_to_tensor(inputs, order, 0, order.size());
  const Eigen::Index s = state_dimension_;
  const Eigen::Index head = probabilistic_ ? 2 * s : s;
  std::vector<MemberOutput> out;
  for (const auto& member : members_) {
    const nn::Tensor y = member->forward(batch, nn::Mode::inference);
    Eigen::MatrixXd delta(states.rows(), s);
    for (Eigen::Index i = 0; i < delta.rows(); ++i)
      for (Eigen::Index j = 0; j < s; ++j) delta(i, j) = static_cast<double>(y[i * head + j]);
    MemberOutput o{states + deltas_.restore(delta), Eigen::MatrixXd()};
    if (probabilistic_) {
      o.variance.resize(states.rows(), s);
      for (Eigen::Index i = 0; i < delta.rows(); ++i) {
        for (Eigen::Index j = 0; j < s; ++j) {
          const double log_variance =
              std::clamp(static_cast<double>(y[i * head + s + j]), min_log_variance_, max_log_variance_);
          o.variance(i, j) = std::exp(log_variance) * deltas_.scale(j) * deltas_.scale(j);
        }
      }
    }
    out.push_back(std::move(o));
  }
  return out;
}

std::vector<Eigen::MatrixXd> MlpDynamicsEnsemble::member_predictions(const Eigen::MatrixXd& states,
                                                                     const Eigen::MatrixXd& actions) const {
  std::vector<Eigen::MatrixXd> out;
  for (MemberOutput& o : run_members(states, actions)) out.push_back(std::move(o.next_states));
  return out;
}

Eigen::MatrixXd MlpDynamicsEnsemble::predict_batch(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const {
  const std::vector<Eigen::MatrixXd> members = member_predictions(states, actions);
  Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(states.rows(), state_dimension_);
  for (const Eigen::MatrixXd& p : members) mean += p;
  return mean / static_cast<double>(members.size());
}

Eigen::VectorXd MlpDynamicsEnsemble::predict(const Eigen::VectorXd& state, const Eigen::VectorXd& action) const {
  return predict_batch(state.transpose(), action.transpose()).row(0).transpose();
}

Eigen::MatrixXd MlpDynamicsEnsemble::variance_over_members(const std::vector<MemberOutput>& members,
                                                           bool with_head_variance) const {
  const Eigen::Index rows = members.front().next_states.rows();
  Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(rows, state_dimension_);
  for (const MemberOutput& o : members) mean += o.next_states;
  mean /= static_cast<double>(members.size());
  Eigen::MatrixXd variance = Eigen::MatrixXd::Zero(rows, state_dimension_);
  for (const MemberOutput& o : members) {
    variance += (o.next_states - mean).cwiseAbs2();
    if (with_head_variance && probabilistic_) variance += o.variance;
  }
  return variance / static_cast<double>(members.size());
}

Eigen::MatrixXd MlpDynamicsEnsemble::ensemble_spread(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const {
  return variance_over_members(run_members(states, actions), false).cwiseSqrt();
}

Eigen::MatrixXd MlpDynamicsEnsemble::predictive_variance(const Eigen::MatrixXd& states,
                                                         const Eigen::MatrixXd& actions) const {
  return variance_over_members(run_members(states, actions), true);
}

OpCounts MlpDynamicsEnsemble::cost_per_prediction() const {
  const auto m = static_cast<std::uint64_t>(members_.size());
  const auto in = static_cast<std::uint64_t>(state_dimension_ + action_dimension_);
  const auto s = static_cast<std::uint64_t>(state_dimension_);
  OpCounts per;
  // Standardise the input, run every member, restore and average the deltas.
  per.multiply_accumulates = in + m * (forward_cost_.multiply_accumulates + s) + s;
  per.elementwise = in + m * forward_cost_.elementwise + s;
  return per;
}

}  // namespace mite::locomote
