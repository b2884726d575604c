#include "scenarios/kitti_vo/kitti_vo_commands.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <unistd.h>

#include "autonomy/navigate/keypoint_detector.hpp"
#include "energy/usage.hpp"
#include "mite/build_info.hpp"
#include "scenarios/cli/exit_codes.hpp"
#include "scenarios/kitti_vo/kitti_vo_run.hpp"
#include "scenarios/run/output_files.hpp"
#include "scenarios/tasks/vo_metrics.hpp"

namespace mite::scenarios {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct VoArgs {
  std::string path;
  std::string out_dir;
  std::optional<std::uint64_t> seed;
  std::vector<std::string> sets;
};

double joules(energy::Femtojoules fj) { return static_cast<double>(fj) * 1e-15; }

json report_json(const KittiVoConfig& c, const KittiVoResult& r, double wall_s) {
  const auto frames = static_cast<std::int64_t>(r.estimate.size());
  const auto per_frame = [frames](double v) { return frames ? v / static_cast<double>(frames) : 0.0; };
  const energy::Femtojoules camera_fj = energy::price(energy::pixel_read_usage("camera", r.pixels_read), c.prices);
  const energy::Femtojoules compute_fj = energy::price_all(energy::compute_usages("vo", r.work.ops()), c.prices);
  json row = {
      {"schema", "mite.vo_report/1"},
      {"mite_version", build_info::version},
      {"build", {{"type", build_info::build_type}, {"compiler", build_info::compiler}}},
      {"config", {{"source", c.source}, {"sha256", c.sha256}, {"document", c.document}}},
      {"seed", c.seed},
      {"sequence", c.sequence.directory.string()},
      {"scored", !r.truth.empty()},
      {"resolution", {c.width, c.height}},
      {"first_frame", c.first_frame},
      {"frames", frames},
      {"sim_time_s", frames ? r.times.back() - r.times.front() : 0.0},  // the sequence time covered
      {"detector", navigate::to_string(c.visual_odometry.params.detector.kind)},
      {"mean_noise_sigma", per_frame([&] { double s = 0; for (double v : r.noise_sigma) s += v; return s; }())},
      {"pose_updates", r.pose_updates},
      {"redetections", r.redetections},
      {"mean_tracked", per_frame(static_cast<double>(r.tracked))},
      {"mean_detected_when_redetecting", r.redetections ? static_cast<double>(r.detected) / static_cast<double>(r.redetections) : 0.0},
      {"path_length_m", path_length(r.truth)},
      {"energy",
       {{"pixels_read", r.pixels_read},
        {"camera_j", joules(camera_fj)},
        {"compute_j", joules(compute_fj)},
        {"total_j", joules(camera_fj + compute_fj)},
        {"per_frame_j", per_frame(joules(camera_fj + compute_fj))}}},
      {"trajectory_csv", "trajectory.csv"},
      {"kitti_estimate", "results/00.txt"},
      {"wall_time_s", wall_s},
  };
  if (frames > 0) row["work_per_frame"] = vo_work_per_frame_json(r.work, frames);
  add_vo_accuracy_json(row, r.estimate, r.truth);
  return row;
}

int run_vo(const VoArgs& args) {
  const KittiVoConfig config = load_kitti_vo_file(args.path, args.sets, args.seed);
  const std::string out_dir = args.out_dir.empty() ? config.output_dir : args.out_dir;
  const bool terminal = isatty(fileno(stderr)) == 1;
  const auto started = std::chrono::steady_clock::now();
  const KittiVoResult result = run_kitti_vo(config, [terminal](std::size_t done, std::size_t total) {
    if (terminal && (done % 10 == 0 || done == total)) std::fprintf(stderr, "\rvo: frame %zu/%zu\033[K", done, total);
  });
  if (terminal) std::fprintf(stderr, "\n");
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const json report = report_json(config, result, wall_s);

  const fs::path dir(out_dir);
  fs::create_directories(dir / "results");
  const std::string results = (dir / "results" / "00.txt").string();
  navigate::write_kitti_poses(temp_name_for(results), result.estimate);
  commit_file(temp_name_for(results), results);
  write_file_atomic((dir / "trajectory.csv").string(), vo_trajectory_csv(result.times, result.truth, result.estimate));
  write_file_atomic((dir / "vo_report.json").string(), report.dump(2) + "\n");

  std::printf("vo         %s: %lld frames of %dx%d, %s, seed %llu (%.1f s wall)\n", config.sequence.directory.string().c_str(),
              static_cast<long long>(report["frames"].get<std::int64_t>()), config.width, config.height,
              report["detector"].get<std::string>().c_str(), static_cast<unsigned long long>(config.seed), wall_s);
  if (report.contains("errors"))
    std::printf("errors     MSE %.6g m^2, ATE %.6g m, final %.6g m over %.4g m\n", report["errors"]["mse_m2"].get<double>(),
                report["ate"]["rmse_m"].get<double>(), report["errors"]["final_m"].get<double>(),
                report["path_length_m"].get<double>());
  std::printf("energy     %.6g J (camera %.6g J, compute %.6g J)\n", report["energy"]["total_j"].get<double>(),
              report["energy"]["camera_j"].get<double>(), report["energy"]["compute_j"].get<double>());
  std::printf("report     %s\n", (dir / "vo_report.json").string().c_str());
  return kExitOk;
}

}  // namespace

SweepableCommand kitti_vo_command_for_sweeps() {
  return {"vo", "vo_report.json", {}, [](const std::string& path, const std::vector<Override>& overrides) {
            std::vector<std::string> sets;
            for (const auto& o : overrides) sets.push_back(o.pointer + "=" + o.value.dump());
            const KittiVoConfig config = load_kitti_vo_file(path, sets, std::nullopt);
            return SweepableCommand::Identity{config.sha256, config.seed};
          }};
}

std::vector<RegisteredCommand> add_kitti_vo_commands(CLI::App& app) {
  auto args = std::make_shared<VoArgs>();
  auto* vo = app.add_subcommand("vo", "Visual odometry on a KITTI odometry sequence (images, calib.txt, times.txt, optional "
                                      "poses) with the camera's noise models added; writes vo_report.json, trajectory.csv "
                                      "and results/00.txt (docs/TASKS.md)");
  vo->add_option("CONFIG", args->path, "mite vo config JSON (see docs/TASKS.md, \"mite vo\")")->required();
  vo->add_option("--out", args->out_dir, "Output directory (default: the config's /outputs/dir, else out/vo)");
  vo->add_option("--seed", args->seed, "Replace the config's /seed (the noise streams)");
  vo->add_option("--set", args->sets, "Override one value before validation: /json/pointer=value (repeatable), "
                                      "e.g. --set /noise/gaussian_sigma=20")
      ->type_name("PTR=VALUE");
  return {{vo, [args] { return run_vo(*args); }}};
}

}  // namespace mite::scenarios
