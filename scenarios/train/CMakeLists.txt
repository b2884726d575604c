# mite_train: the trainers' command halves. `mite train` with a classifier config runs
# autonomy/classify's trainer; with a Leaky-SLIPD config it renders a scenario's world along a
# rig's path, trains the mask on ground-truth correspondences (autonomy/navigate) and writes the
# mask file scenarios load. `mite eval` and `mite models` belong to the classifier.
add_library(mite_train
  slipd_train.cpp
  classifier_commands.cpp
)
target_link_libraries(mite_train PUBLIC mite_scenarios mite_classify mite_navigate mite_render mite_robots CLI11::CLI11)
