#pragma once
/// A small canonical world for the sim/ and robot/ tests: a 14 m x 14 m arena (room for a 5 m
/// straight run) with three beacons near the walls.

#include <vector>

#include "sim/world.hpp"
#include "sim/world_config.hpp"

namespace totalsim::sim::testing {

inline ArenaConfig LargeArena() {
  ArenaConfig arena;
  arena.size_m = {14.0, 14.0};
  return arena;
}

inline std::vector<BeaconConfig> ThreeBeacons() {
  std::vector<BeaconConfig> beacons(3);
  const Eigen::Vector2d positions[3] = {{6.5, 0.0}, {-6.0, 6.0}, {-6.0, -6.0}};
  for (int i = 0; i < 3; ++i) {
    beacons[i].id = 10 + i;
    beacons[i].p_W = positions[i];
  }
  return beacons;
}

}  // namespace totalsim::sim::testing
