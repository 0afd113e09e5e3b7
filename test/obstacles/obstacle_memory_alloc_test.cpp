// No heap in ObstacleMemory::integrate() / nearest() (DESIGN §3): its own executable, since
// orbit_test_alloc replaces the allocator of the whole program.
#include <gtest/gtest.h>

#include <array>
#include <string_view>
#include <vector>

#include "obstacle_test_util.hpp"
#include "orbit/fw/obstacle_memory.hpp"
#include "orbit/test/allocation_counter.hpp"

namespace orbit::fw {
namespace {

TEST(ObstacleMemoryAllocation, IntegrateAndNearestAllocateNothing) {
  ASSERT_NE(std::string_view(orbit::test::allocation_counting_mechanism()), "none");
  sim::Scene scene;
  ASSERT_EQ(scene.set_cube({{2.5, 0.0, 1.0}, 2.0, 0.0}), sim::SceneResult::ok);
  ASSERT_EQ(scene.add_cylinder({0.8, 0.5, 0.05, sim::kInfiniteHeight}), sim::SceneResult::ok);
  // Scans and poses made beforehand: only the memory's calls run under the counter.
  std::vector<hal::RangeReading> scans;
  std::vector<control::BasePose> poses;
  for (int k = 0; k < 40; ++k) {
    poses.push_back({0.01 * k, 0.0, test::deg(9.0 * k)});
    scans.push_back(test::scan_scene(scene, poses.back(), k * test::kScanPeriodNs));
  }
  const control::RobotModel& model = test::model();
  auto mem = std::make_unique<ObstacleMemory>();
  std::array<control::CircleObstacle, control::kMaxObstacles> out{};
  int reported = 0;
  long allocations = 0;
  {
    orbit::test::AllocationCounter counter;
    for (std::size_t k = 0; k < scans.size(); ++k) {
      mem->integrate(scans[k], model, poses[k]);
      reported += mem->nearest(out, poses[k]);
    }
    mem->expire(100 * test::kScanPeriodNs);
    mem->clear();
    allocations = counter.allocations() + counter.deallocations();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(reported, 0);  // the calls did real work
}

}  // namespace
}  // namespace orbit::fw
