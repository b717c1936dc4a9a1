#pragma once
/// A demonstration frame with the layout of scenarios/square_loop.yaml (4 m x 4 m arena,
/// beacons on the unit circle at 90, 210 and 330 degrees, a 2 m square driven counter-
/// clockwise): the pictures in docs/images, the benchmark and the tests use it.

#include "render/scene.hpp"

namespace totalsim::render {

/// The square-loop scene: arena, three beacons, default robot shape, one obstacle of each
/// kind in a corner.
SceneDescription SquareLoopScene();

/// A frame of the square loop at time_s (0 to 40 s, one lap every 40 s at 0.2 m/s): truth
/// along the square, an estimate with small deterministic errors, a drifting odometry,
/// a sensor ray, a few rejected fixes and error figures.
FrameState SquareLoopFrame(double time_s = 36.0);

}  // namespace totalsim::render
