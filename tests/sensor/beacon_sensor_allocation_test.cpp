// Its own binary: it replaces the global operator new to count allocations.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "sensor/beacon_sensor.hpp"
#include "sim/test_scene.hpp"
#include "sim/world.hpp"

namespace {
std::atomic<long> g_allocations{0};
// Out of line, so that GCC does not pair an inlined free() with a new-expression and warn
// (-Wmismatched-new-delete) about the replacement operators themselves.
[[gnu::noinline]] void Release(void* p) noexcept { std::free(p); }
}  // namespace

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { Release(p); }
void operator delete(void* p, std::size_t) noexcept { Release(p); }

namespace totalsim::sensor {
namespace {

TEST(BeaconSensorAllocationTest, UpdateDoesNotAllocateOnceWarm) {
  const sim::World world(sim::PhysicsParams{}, sim::testing::LargeArena(),
                         sim::testing::ThreeBeacons());
  SensorParams params;
  params.miss_probability = 0.1;
  BeaconSensor sensor(params, 1);
  const Pose2 X_WB{Eigen::Vector2d(0.5, 1.0), 0.3};
  // One revolution to warm up (the first Update validates against the beacons).
  int k = 0;
  for (; k <= 100; ++k) sensor.Update(world, k * 0.001, X_WB);
  const long before = g_allocations.load();
  ASSERT_GT(before, 0);  // the counting operator new is in effect (the World allocated)
  std::size_t detections = 0;
  for (; k <= 2100; ++k) detections += sensor.Update(world, k * 0.001, X_WB).size();
  const long after = g_allocations.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_GT(detections, 50u);  // the loop did see beacons: 20 revolutions, 3 beacons
}

}  // namespace
}  // namespace totalsim::sensor
