#include "scenarios/report/report_command.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "scenarios/report/report_html.hpp"
#include "scenarios/report/training_view.hpp"

namespace mite::scenarios {

std::vector<RegisteredCommand> add_report_command(CLI::App& app) {
  auto report_dir = std::make_shared<std::string>();
  auto* report = app.add_subcommand("report", "Rebuild a run's report.html from its report.json, CSVs and frames "
                                              "(or a training's training.png from its training.csv)");
  report->add_option("DIR", *report_dir, "Output folder of `mite run` (holds report.json) or of `mite train`")->required();
  return {{report, [report_dir] {
             if (std::filesystem::exists(std::filesystem::path(*report_dir) / "training.csv")) {  // a `mite train` folder
               std::printf("wrote %s\n", write_training_plot(*report_dir).c_str());
               return 0;
             }
             write_report_html(*report_dir);
             std::printf("wrote %s/report.html\n", report_dir->c_str());
             return 0;
           }}};
}

}  // namespace mite::scenarios
