#include "scenarios/config/read_energy.hpp"

#include <filesystem>

#include "autonomy/navigate/slipd_mask_io.hpp"
#include "scenarios/run/output_files.hpp"
#include "scenarios/config/read_cards.hpp"

namespace mite::scenarios {
namespace {

energy::PlacementPolicy policy_of(const std::string& name) {
  return energy::policy_from_name(name).value_or(energy::PlacementPolicy::onboard);
}

// Defaults of a robot's processor. energy/ deliberately has none; these are an assumption
// documented in docs/SCENARIOS.md: a Cortex-M4-class microcontroller at ~100 MHz, one MAC per cycle.
constexpr double kRobotMacsPerSecond = 100e6;

}  // namespace

energy::CostModel read_prices(ObjectReader o, Problems& problems, const energy::CostModel& defaults) {
  const std::size_t before = problems.messages.size();
  energy::CostModel m = defaults;
  const Range nn = Range::non_negative();
  m.mac_fp32_pj = o.number("mac_fp32_pj", m.mac_fp32_pj, nn);
  m.mac_int8_pj = o.number("mac_int8_pj", m.mac_int8_pj, nn);
  m.mac_ternary_pj = o.number("mac_ternary_pj", m.mac_ternary_pj, nn);
  m.elementwise_op_pj = o.number("elementwise_op_pj", m.elementwise_op_pj, nn);
  m.comparison_pj = o.number("comparison_pj", m.comparison_pj, nn);
  m.pixel_read_nj = o.number("pixel_read_nj", m.pixel_read_nj, nn);
  m.radio_tx_nj_per_bit = o.number("radio_tx_nj_per_bit", m.radio_tx_nj_per_bit, nn);
  m.radio_rx_nj_per_bit = o.number("radio_rx_nj_per_bit", m.radio_rx_nj_per_bit, nn);
  m.networking_overhead = o.number("networking_overhead", m.networking_overhead, Range{1.0, 1e6, false, false});
  m.actuator_efficiency = o.number("actuator_efficiency", m.actuator_efficiency, Range::left_open(0.0, 1.0));
  m.actuator_static_power_w = o.number("actuator_static_power_w", m.actuator_static_power_w, nn);
  m.idle_power_w = o.number("idle_power_w", m.idle_power_w, nn);
  o.finish();
  add_field_problems(problems, o.path(), before, energy::validate(m));
  return m;
}

// energy/'s one rule for a capacity, so the reader and the account never disagree.
const Range kBatteryCapacityRange = Range::closed(energy::kMinBatteryCapacityJ, energy::kMaxBatteryCapacityJ);

std::optional<energy::BatteryParams> read_battery(ObjectReader o, Problems& problems) {
  if (!o.present()) {
    o.number("capacity_j", 0.0, kBatteryCapacityRange);  // documents the key
    return std::nullopt;
  }
  const std::size_t before = problems.messages.size();
  energy::BatteryParams b;
  b.capacity_j = o.required_number("capacity_j", kBatteryCapacityRange);
  o.finish();
  add_field_problems(problems, o.path(), before, energy::validate(b));
  return b;
}

sim::ProcessorParams read_processor(ObjectReader o, const sim::ProcessorParams& fallback, Problems& problems) {
  const std::size_t before = problems.messages.size();
  sim::ProcessorParams p;
  p.macs_per_second = o.number("macs_per_second", fallback.macs_per_second, Range::left_open(0.0, 1e18));
  p.elementwise_ops_per_second =
      o.number("elementwise_ops_per_second", fallback.elementwise_ops_per_second, Range::left_open(0.0, 1e18));
  o.finish();
  add_field_problems(problems, o.path(), before, p.validate());
  return p;
}

std::vector<TaskConfig> read_tasks(ArrayReader tasks, const std::optional<CameraSetup>& camera, InputFiles& files,
                                   LoadedClassifiers& loaded, Problems& problems) {
  std::vector<TaskConfig> out;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    ObjectReader t = tasks.object(i);
    TaskConfig c;
    c.kind = t.required_choice("kind", {"workload", "visual_odometry", "classify"});
    c.name = t.string("name", c.kind == "workload" ? "task" + std::to_string(i) : c.kind);
    if (!usable_in_file_names(c.name)) problems.add(t.path() + "/name", file_name_problem(c.name));
    if (c.kind != "workload" && !camera)
      problems.add(t.path() + "/kind", c.kind + " needs a camera on the robot (/robots/N/camera)");
    if (c.kind == "visual_odometry") {
      c.visual_odometry = read_visual_odometry(t, camera, files, problems);
    } else if (c.kind == "classify") {
      c.classify = read_classify(t, files, loaded, problems);
    } else {
      c.period = sim::from_seconds(t.required_number("period_s", Range::left_open(1e-6, 1e6)));
      c.phase = sim::from_seconds(t.number("phase_s", 0.0, Range::closed(0.0, 1e6)));
    }
    if (c.kind == "workload") {
      const std::int64_t macs = t.integer("macs", 0, 0, std::int64_t{1} << 50);
      const std::string precision = t.choice("precision", "fp32", {"fp32", "int8", "ternary"});
      if (precision == "fp32") c.work.compute.macs_fp32 = macs;
      else if (precision == "int8") c.work.compute.macs_int8 = macs;
      else c.work.compute.macs_ternary = macs;
      c.work.compute.elementwise_ops = t.integer("elementwise_ops", 0, 0, std::int64_t{1} << 50);
      c.work.input_bits = t.integer("input_bits", 0, 0, std::int64_t{1} << 40);
      c.work.output_bits = t.integer("output_bits", 0, 0, std::int64_t{1} << 40);
    }
    c.policy = policy_of(t.choice("placement", "onboard", {"onboard", "offload", "adaptive"}));
    ObjectReader a = t.object("adaptive");
    c.adaptive.min_battery_fraction = a.number("min_battery_fraction", c.adaptive.min_battery_fraction, Range::closed(0.0, 1.0));
    if (a.has("deadline_s")) c.adaptive.deadline = sim::from_seconds(a.number("deadline_s", 1.0, Range::left_open(0.0, 1e6)));
    else a.number("deadline_s", 1.0, Range::left_open(0.0, 1e6));
    c.adaptive.offload_only_if_cheaper = a.boolean("offload_only_if_cheaper", false);
    a.finish();
    t.finish();
    out.push_back(c);
  }
  return out;
}

VisualOdometryConfig read_visual_odometry(ObjectReader& t, const std::optional<CameraSetup>& camera, InputFiles& files,
                                          Problems& problems) {
  const std::size_t before = problems.messages.size();
  VisualOdometryConfig vo;
  navigate::VoParams& p = vo.params;
  if (camera) {
    const auto& in = camera->config.camera.intrinsics;
    p.camera = navigate::PinholeIntrinsics{in.fx, in.fy, in.cx, in.cy};
  }
  const std::string detector = t.choice("detector", "fast_dt", {"fast", "fast_dt", "slipd"});
  p.detector.kind = *navigate::parse_detector_kind(detector);
  p.detector.fast.threshold = static_cast<int>(t.integer("fast_threshold", p.detector.fast.threshold, 1, 255));
  ObjectReader dt = t.object("dynamic_threshold");
  auto& d = detector == "slipd" ? p.detector.slipd_threshold : p.detector.dynamic_threshold;
  d.count_lo = static_cast<std::size_t>(dt.integer("count_lo", static_cast<std::int64_t>(d.count_lo), 0, 1'000'000));
  d.count_hi = static_cast<std::size_t>(dt.integer("count_hi", static_cast<std::int64_t>(d.count_hi), 0, 1'000'000));
  d.up_rate = dt.number("up_rate", d.up_rate, Range{1.0, 10.0, true, false});
  d.down_rate = dt.number("down_rate", d.down_rate, Range{0.0, 1.0, true, true});
  d.initial_threshold = dt.number("initial_threshold", d.initial_threshold, Range::positive());
  d.min_threshold = dt.number("min_threshold", d.min_threshold, Range::positive());
  d.max_threshold = dt.number("max_threshold", d.max_threshold, Range::positive());
  dt.finish();
  const std::string mask = t.string("slipd_mask", "");
  if (detector == "slipd") {
    if (mask.empty()) {
      problems.add(t.path() + "/slipd_mask", "missing: the slipd detector needs a mask file (mite train writes one)");
    } else {
      try {
        const auto bytes = files.read(t.path() + "/slipd_mask", mask, navigate::kMaxSlipdMaskBytes);
        p.detector.slipd_mask =
            navigate::parse_slipd_mask(std::string(bytes.begin(), bytes.end()), files.resolve(mask));
      } catch (const std::exception& e) {
        problems.add(t.path() + "/slipd_mask", e.what());
      }
    }
  }
  p.min_tracked = static_cast<std::size_t>(t.integer("min_tracked", 0, 0, 1'000'000));
  vo.scale_source = t.choice("scale_source", "truth", {"truth", "imu"}) == "imu" ? ScaleSource::imu : ScaleSource::truth;
  ObjectReader klt = t.object("klt");
  p.klt.tracker = klt.choice("tracker", "mite", {"mite", "opencv"}) == "opencv" ? navigate::KltTracker::opencv
                                                                               : navigate::KltTracker::mite;
  p.klt.window = static_cast<int>(klt.integer("window", p.klt.window, 0, 101));
  p.klt.pyramid_levels = static_cast<int>(klt.integer("pyramid_levels", p.klt.pyramid_levels, 0, 8));
  p.klt.max_iterations = static_cast<int>(klt.integer("max_iterations", p.klt.max_iterations, 1, 1000));
  p.klt.epsilon = klt.number("epsilon", p.klt.epsilon, Range::left_open(0.0, 100.0));
  p.klt.max_error = klt.number("max_error", p.klt.max_error, Range::closed(0.0, 255.0));
  klt.finish();
  ObjectReader ransac = t.object("ransac");
  p.ransac.threshold_px = ransac.number("threshold_px", p.ransac.threshold_px, Range::positive());
  p.ransac.confidence = ransac.number("confidence", p.ransac.confidence, Range{0.0, 1.0, true, true});
  p.ransac.max_iterations = static_cast<int>(ransac.integer("max_iterations", p.ransac.max_iterations, 1, 1'000'000));
  ransac.finish();
  add_field_problems(problems, t.path(), before, p.validate());
  return vo;
}

energy::BaseStation read_base_station(ObjectReader o, bool& shared_channel, Problems& problems) {
  energy::BaseStation b;
  // Assumption (docs/SCENARIOS.md): a laptop-class CPU, ~100 GMAC/s.
  b.processor = read_processor(o.object("processor"), sim::ProcessorParams{100e9, 100e9}, problems);
  b.prices = read_prices(o.object("prices"), problems);
  ObjectReader channel = o.object("channel");
  shared_channel = channel.boolean("shared", false);
  channel.finish();
  o.finish();
  return b;
}

sim::ProcessorParams default_robot_processor() { return {kRobotMacsPerSecond, kRobotMacsPerSecond}; }

}  // namespace mite::scenarios
