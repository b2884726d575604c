#include "autonomy/locomote/model_trainer.hpp"

namespace mite::locomote {

ModelTrainer gp_model_trainer(const GpFitParams& params) {
  sim::throw_if_any(params.validate(), "gp_model_trainer");
  return [params](const Transitions& data, sim::RandomStream& rng, OpCounts& ops) -> std::unique_ptr<DynamicsModel> {
    auto model = std::make_unique<GpDynamicsModel>(GpDynamicsModel::fit(data, params, rng));
    ops += model->fit_ops();
    return model;
  };
}

ModelTrainer mlp_model_trainer(const MlpDynamicsParams& params) {
  sim::throw_if_any(params.validate(), "mlp_model_trainer");
  return [params](const Transitions& data, sim::RandomStream& rng, OpCounts& ops) -> std::unique_ptr<DynamicsModel> {
    auto model = std::make_unique<MlpDynamicsEnsemble>(MlpDynamicsEnsemble::train(data, params, rng));
    ops += model->training_ops();
    return model;
  };
}

}  // namespace mite::locomote
