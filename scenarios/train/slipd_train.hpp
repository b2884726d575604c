#pragma once
// `mite train CONFIG` with a Leaky-SLIPD config (`"kind": "slipd"`): the scenario-and-renderer
// glue around autonomy/navigate's training. A scenario's rendered world is seen from camera
// poses along a rig's waypoint path; pairs of views with the renderer's depth give
// ground-truth correspondences (occluded points rejected); patch pairs around them train the
// mask (navigate::train_slipd); held-out pairs (views between the training views) measure the
// learned mask's keypoint repeatability against random 8-tap masks. Writes the mask file a
// scenario's `slipd_mask` loads, training.csv and report.json. Keys: docs/MODELS.md.
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "autonomy/navigate/slipd_training.hpp"
#include "autonomy/navigate/view_correspondences.hpp"
#include "scenarios/config/config.hpp"

namespace mite::scenarios {

struct SlipdTrainConfig {
  std::string source;         // the config file
  std::string scenario_path;  // resolved against the config file's folder
  std::string robot;          // empty: the first robot with a camera
  std::string output_directory = "out/slipd";  // relative to the current directory
  int frames = 16;            // training views, evenly spaced in time over [start_s, end_s]
  int pair_gap = 2;           // pairs (k, k + pair_gap) of views
  double start_s = 0.0;
  double end_s = -1.0;        // < 0: the scenario's duration
  int points_per_pair = 300;  // pixels of the first view, before rejection
  std::string pixels = "random";  // "random" pixels, or the strongest "fast_corners" of the first view
  int fast_threshold = 20;        // for "fast_corners"
  navigate::TransferParams transfer;
  navigate::SlipdTrainParams training;
  int random_masks = 8;       // random 8-tap baselines in the evaluation
  int keep = 60;              // strongest keypoints per view in the repeatability test
  double radius_px = 2.0;
  bool progress = true;       // a line per epoch on the log stream
  std::shared_ptr<const ScenarioConfig> scenario;  // loaded and validated
  std::size_t robot_index = 0;                     // the robot whose camera and path are used
};

// True when the JSON config file has `"kind": "slipd"` at the top level (then it is a SLIPD
// config; without a `kind` it is a classifier config). Throws InputError for an unreadable or
// malformed file, or a `kind` that is neither.
bool is_slipd_train_config(const std::string& path);

// Reads and validates a SLIPD training config, including the scenario it names. Throws
// InputError listing every problem by JSON path. `key_patterns` (for the docs test) records
// every key read.
SlipdTrainConfig read_slipd_train_config(const std::string& path, std::set<std::string>* key_patterns = nullptr);

struct SlipdTrainOutcome {
  navigate::SlipdTrainResult result;
  std::string mask_path;
  std::string report_path;
  nlohmann::json report;
};

// Renders, trains, evaluates and writes the output folder (each file atomically).
SlipdTrainOutcome run_slipd_training(const SlipdTrainConfig& config, std::ostream& log);

// `mite train CONFIG` for a SLIPD config: read, run, print what was written; returns exit code 0.
int run_slipd_train_command(const std::string& path, std::ostream& log);

}  // namespace mite::scenarios
