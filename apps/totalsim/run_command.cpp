// Placeholder until the simulator lands (issue 3): `totalsim run` is registered so that the
// command table is complete, and says plainly that it is not built yet.
#include <iostream>

#include "apps/totalsim/command.hpp"

namespace totalsim::app {

Command AddRunCommand(CLI::App& root) {
  Command command;
  command.app = root.add_subcommand("run", "Run a scenario (NOT YET IMPLEMENTED: simulator pending)");
  command.app->allow_extras();
  command.run = [] {
    std::cerr << "totalsim run: not implemented yet (the simulator has not landed)\n";
    return kExitUsage;
  };
  return command;
}

}  // namespace totalsim::app
