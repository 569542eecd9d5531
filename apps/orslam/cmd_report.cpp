// orslam report: one HTML page of an orslam run's results and figures (report/run_report.h).
#include <fmt/format.h>

#include "command.h"
#include "report/run_report.h"

namespace orslam::cli {
namespace {

struct ReportArgs {
  std::string run, rig;
};

const CommandRegistration kReport{
    "report", "Write an HTML page of an orslam run: its figures beside the paper's, plots and masks (RUN/report.html)",
    [](CLI::App& sub) {
      auto args = std::make_shared<ReportArgs>();
      sub.add_option("--run", args->run, "the output folder of orslam run")->required();
      sub.add_option("--rig", args->rig, "the run's sequence (default: the one its metrics.json names)");
      return [args]() {
        const report::ReportResult r = report::write_run_report(args->run, args->rig);
        for (const std::string& note : r.left_out) fmt::print(stderr, "report: left out {}\n", note);
        fmt::print("report: {}\n", r.html.string());
        return 0;
      };
    }};

}  // namespace
}  // namespace orslam::cli
