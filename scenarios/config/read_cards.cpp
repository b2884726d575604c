#include "scenarios/config/read_cards.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

#include "autonomy/classify/datasets.hpp"
#include "autonomy/classify/train_job.hpp"
#include "autonomy/nn/safetensors.hpp"
#include "render/image.hpp"
#include "scenarios/config/read_camera.hpp"

namespace mite::scenarios {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The first images of a dataset's test split, read once per process and extended when a card
// asks for an image beyond them; only the prefix a scenario uses is read (load_idx_prefix).
struct TestImages {
  classify::ImageDataset data;  // images [0, data.size())
  std::int64_t declared = 0;    // images the split has
};

// Shared, not copied: a sweep's threads read cards at the same time, and a prefix may be
// replaced by a longer one while another thread still uses the shorter.
std::shared_ptr<const TestImages> test_images(const std::string& name, std::int64_t index) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const TestImages>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(name);
  const bool covered = it != cache.end() && (index < it->second->data.size() || index >= it->second->declared);
  if (!covered) {
    // Fashion-MNIST is the only choice the reader accepts; read a little past the index so
    // that neighbouring cards do not each re-read the file.
    classify::DatasetPrefix prefix =
        classify::load_fashion_mnist_prefix(classify::default_fashion_mnist_directory(), /*train=*/false, index + 64);
    auto images = std::make_shared<const TestImages>(TestImages{std::move(prefix.data), prefix.declared});
    it = cache.insert_or_assign(name, std::move(images)).first;
  }
  return it->second;
}

render::Image dataset_image(const classify::ImageDataset& d, std::int64_t index) {
  render::Image image = render::make_image(static_cast<int>(d.width), static_cast<int>(d.height), 1);
  const auto* src = d.pixels.data() + index * d.image_size();
  // Grey datasets copy; an RGB dataset's planes (CHW) are averaged to grey like the camera does.
  for (std::int64_t y = 0; y < d.height; ++y)
    for (std::int64_t x = 0; x < d.width; ++x) {
      int sum = 0;
      for (std::int64_t c = 0; c < d.channels; ++c) sum += src[(c * d.height + y) * d.width + x];
      image.at(static_cast<int>(x), static_cast<int>(y)) = static_cast<std::uint8_t>(sum / d.channels);
    }
  return image;
}

}  // namespace

std::vector<CardConfig> read_cards(ArrayReader cards, InputFiles& files, Problems& problems) {
  std::vector<CardConfig> out;
  for (std::size_t i = 0; i < cards.size(); ++i) {
    ObjectReader o = cards.object(i);
    CardConfig c;
    c.name = o.string("name", "card" + std::to_string(i));
    c.pose.position = o.vector3("position_m", Eigen::Vector3d::Zero(), Range::closed(-1e6, 1e6));
    const Eigen::Vector3d rpy = o.vector3("rpy_deg", Eigen::Vector3d::Zero(), Range::closed(-360.0, 360.0)) * kDeg;
    c.pose.orientation = Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX());
    c.width_m = o.number("width_m", c.width_m, Range::left_open(0.0, 100.0));
    c.height_m = o.number("height_m", c.height_m, Range::left_open(0.0, 100.0));
    ObjectReader image = o.object("image");
    const std::string dataset = image.choice("dataset", "fashion-mnist", {"fashion-mnist"});
    const std::int64_t index = image.integer("index", -1, -1, 1'000'000);
    const std::string file = image.string("file", "");
    image.finish();
    const bool from_file = !file.empty();
    const std::int64_t label = o.integer("label", -1, -1, 1'000'000);
    if (from_file == (index >= 0)) {
      problems.add(image.path(), "expected either {\"index\"} (a dataset test image) or {\"file\"} (a PNG)");
    } else if (from_file) {
      try {
        c.image = read_image_input(files, image.path() + "/file", file);
      } catch (const std::exception& e) {
        problems.add(image.path() + "/file", e.what());
      }
      if (label < 0) problems.add(o.path() + "/label", "missing: a card with an image file needs its true label");
      c.label = static_cast<int>(label);
    } else {
      try {
        const std::shared_ptr<const TestImages> images = test_images(dataset, index);
        const classify::ImageDataset& d = images->data;
        if (index >= d.size()) {
          problems.add(image.path() + "/index", "expected an integer in [0, " + std::to_string(images->declared - 1) +
                                                    "], got " + std::to_string(index));
        } else {
          c.image = std::make_shared<const render::Image>(dataset_image(d, index));
          c.label = label >= 0 ? static_cast<int>(label) : d.labels[static_cast<std::size_t>(index)];
        }
      } catch (const std::exception& e) {
        problems.add(image.path() + "/dataset", e.what());
      }
    }
    o.finish();
    out.push_back(c);
  }
  return out;
}

ClassifyConfig read_classify(ObjectReader& t, InputFiles& files, LoadedClassifiers& loaded,
                             Problems& problems) {
  ClassifyConfig c;
  const std::string key = t.path() + "/weights";
  const std::string named = t.string("weights", "");
  c.weights_path = files.resolve(named);
  if (!t.has("weights")) {
    problems.add(t.path() + "/weights", "missing: the classify task needs trained weights (weights.safetensors from mite train)");
  } else if (const auto refused = loaded.refused.find(c.weights_path); refused != loaded.refused.end()) {
    problems.add(t.path() + "/weights", refused->second);
  } else if (const auto known = loaded.by_path.find(c.weights_path); known != loaded.by_path.end()) {
    c.classifier = known->second;
    files.record_again(key, named);
  } else {
    try {  // refused now, not in the middle of the run
      const auto bytes = files.read(key, named, [](const std::string& path) { return nn::read_safetensors_bytes(path); });
      c.classifier = std::make_shared<classify::Classifier>(
          classify::load_classifier(nn::parse_safetensors(bytes, c.weights_path), c.weights_path));
      loaded.by_path.emplace(c.weights_path, c.classifier);
    } catch (const std::exception& e) {
      loaded.refused.emplace(c.weights_path, e.what());
      problems.add(t.path() + "/weights", e.what());
    }
  }
  c.min_pixels = t.integer("min_pixels", c.min_pixels, 1, 1 << 24);
  return c;
}

}  // namespace mite::scenarios
