#pragma once
// `mite eval WEIGHTS --input FILE.npy`: the logits of every image of a float32 array, to check a
// network against another framework on the same inputs.
#include <string>

#include <nlohmann/json.hpp>

#include "autonomy/classify/train_job.hpp"
#include "autonomy/nn/tensor.hpp"

namespace mite::classify {

// `images` is [N, C, H, W] with C the network's input channels and H, W at most its input size.
// The only preprocessing is what the weights' metadata names (mite.preprocess): images smaller
// than the input are centred in it on a background of 0, then every value becomes
// (value - mean) / std. A converted PyTorch checkpoint has mean 0 and std 1, so the array is fed
// unchanged, as model(torch.from_numpy(array)) in eval mode would be. Throws
// std::invalid_argument naming `source` when the array does not fit the network.
nlohmann::json evaluate_images(const Classifier& classifier, const nn::Tensor& images, const std::string& source);
// Reads both files (nn::read_npy_f32) and returns evaluate_images with "weights" and "input".
nlohmann::json evaluate_array(const std::string& weights_path, const std::string& npy_path);
// One line per image: index, argmax and the logits.
std::string array_evaluation_text(const nlohmann::json& evaluation);

}  // namespace mite::classify
