#pragma once
// What `mite train` shows a user besides its log: the live progress line and the curves as a
// picture (training.png beside training.csv).
#include <cstdint>
#include <string>

#include "autonomy/classify/trainer.hpp"

namespace mite::scenarios {

// "epoch 3/30, batch 120/469, loss 0.4102, accuracy 85.1 %, 1300 images/s, ETA 12 min"; the
// ETA counts the training batches still to come at the current rate (evaluations excluded).
std::string training_progress_text(const classify::EpochReport& so_far, std::int64_t batch, std::int64_t batches,
                                   std::int64_t epochs, std::int64_t batch_size);

// Reads DIR/training.csv (written by mite train) and writes DIR/training.png: training loss, and
// training and test accuracy, per epoch. Returns the PNG's path. Throws std::runtime_error
// naming the file and line when the CSV is missing or malformed.
std::string write_training_plot(const std::string& directory);

}  // namespace mite::scenarios
