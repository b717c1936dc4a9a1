#pragma once
/// Special values the tests feed to checks, defined once: the tests of a folder are compiled
/// together (unity batches), so each file takes these with a using-declaration instead of
/// defining its own.

#include <limits>
#include <numbers>

namespace totalsim::test {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kPi = std::numbers::pi;

}  // namespace totalsim::test
