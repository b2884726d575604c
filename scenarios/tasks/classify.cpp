// The classify task: whenever a card fills enough of the camera's view, the crop around it goes
// through a trained network (autonomy/classify); the label pass says which card it is, so each
// answer is scored against the truth when it is delivered. Counting rule: classifier_work, the
// network's MACs by precision and element-wise ops (plus the resampling adds); the crop goes
// up, a label comes back. A delivered answer (class, probability, the card's pixel box in the
// frame) is handed to the robot's other tasks (a mission's search); the true class never is.
#include <algorithm>

#include "autonomy/classify/datasets.hpp"
#include "autonomy/classify/frame_classifier.hpp"
#include "autonomy/classify/train_job.hpp"
#include "render/label_stats.hpp"
#include "scenarios/tasks/numeric_guards.hpp"
#include "scenarios/tasks/task.hpp"

namespace mite::scenarios {
namespace {

// Counting rule: the network's counts (nn::ModelCounts::ops), plus the adds of resampling the
// frame to its input.
sim::OpCounts classifier_work(const classify::FrameClassification& c) {
  sim::OpCounts w = c.network->ops;
  w.elementwise_ops += c.resample_adds;
  return w;
}

class ClassifyTask : public Task {
 public:
  explicit ClassifyTask(const TaskConfig& config) : config_(&config), settings_(&*config.classify), classifier_(settings_->classifier) {
    if (!classifier_) throw std::logic_error("run_scenario: a classify task's weights were not loaded with the scenario");
    const auto classes = static_cast<std::size_t>(classifier_->spec.classes);
    confusion_.assign(classes, std::vector<std::int64_t>(classes, 0));
  }

  bool wants_labels(const TaskContext& context) const override { return context.some_card_can_cover(settings_->min_pixels); }

  void run(TaskContext& context) override {
    const render::LabelImage& labels = context.labels();
    const auto seen = render::object_coverage(labels);
    const render::ObjectCoverage* card = nullptr;
    for (const auto& o : seen)
      if (o.class_id > 0) {
        card = &o;
        break;
      }
    if (!card || static_cast<std::int64_t>(card->pixels) < settings_->min_pixels) return;
    int x0 = labels.width, y0 = labels.height, x1 = -1, y1 = -1;
    for (int y = 0; y < labels.height; ++y)
      for (int x = 0; x < labels.width; ++x)
        if (labels.object_id[static_cast<std::size_t>(y) * labels.width + x] == card->object_id) {
          x0 = std::min(x0, x);
          y0 = std::min(y0, y);
          x1 = std::max(x1, x);
          y1 = std::max(y1, y);
        }
    const render::Image& frame = context.frame();
    const classify::FrameView view{frame.pixels, frame.width, frame.height, frame.channels};
    const classify::FrameCrop crop{x0, y0, x1 - x0 + 1, y1 - y0 + 1};
    const classify::FrameClassification answer = classify::classify_frame(*classifier_, view, crop);
    check_classifier_output(answer, context.robot_name(), config_->name, context.now());
    const int truth = static_cast<int>(card->class_id) - 1;
    ++frames_with_card_;

    energy::TaskWork work;
    work.compute = classifier_work(answer);
    work_ += work.compute;
    work.input_bits = static_cast<std::int64_t>(crop.width) * crop.height * 8;  // the crop goes up
    work.output_bits = 8;                                                        // a label comes back
    const std::int64_t label = answer.label;
    const ClassAnswer handed{context.now(), static_cast<int>(label),
                             label >= 0 && static_cast<std::size_t>(label) < answer.probabilities.size()
                                 ? static_cast<double>(answer.probabilities[static_cast<std::size_t>(label)]) : 0.0,
                             x0, y0, x1, y1};
    TaskContext* on = &context;
    context.invoke(work, [this, on, label, truth, handed](energy::Placement where, sim::Time latency, bool delivered) {
      on->record(delivered ? "class" : "lost", {where == energy::Placement::offload ? 1.0 : 0.0, sim::to_seconds(latency),
                                                static_cast<double>(label), static_cast<double>(truth)});
      if (!delivered) {
        ++lost_;
        return;
      }
      score_answer(label, truth);
      on->deliver_answer(handed);
    });
  }

  nlohmann::json report(TaskOutputs&) const override {
    const double accuracy = classified_ ? static_cast<double>(correct_) / static_cast<double>(classified_) : 0.0;
    const auto per_inference = [this](std::int64_t v) {
      return frames_with_card_ ? static_cast<double>(v) / static_cast<double>(frames_with_card_) : 0.0;
    };
    // The confusion matrix's rows and columns by name, from the dataset the weights were trained on.
    const nlohmann::json& metadata = classifier_->metadata;
    const std::string dataset = metadata.contains("mite.dataset") && metadata["mite.dataset"].is_string()
                                    ? metadata["mite.dataset"].get<std::string>() : "";
    return {{"task", config_->name},
            {"weights", settings_->weights_path},
            {"classes", classify::dataset_class_names(dataset)},
            {"frames_with_card", frames_with_card_},
            {"frames_classified", classified_},
            {"frames_lost", lost_},
            {"correct", correct_},
            {"accuracy", accuracy},
            {"confusion", confusion_},
            {"macs_per_inference", per_inference(work_.total_macs())},
            {"elementwise_ops_per_inference", per_inference(work_.elementwise_ops)}};
  }

 private:
  // A classification in the robot's hands, scored against the label pass.
  void score_answer(std::int64_t label, int truth) {
    ++classified_;
    const auto classes = static_cast<std::int64_t>(confusion_.size());
    if (truth >= 0 && truth < classes && label >= 0 && label < classes)
      ++confusion_[static_cast<std::size_t>(truth)][static_cast<std::size_t>(label)];
    correct_ += label == truth;
  }

  const TaskConfig* config_;
  const ClassifyConfig* settings_;
  std::shared_ptr<classify::Classifier> classifier_;  // shared with every task naming the same weights
  std::vector<std::vector<std::int64_t>> confusion_;  // [true label][predicted label]
  // Frames with a card big enough (each one an inference), and what became of their answers:
  // scored when delivered, counted as lost when a transfer ran out of retries.
  std::int64_t frames_with_card_ = 0, classified_ = 0, correct_ = 0, lost_ = 0;
  sim::OpCounts work_;  // summed over the inferences, as counted for the ledger
};

void read_classify_task(ObjectReader& task, TaskReadContext& c, TaskConfig& config) {
  config.classify = read_classify(task, c.files, c.classifiers, c.problems);
}

}  // namespace

TaskKind task_kind_classify() {
  return {.name = "classify", .trigger = TaskTrigger::camera_frame, .report_section = "classification", .needs_labels = true,
          .stage = Stage::classifier, .read = read_classify_task, .make = make_task<ClassifyTask>, .link = {}, .ends_run = false};
}

}  // namespace mite::scenarios
