#pragma once
// The `model` object of learn scenarios and filter-study experiments: which learned dynamics
// model (GP or MLP ensemble) and its settings, read with JSON paths; plus the trainer it makes.
#include "autonomy/locomote/gp_dynamics.hpp"
#include "autonomy/locomote/mlp_dynamics.hpp"
#include "autonomy/locomote/model_trainer.hpp"
#include "scenarios/config/json_reader.hpp"

namespace mite::scenarios {

enum class ModelKind { gp, mlp };

struct ModelSettings {
  ModelKind kind = ModelKind::gp;
  locomote::GpFitParams gp;
  locomote::MlpDynamicsParams mlp;
};

// `fallback_kind` is the default of /.../model/kind.
ModelSettings read_model_settings(ObjectReader model, ModelKind fallback_kind, Problems& problems);

locomote::ModelTrainer model_trainer(const ModelSettings& settings);

const char* model_kind_name(ModelKind kind);

}  // namespace mite::scenarios
