// `totalsim sweep SCENARIO.yaml --param key=v1,v2 ... --seeds K --out DIR [--jobs N]
// [--shard I/N] [--set k=v ...]` and `totalsim merge DIR... [--out DIR]`: parameter sweeps,
// resumable and splittable over a cluster (docs/sweeps.md).
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/totalsim/command.hpp"
#include "scenarios/sweep.hpp"

namespace totalsim::app {
namespace {

namespace fs = std::filesystem;

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;

/// First SIGINT/SIGTERM: start no new run, let the runs in flight finish and keep them.
/// Second: the default action (the finished runs are on disk already).
extern "C" void OnStopSignal(int sig) {
  if (g_stop.load()) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_signal = sig;
  g_stop.store(true);
}

struct SweepArgs {
  std::string scenario_file;
  std::vector<std::string> params;
  std::vector<std::string> sets;
  int seeds = 1;
  std::string out_dir;
  int jobs = 0;
  std::optional<std::string> shard;
  bool force = false;
  bool no_plots = false;
  bool quiet = false;
};

int RunSweepCommand(const SweepArgs& args) {
  using namespace totalsim::scenarios;
  SweepOptions options;
  options.scenario_file = args.scenario_file;
  options.sets = args.sets;
  options.seeds = args.seeds;
  options.out_dir = args.out_dir;
  options.jobs = args.jobs;
  options.force = args.force;
  options.plots = !args.no_plots;
  options.stop = &g_stop;
  try {
    for (const std::string& p : args.params) options.params.push_back(ParseSweepParam(p));
    if (args.shard) options.shard = ParseShard(*args.shard);
  } catch (const SweepError& e) {
    std::cerr << "totalsim sweep: error: " << e.what() << "\n";
    return kExitUsage;
  }
  if (!args.quiet) {
    options.on_run_done = [](const SweepProgress& p) {
      std::fprintf(stderr, "sweep: run %lld %s (%lld/%lld)\n", static_cast<long long>(p.run_id),
                   p.pass ? "PASS" : "FAIL", static_cast<long long>(p.done),
                   static_cast<long long>(p.todo));
    };
  }

  struct sigaction action = {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  struct sigaction old_int = {}, old_term = {};
  sigaction(SIGINT, &action, &old_int);
  sigaction(SIGTERM, &action, &old_term);
  SweepResult result;
  try {
    result = RunSweep(options);
  } catch (const std::exception& e) {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
    std::cerr << "totalsim sweep: error: " << e.what() << "\n";
    return kExitUsage;
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);

  const std::string shard_text = args.shard ? " of shard " + *args.shard : "";
  if (result.interrupted) {
    std::fprintf(stderr,
                 "totalsim sweep: interrupted: %lld of %lld runs%s finished and kept in %s/runs; "
                 "run the same command again to resume\n",
                 static_cast<long long>(result.skipped + result.ran),
                 static_cast<long long>(result.owned), shard_text.c_str(), args.out_dir.c_str());
    return g_signal != 0 ? 128 + g_signal : kExitCheckFailed;
  }
  if (!args.quiet) {
    std::printf("sweep: %lld runs%s (%lld already done, %lld run now) in %.2f s\n",
                static_cast<long long>(result.owned), shard_text.c_str(),
                static_cast<long long>(result.skipped), static_cast<long long>(result.ran),
                result.wall_time_s);
    if (result.tables_written) {
      std::printf("  wrote %s/results.csv, summary.csv, timing.csv%s\n", args.out_dir.c_str(),
                  result.plot_note.empty() ? ", plots/*.png" : "");
    } else if (args.shard) {
      std::printf("  when every shard is done: totalsim merge %s\n", args.out_dir.c_str());
    }
  }
  if (result.tables_written && !result.plot_note.empty() && options.plots)
    std::fprintf(stderr, "totalsim sweep: note: %s\n", result.plot_note.c_str());
  return kExitOk;
}

struct MergeArgs {
  std::vector<std::string> dirs;
  std::optional<std::string> out_dir;
  bool no_plots = false;
  bool quiet = false;
};

int RunMergeCommand(const MergeArgs& args) {
  using namespace totalsim::scenarios;
  std::vector<fs::path> dirs(args.dirs.begin(), args.dirs.end());
  const fs::path out = args.out_dir ? fs::path(*args.out_dir) : dirs.front();
  MergeResult result;
  try {
    result = MergeSweeps(dirs, out, !args.no_plots);
  } catch (const std::exception& e) {
    std::cerr << "totalsim merge: error: " << e.what() << "\n";
    return kExitUsage;
  }
  if (!result.missing.empty()) {
    std::cerr << "totalsim merge: " << result.missing.size() << " of " << result.total
              << " runs missing, nothing written; missing run ids: "
              << FormatIdRanges(result.missing) << "\n";
    return kExitCheckFailed;
  }
  if (!args.quiet) {
    std::printf(
        "merge: %lld runs from %zu director%s; wrote %s/results.csv, summary.csv, "
        "timing.csv%s\n",
        static_cast<long long>(result.found), dirs.size(), dirs.size() == 1 ? "y" : "ies",
        out.string().c_str(), result.plot_note.empty() ? ", plots/*.png" : "");
  }
  if (!result.plot_note.empty() && !args.no_plots)
    std::fprintf(stderr, "totalsim merge: note: %s\n", result.plot_note.c_str());
  return kExitOk;
}

}  // namespace

Command AddSweepCommand(CLI::App& root) {
  auto args = std::make_shared<SweepArgs>();
  Command command;
  command.app = root.add_subcommand(
      "sweep",
      "Run a scenario over the Cartesian product of --param values times --seeds seeds, in "
      "parallel and headless; writes DIR/runs/<id>.json per run, then DIR/results.csv, "
      "summary.csv, timing.csv and plots/. Resumable: rerun the same command after an "
      "interruption. Exit 0 when done, 2 on bad input, 128+signal when interrupted.");
  CLI::App& app = *command.app;
  app.add_option("scenario", args->scenario_file, "Scenario YAML file (see scenarios/README.md)")
      ->required();
  app.add_option("--param,-p", args->params,
                 "KEY=V1,V2,... : a swept --set key and its YAML values; commas inside [] or {} "
                 "do not split; use | to separate instead: 'controller.waypoints=[[0,0],[1,0]]|"
                 "[[0,0],[0,1]]'. Repeatable; the first varies slowest")
      ->allow_extra_args(false);
  app.add_option("--seeds", args->seeds,
                 "K seeds per combination: the scenario's seed: (default 1, or --set seed=B) "
                 "plus 0..K-1")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--out,-o", args->out_dir, "Sweep directory (created; resumed if it exists)")
      ->required();
  app.add_option("--jobs,-j", args->jobs, "Concurrent runs (threads); default: hardware threads")
      ->check(CLI::Range(1, 4096));
  app.add_option("--shard", args->shard,
                 "I/N: run only part I of N (1-based; runs with run_id % N == I-1); the tables "
                 "are then written by `totalsim merge`");
  app.add_option("--set", args->sets, "Overrides one key of every run, as in `totalsim run`")
      ->allow_extra_args(false);
  app.add_flag("--force", args->force,
               "Replace a different sweep found in DIR (deletes its runs) instead of failing");
  app.add_flag("--no-plots", args->no_plots, "Do not write plots/");
  app.add_flag("--quiet,-q", args->quiet, "Print nothing but errors");
  command.run = [args] { return RunSweepCommand(*args); };
  return command;
}

Command AddMergeCommand(CLI::App& root) {
  auto args = std::make_shared<MergeArgs>();
  Command command;
  command.app = root.add_subcommand(
      "merge",
      "Join the shards of a sweep (directories sharing one sweep.json definition) and write "
      "results.csv, summary.csv, timing.csv and plots/ as the unsharded sweep would. Exit 0 when "
      "complete, 1 when runs are missing (listed), 2 on mismatched or duplicate runs.");
  CLI::App& app = *command.app;
  app.add_option("dirs", args->dirs, "Sweep directories")->required();
  app.add_option("--out,-o", args->out_dir, "Where to write the tables; default: the first DIR");
  app.add_flag("--no-plots", args->no_plots, "Do not write plots/");
  app.add_flag("--quiet,-q", args->quiet, "Print nothing but errors");
  command.run = [args] { return RunMergeCommand(*args); };
  return command;
}

}  // namespace totalsim::app
