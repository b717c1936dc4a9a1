#pragma once
/// Finding the external programs the commands run (gnuplot, ffmpeg): one rule for all of them.

#include <optional>
#include <string>

namespace totalsim::scenarios {

/// The path of the executable regular file `name` in the first directory of PATH that has one,
/// as a shell finds it (an empty PATH entry is the current directory); nullopt when PATH is
/// unset or no directory has it.
std::optional<std::string> FindOnPath(const std::string& name);

}  // namespace totalsim::scenarios
