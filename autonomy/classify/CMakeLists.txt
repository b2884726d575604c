# mite_classify: MicroBotNet and the model zoo, datasets, trainer, model table.
add_library(mite_classify
  models.cpp
  model_table.cpp
  datasets.cpp
  trainer.cpp
  train_job.cpp
  frame_classifier.cpp
  array_eval.cpp
)
target_link_libraries(mite_classify PUBLIC mite_nn nlohmann_json::nlohmann_json ZLIB::ZLIB)
