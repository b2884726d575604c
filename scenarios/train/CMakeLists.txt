# mite_train: the trainers' command halves. `mite train` with a Leaky-SLIPD config renders a
# scenario's world along a rig's path, trains the mask on ground-truth correspondences
# (autonomy/navigate) and writes the mask file scenarios load.
add_library(mite_train
  slipd_train.cpp
)
target_link_libraries(mite_train PUBLIC mite_scenarios mite_navigate mite_render mite_robots)
