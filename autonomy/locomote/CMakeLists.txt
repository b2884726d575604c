# mite_locomote: the k-means data filter, learned dynamics (GP and MLP ensemble on autonomy/nn),
# Bayesian optimisation, random-shooting MPC, the parametric controllers they search, the MBRL
# loop of the paper's Algorithm 1 and its filtering study, all over plain data with op counts
# (see ../shared/DESIGN.md for what it owns).
add_library(mite_locomote
  standardise.cpp
  kmeans.cpp
  data_filter.cpp
  nelder_mead.cpp
  gaussian_process.cpp
  box.cpp
  bayes_opt.cpp
  dynamics_model.cpp
  random_shooting.cpp
  gait.cpp
  attitude_pid.cpp
  rollout.cpp
  gp_dynamics.cpp
  model_trainer.cpp
  mbrl.cpp
  mlp_dynamics.cpp
  filter_study.cpp
)
target_link_libraries(mite_locomote PUBLIC mite_nn mite_kernel Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
