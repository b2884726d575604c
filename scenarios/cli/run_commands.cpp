#include "scenarios/cli/run_commands.hpp"

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scenarios/cli/exit_codes.hpp"
#include "scenarios/cli/progress.hpp"
#include "scenarios/cli/seed_option.hpp"
#include "scenarios/cli/stop_signals.hpp"
#include "scenarios/config/load.hpp"
#include "scenarios/report/html_page.hpp"
#include "scenarios/report/report_html.hpp"
#include "scenarios/run/output_dir.hpp"
#include "scenarios/run/runner.hpp"
#include "scenarios/run/stage_profile.hpp"
#include "scenarios/tasks/mission_report.hpp"

namespace mite::scenarios {
namespace {

struct ScenarioArgs {
  std::string path;
  std::vector<std::string> sets;
  std::optional<std::uint64_t> seed;
};

void add_scenario_options(CLI::App* cmd, ScenarioArgs& args) {
  cmd->add_option("SCENARIO", args.path, "Scenario JSON file (see docs/SCENARIOS.md)")->required();
  cmd->add_option("--set", args.sets,
                  "Override one value before validation: /json/pointer=value (repeatable), "
                  "e.g. --set /robots/0/mass_kg=0.5 --set /name=trial")
      ->type_name("PTR=VALUE");
}

ScenarioConfig load(const ScenarioArgs& args) {
  LoadOptions options;
  std::vector<std::string> problems;
  for (const auto& s : args.sets) {
    try {
      options.overrides.push_back(parse_override(s));
    } catch (const InputError& e) {
      for (const auto& p : e.problems()) problems.push_back(p);
    }
  }
  if (!problems.empty()) throw InputError(problems);
  options.seed = args.seed;
  return load_scenario_file(args.path, options);
}

// A trace hash as `mite run` prints it and tests/golden/ holds it: 16 hex digits, in lower case.
std::string expected_trace_hash(const std::string& text) {
  std::string hash;
  for (char c : text)
    if (std::isxdigit(static_cast<unsigned char>(c))) hash += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (hash.size() != 16 || text.size() != 16)
    throw InputError({"--expect-hash " + text + ": expected a trace hash of 16 hex digits (as `mite run` prints it, e.g. e529b832c1fb62f0)"});
  return hash;
}

// A run writes only into its own output directory: an empty or missing one (mite's temporary
// files aside, scenarios/run/output_dir.hpp), or one that holds an earlier run of the same scenario,
// whose files the run then replaces. Anything else needs --force.
void refuse_foreign_output_dir(const std::string& dir, const std::string& scenario) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec)) throw InputError({"--out " + dir + ": exists and is not a directory"});
  std::string first_file;  // the first entry that is not one of mite's temporary names
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (!temp_name_pid(name) && (first_file.empty() || name < first_file)) first_file = name;
  }
  if (first_file.empty()) return;
  const fs::path report = fs::path(dir) / "report.json";
  std::string owner;
  if (fs::is_regular_file(report, ec)) {
    std::ifstream in(report);
    try {
      owner = nlohmann::json::parse(in).at("scenario").at("name").get<std::string>();
    } catch (const std::exception&) {
    }
  }
  if (owner == scenario) return;
  const std::string quoted_file = nlohmann::json(first_file).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  throw InputError({"--out " + dir + ": " +
                    (owner.empty() ? "holds files that are not a mite run's output (" + quoted_file + ")"
                                   : "holds the output of scenario \"" + owner + "\"") +
                    "; choose another directory or pass --force"});
}

// The mission's outcome comes first: what the run was for. report.json's nulls (no return, no
// target found, no battery) are worded, never printed as "null".
void print_mission(const nlohmann::json& mission) {
  if (mission.is_null()) return;
  for (const auto& m : mission["robots"]) {
    const auto& e = m["energy_j"];
    const auto& turn = m["return"];
    const std::string returned = turn["at_s"].is_null() ? "never turned home"
                                                        : "turned home at " + html::number(turn["at_s"].get<double>(), 4) + " s: " +
                                                              return_reason_text(turn["reason"].get<std::string>());
    // A swarm: what teammates reported, apart from the robot's own finds.
    const std::string reported = m["cards_received"].empty()
                                     ? ""
                                     : ", " + std::to_string(m["targets_reported"].get<std::int64_t>()) + " more from teammates' true reports (" +
                                           std::to_string(m["false_reports_received"].get<std::int64_t>()) + " false reports received)";
    std::printf("mission    %s: %s found %lld of %lld targets (%lld false)%s in %.2f s and %s (%s)\n",
                m["success"].get<bool>() ? "SUCCESS" : "FAILURE", m["robot"].get<std::string>().c_str(),
                static_cast<long long>(m["targets_found"].get<std::int64_t>()), static_cast<long long>(m["targets_total"].get<std::int64_t>()),
                static_cast<long long>(m["false_finds"].get<std::int64_t>()), reported.c_str(), m["mission_time_s"].get<double>(),
                mission_end_text(m["end"].get<std::string>()).c_str(), returned.c_str());
    const auto& per_target = m["energy_per_found_target_j"];
    const auto& left = m["battery_left_j"];
    std::printf("           %.2f m travelled, %lld collisions, %.0f %% of the arena seen, localisation error %.3f m at the end; "
                "%.4g J spent (%s), %s\n",
                m["distance_m"].get<double>(), static_cast<long long>(m["collisions"].get<std::int64_t>()),
                100.0 * m["coverage"].get<double>(), m["final_localisation_error_m"].get<double>(), e["total"].get<double>(),
                per_target.is_null() ? "no target found" : (html::number(per_target.get<double>(), 4) + " J per target found").c_str(),
                left.is_null() ? "no battery" : (html::number(left.get<double>(), 4) + " J left").c_str());
  }
}

void print_summary(const RunResult& result) {
  const auto& r = result.report;
  if (r.contains("mission")) print_mission(r["mission"]);
  std::printf("scenario   %s (sha256 %s...)\n", r["scenario"]["name"].get<std::string>().c_str(),
              r["scenario"]["sha256"].get<std::string>().substr(0, 12).c_str());
  std::printf("simulated  %.3f s in %.3f s wall (%s real time), %llu events\n", r["sim_time_s"].get<double>(),
              r["wall_time_s"].get<double>(), realtime_factor_text(r["realtime_factor"].get<double>()).c_str(),
              static_cast<unsigned long long>(r["events"].get<std::uint64_t>()));
  std::printf("trace hash %s\n", r["trace_hash"].get<std::string>().c_str());
  const bool shared_channel = r["base_station"].contains("channel") && !r["base_station"]["channel"].is_null();
  for (const auto& robot : r["robots"]) {
    const auto& p = robot["final"]["position_m"];
    std::printf("robot %-8s %-6s final position (%.4f, %.4f, %.4f) m\n", robot["name"].get<std::string>().c_str(),
                robot["kind"].get<std::string>().c_str(), p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    const auto count = [](const auto& object, const char* key) { return static_cast<long long>(object[key].template get<std::int64_t>()); };
    for (const auto& n : robot["navigation"])
      if (n.contains("errors"))
        std::printf("  where it went: %s (%s) over %.2f m, %lld frames (%lld poses delivered, %lld lost): mean error %.3f m, ATE %.3f m\n",
                    n["task"].get<std::string>().c_str(), n["detector"].get<std::string>().c_str(), n["path_length_m"].get<double>(),
                    count(n, "frames"), count(n, "poses_delivered"), count(n, "poses_lost"), n["errors"]["mean_euclidean_m"].get<double>(),
                    n["ate"]["rmse_m"].get<double>());
    for (const auto& c : robot["classification"])
      std::printf("  what it saw:   %s: %.1f %% correct on %lld answers delivered (%lld frames with a card, %lld lost)\n",
                  c["task"].get<std::string>().c_str(), 100.0 * c["accuracy"].get<double>(), count(c, "frames_classified"),
                  count(c, "frames_with_card"), count(c, "frames_lost"));
    const auto& e = robot["energy"];
    std::printf("  what it cost:  %.6g J (compute %.3g, sensing %.3g, radio %.3g, actuation %.3g, idle %.3g)\n", e["total_j"].get<double>(),
                e["by_category"]["compute"].get<double>(), e["by_category"]["sensing"].get<double>(),
                e["by_category"]["radio"].get<double>(), e["by_category"]["actuation"].get<double>(),
                e["by_category"]["idle"].get<double>());
    if (!robot["battery"].is_null()) {
      const auto& b = robot["battery"];
      if (b["depleted_at_s"].is_null())
        std::printf("  battery:       %.6g of %.6g J left\n", b["remaining_j"].get<double>(), b["capacity_j"].get<double>());
      else
        std::printf("  battery:       empty at %.6f s\n", b["depleted_at_s"].get<double>());
    }
    for (const auto& t : robot["tasks"]) {
      std::printf("  task %-10s %-8s %lld runs (%lld delivered, %lld lost): paid %.4g J; all on board %.4g J, "
                  "all offloaded %.4g J; delivered in %.4g s mean, %.4g s max",
                  t["name"].get<std::string>().c_str(), t["placement"].get<std::string>().c_str(), count(t, "invocations"),
                  count(t, "delivered"), count(t, "lost"), t["energy_j"]["actual"].get<double>(), t["energy_j"]["onboard"].get<double>(),
                  t["energy_j"]["offload"].get<double>(), t["latency_s"]["mean"].get<double>(), t["latency_s"]["max"].get<double>());
      if (shared_channel) std::printf(" (queued %.4g s)", t["queue_wait_s"]["mean"].get<double>());
      std::printf("\n");
    }
  }
  if (shared_channel) {
    const auto& c = r["base_station"]["channel"];
    std::printf("channel    shared: %lld transfers, busy %.4g s (%.1f %% of the run), wait per transfer mean %.4g s, max %.4g s\n",
                static_cast<long long>(c["transfers"].get<std::int64_t>()), c["busy_s"].get<double>(),
                100.0 * c["utilisation"].get<double>(), c["queue_wait_s"]["mean"].get<double>(),
                c["queue_wait_s"]["max"].get<double>());
  }
  std::printf("report     %s\n", result.report_path.c_str());
  std::printf("html      %s\n", (std::filesystem::path(result.report_path).parent_path() / "report.html").c_str());
  if (!result.trace_path.empty()) std::printf("trace      %s\n", result.trace_path.c_str());
}

struct RunArgs {
  ScenarioArgs run_args, render_args, validate_args;
  std::string out_dir;
  bool trace = false, force = false, run_quiet = false, profile = false;
  std::optional<std::string> expect_hash;
  std::optional<int> frames;
  double render_at_s = 0.0;
  std::string render_out, render_robot;
};

}  // namespace

std::vector<RegisteredCommand> add_run_commands(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  auto* run = app.add_subcommand("run", "Run a scenario and write its report");
  add_scenario_options(run, a->run_args);
  run->add_option("--out", a->out_dir, "Output directory (default: the scenario's /outputs/dir, else out/NAME)");
  add_seed_option(run, a->run_args.seed, "Replace the scenario's /seed (an integer in [0, 2^64 - 1])");
  run->add_flag("--force", a->force,
                "Write into an output directory that holds another scenario's results or other files (mite's own output "
                "files there are replaced, other files are left)");
  run->add_flag("--trace", a->trace, "Also write trace.jsonl (every recorded event, one JSON object a line)");
  run->add_flag("--quiet", a->run_quiet, "No progress line on stderr (it appears only on a terminal anyway)");
  run->add_flag("--profile", a->profile,
                "Time each stage of the run (setup, physics, camera, visual odometry, label pass, classifier) by the "
                "wall clock: a table after the summary and \"profile\" in report.json; the results do not change");
  run->add_option("--expect-hash", a->expect_hash,
                  "After the run (outputs written as usual), exit 4 unless its trace hash is HEX, the 16 hex digits "
                  "`mite run` prints, e.g. from tests/golden/ (docs/DETERMINISM.md)")
      ->type_name("HEX");
  run->add_option("--frames", a->frames, "Write the first N frames of every camera as PNG to OUT/frames/ROBOT/")
      ->check(CLI::Range(0, 100000));

  auto* render_cmd = app.add_subcommand("render", "Render one camera frame at a given time, with and without noise");
  add_scenario_options(render_cmd, a->render_args);
  render_cmd->add_option("--at", a->render_at_s, "Simulated time of the frame, in seconds")->required()->check(CLI::NonNegativeNumber);
  render_cmd->add_option("--out", a->render_out, "PNG file for the noisy frame; the noise-free one goes beside it as NAME-clean.png")
      ->required();
  render_cmd->add_option("--robot", a->render_robot, "Robot whose camera renders (default: the first robot with a camera)");
  add_seed_option(render_cmd, a->render_args.seed, "Replace the scenario's /seed (an integer in [0, 2^64 - 1])");

  auto* validate = app.add_subcommand("validate", "Check a scenario without running it; lists every problem");
  add_scenario_options(validate, a->validate_args);

  return {
      {run,
       [a] {
             const std::string expected_hash = a->expect_hash ? expected_trace_hash(*a->expect_hash) : "";
             ScenarioConfig config = load(a->run_args);
             if (a->frames) config.outputs.frames = *a->frames;
             RunOptions options;
             options.out_dir = a->out_dir.empty() ? config.outputs.dir : a->out_dir;
             if (!a->force) refuse_foreign_output_dir(options.out_dir, config.name);
             options.write_trace = a->trace || config.outputs.trace;
             options.profile = a->profile;
             options.interrupt = &stop_requested();
             options.before_commit = [](const std::string& staged_dir) { write_report_html(staged_dir); };
             catch_stop_signals();
             StatusLine progress(a->run_quiet);
             if (progress.shown())
               options.on_progress = [&progress](sim::Time now, sim::Time end) {
                 if (progress.due())
                   progress.show(simulation_progress_text(sim::to_seconds(now), sim::to_seconds(end), progress.elapsed_s()));
               };
             const RunResult result = run_scenario(config, options);
             progress.clear();
             print_summary(result);
             if (result.report.contains("profile")) std::printf("%s", profile_text(result.report["profile"]).c_str());
             if (!expected_hash.empty()) {
               const std::string hash = result.report["trace_hash"].get<std::string>();
               if (hash != expected_hash) {
                 std::fprintf(stderr, "mite: trace hash %s differs from --expect-hash %s (the outputs are written)\n", hash.c_str(),
                              expected_hash.c_str());
                 return kExitResultsDiffer;
               }
               std::printf("expected   trace hash matches --expect-hash\n");
             }
             return kExitOk;
       }},
      {render_cmd,
       [a] {
             ScenarioConfig config = load(a->render_args);
             const sim::Time at = sim::from_seconds(a->render_at_s);
             if (at > config.duration)
               throw InputError({"--at " + std::to_string(a->render_at_s) + ": after the scenario's end (/duration_s = " +
                                 std::to_string(sim::to_seconds(config.duration)) + ")"});
             if (a->render_out.size() < 5 || a->render_out.substr(a->render_out.size() - 4) != ".png")
               throw InputError({"--out " + a->render_out + ": expected a file name ending in .png"});
             RunOptions options;
             options.snapshot = SnapshotRequest{at, a->render_robot, a->render_out};
             const RunResult result = run_scenario(config, options);
             for (const auto& f : result.snapshot_files) std::printf("wrote %s\n", f.c_str());
             return kExitOk;
       }},
      {validate,
       [a] {
             const ScenarioConfig config = load(a->validate_args);
             std::printf("%s: ok (scenario \"%s\", %zu robot%s, %.3f s, sha256 %s)\n", a->validate_args.path.c_str(),
                         config.name.c_str(), config.robots.size(), config.robots.size() == 1 ? "" : "s",
                         sim::to_seconds(config.duration), config.sha256.c_str());
             return kExitOk;
       }},
  };
}

}  // namespace mite::scenarios
