#pragma once
/// Each `totalsim` subcommand lives in its own <name>_command.cpp and registers itself on the
/// root CLI11 app through one Add<Name>Command function, declared here.
///
/// Exit statuses shared by every subcommand: 0 success, 1 the job ran but a check failed
/// (a row was invalid, an expectation was not met), 2 usage error or bad input.

#include <CLI/CLI.hpp>
#include <functional>

namespace totalsim::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitCheckFailed = 1;
inline constexpr int kExitUsage = 2;

/// A registered subcommand: its CLI11 node, and what to do when it was chosen.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command AddTriangulateCommand(CLI::App& root);
Command AddRunCommand(CLI::App& root);
Command AddErrormapCommand(CLI::App& root);
Command AddRenderCommand(CLI::App& root);
Command AddSweepCommand(CLI::App& root);
Command AddMergeCommand(CLI::App& root);

}  // namespace totalsim::app
