// `totalsim run SCENARIO.yaml --out DIR [--seed N] [--set key.path=value ...]`: loads a
// scenario, simulates it and writes the run directory (see scenarios/README.md).
#include <unistd.h>

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/totalsim/command.hpp"
#include "scenarios/run_output.hpp"
#include "scenarios/runner.hpp"
#include "scenarios/scenario_loader.hpp"

namespace totalsim::app {
namespace {

struct RunArgs {
  std::string scenario_file;
  std::string out_dir;
  std::optional<std::string> seed;
  std::vector<std::string> overrides;
  bool quiet = false;
  bool progress = false;
  bool no_progress = false;
};

int Run(const RunArgs& args) {
  using namespace totalsim::scenarios;
  Scenario scenario;
  try {
    std::vector<Override> overrides;
    for (const std::string& assignment : args.overrides) {
      overrides.push_back(ParseOverride(assignment));
    }
    scenario = LoadScenarioFile(args.scenario_file, overrides);
  } catch (const ScenarioError& e) {
    std::cerr << "totalsim run: error: " << e.what() << "\n";
    return kExitUsage;
  }
  if (args.seed) {
    const std::string& text = *args.seed;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), scenario.seed);
    if (ec != std::errc() || end != text.data() + text.size()) {
      std::cerr << "totalsim run: error: --seed " << text
                << ": expected an integer in [0, 18446744073709551615]\n";
      return kExitUsage;
    }
  }

  RunOptions options;
  options.out_dir = args.out_dir;
  options.scenario_file = args.scenario_file;
  const bool terminal = ::isatty(::fileno(stderr)) != 0;
  options.progress = !args.quiet && !args.no_progress && (args.progress || terminal);

  RunSummary summary;
  try {
    summary = RunScenario(scenario, options);
  } catch (const OutputError& e) {
    std::cerr << "totalsim run: error: " << e.what() << "\n";
    return kExitUsage;
  }

  if (!args.quiet) {
    std::printf(
        "%s: %s  position_rmse_m %.4g  heading_rmse_deg %.4g  final_waypoint_error_m %.4g"
        "  real_time_factor %.0fx\n",
        summary.scenario.c_str(), summary.pass ? "PASS" : "FAIL", summary.estimate.position_rmse_m,
        summary.estimate.heading_rmse_deg, summary.final_waypoint_error_m,
        summary.real_time_factor);
    for (const std::string& failure : summary.failures)
      std::printf("  failed: %s\n", failure.c_str());
    std::printf("  wrote %s\n", args.out_dir.c_str());
  }
  return summary.pass ? kExitOk : kExitCheckFailed;
}

}  // namespace

Command AddRunCommand(CLI::App& root) {
  auto args = std::make_shared<RunArgs>();
  Command command;
  command.app = root.add_subcommand(
      "run",
      "Simulate a scenario and write DIR/trajectory.csv, true.tum, estimate.tum, odometry.tum and "
      "summary.json. Exit 0 when the scenario's expect: criteria hold, 1 when one fails, 2 on bad "
      "input.");
  CLI::App& app = *command.app;
  app.add_option("scenario", args->scenario_file, "Scenario YAML file (see scenarios/README.md)")
      ->required();
  app.add_option("--out,-o", args->out_dir, "Run directory to write (created with its parents)")
      ->required();
  app.add_option("--seed", args->seed, "Overrides the scenario's seed: key");
  app.add_option("--set", args->overrides,
                 "Overrides one key before validation, value parsed as YAML: "
                 "--set robot.encoder_ticks_per_rev=512 --set controller.waypoints=[[0,0],[1,1]]")
      ->allow_extra_args(false);
  app.add_flag("--quiet,-q", args->quiet, "Print nothing on success, no progress bar");
  const auto progress = app.add_flag("--progress", args->progress,
                                     "Show the progress bar even when stderr is not a terminal");
  app.add_flag("--no-progress", args->no_progress, "Never show the progress bar")
      ->excludes(progress);
  command.run = [args] { return Run(*args); };
  return command;
}

}  // namespace totalsim::app
