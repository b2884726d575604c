// sim::OpCounts and the mite networks (classify::Classifier) for Python: the counts a user's own
// computation is charged by, and a classifier whose counts mite makes itself.
#include <pybind11/numpy.h>
#include <pybind11/operators.h>
#include <pybind11/stl.h>

#include "autonomy/classify/frame_classifier.hpp"
#include "autonomy/classify/train_job.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace mite::python {
namespace {

// One call of the classify task's network on a whole frame, and its counting rule
// (scenarios/tasks/classify.cpp): the network's counts plus the adds of resampling.
py::dict classify(classify::Classifier& classifier, py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast> frame) {
  if (frame.ndim() != 2 && !(frame.ndim() == 3 && (frame.shape(2) == 1 || frame.shape(2) == 3)))
    throw std::invalid_argument("frame: expected a uint8 array (height, width) or (height, width, 3)");
  const auto height = static_cast<int>(frame.shape(0)), width = static_cast<int>(frame.shape(1));
  const int channels = frame.ndim() == 3 ? static_cast<int>(frame.shape(2)) : 1;
  if (height == 0 || width == 0) throw std::invalid_argument("frame: empty");
  const classify::FrameView view{std::span<const std::uint8_t>(frame.data(), static_cast<std::size_t>(frame.size())), width, height, channels};
  const classify::FrameClassification answer = classify::classify_frame(classifier, view, classify::FrameCrop{});
  sim::OpCounts ops = answer.network->ops;
  ops.elementwise_ops += answer.resample_adds;
  py::dict out;
  out["label"] = answer.label;
  out["probabilities"] = answer.probabilities;
  out["ops"] = ops;
  out["input_bits"] = static_cast<std::int64_t>(width) * height * channels * 8;  // the frame goes up
  out["output_bits"] = std::int64_t{8};                                          // a label comes back
  return out;
}

}  // namespace

void add_op_counts_bindings(py::module_& m) {
  py::class_<sim::OpCounts>(m, "OpCounts")
      .def(py::init<>())
      .def_readwrite("macs_fp32", &sim::OpCounts::macs_fp32)
      .def_readwrite("macs_int8", &sim::OpCounts::macs_int8)
      .def_readwrite("macs_ternary", &sim::OpCounts::macs_ternary)
      .def_readwrite("elementwise_ops", &sim::OpCounts::elementwise_ops)
      .def_readwrite("comparisons", &sim::OpCounts::comparisons)
      .def_property_readonly("total_macs", &sim::OpCounts::total_macs)
      .def(py::self == py::self)
      .def("__repr__", [](const sim::OpCounts& o) {
        return "OpCounts(macs_fp32=" + std::to_string(o.macs_fp32) + ", macs_int8=" + std::to_string(o.macs_int8) +
               ", macs_ternary=" + std::to_string(o.macs_ternary) + ", elementwise_ops=" + std::to_string(o.elementwise_ops) +
               ", comparisons=" + std::to_string(o.comparisons) + ")";
      });
  py::class_<classify::Classifier>(m, "Classifier")
      .def_property_readonly("classes", [](const classify::Classifier& c) { return c.spec.classes; })
      .def_property_readonly("input_size", [](const classify::Classifier& c) { return c.spec.input_size; })
      .def_property_readonly("input_channels", [](const classify::Classifier& c) { return c.spec.input_channels; })
      .def_property_readonly("name", [](const classify::Classifier& c) { return classify::display_name(c.spec); })
      .def("classify", &classify, py::arg("frame"));
  m.def("load_classifier", [](const std::string& path) { return classify::load_classifier(path); }, py::arg("path"));
}

}  // namespace mite::python
