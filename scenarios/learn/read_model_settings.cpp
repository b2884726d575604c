#include "scenarios/learn/read_model_settings.hpp"

#include "scenarios/config/read_robots.hpp"

namespace mite::scenarios {

const char* model_kind_name(ModelKind kind) { return kind == ModelKind::mlp ? "mlp" : "gp"; }

ModelSettings read_model_settings(ObjectReader o, ModelKind fallback_kind, Problems& problems) {
  ModelSettings s;
  s.kind = o.choice("kind", model_kind_name(fallback_kind), {"gp", "mlp"}) == "mlp" ? ModelKind::mlp : ModelKind::gp;
  ObjectReader gp = o.object("gp");
  s.gp.kernel = gp.choice("kernel", "matern52", {"matern52", "rbf"}) == "rbf" ? locomote::KernelKind::rbf
                                                                              : locomote::KernelKind::matern52;
  s.gp.random_starts = static_cast<int>(gp.integer("random_starts", s.gp.random_starts, 0, 100));
  s.gp.search.max_evaluations = static_cast<int>(gp.integer("max_evaluations", s.gp.search.max_evaluations, 1, 100000));
  const std::size_t gp_before = problems.messages.size();
  gp.finish();
  add_field_problems(problems, gp.path(), gp_before, s.gp.validate());

  ObjectReader mlp = o.object("mlp");
  const int layers = static_cast<int>(mlp.integer("hidden_layers", 2, 1, 8));
  const int units = static_cast<int>(mlp.integer("hidden_units", 64, 1, 1024));
  s.mlp.hidden_units.assign(static_cast<std::size_t>(layers), units);
  s.mlp.ensemble_size = static_cast<int>(mlp.integer("ensemble_size", s.mlp.ensemble_size, 1, 100));
  s.mlp.epochs = static_cast<int>(mlp.integer("epochs", s.mlp.epochs, 1, 100000));
  s.mlp.batch_size = static_cast<int>(mlp.integer("batch_size", s.mlp.batch_size, 1, 100000));
  s.mlp.learning_rate = mlp.number("learning_rate", s.mlp.learning_rate, Range::left_open(0.0, 10.0));
  s.mlp.weight_decay = mlp.number("weight_decay", s.mlp.weight_decay, Range::closed(0.0, 10.0));
  s.mlp.bootstrap = mlp.boolean("bootstrap", s.mlp.bootstrap);
  s.mlp.probabilistic = mlp.boolean("probabilistic", s.mlp.probabilistic);
  const std::size_t mlp_before = problems.messages.size();
  mlp.finish();
  add_field_problems(problems, mlp.path(), mlp_before, s.mlp.validate());
  o.finish();
  return s;
}

locomote::ModelTrainer model_trainer(const ModelSettings& settings) {
  return settings.kind == ModelKind::gp ? locomote::gp_model_trainer(settings.gp)
                                        : locomote::mlp_model_trainer(settings.mlp);
}

}  // namespace mite::scenarios
