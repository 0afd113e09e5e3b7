// Time of ObstacleMemory::integrate() on 683-ray scans, per call: p50 / p99 / max. Two cases: a
// wall and poles seen from a base turning and driving (the common case), and random clutter
// (every ray a point of its own, the memory full: the worst case for the loops).
// Usage: bench_obstacle_memory [calls]   (a benchmark, not a test: prints, asserts nothing)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "obstacle_test_util.hpp"
#include "orbit/fw/obstacle_memory.hpp"

namespace {

using namespace orbit;

void report(const char* name, std::vector<double>& us) {
  std::sort(us.begin(), us.end());
  const auto at = [&](double q) {
    return us[std::min(us.size() - 1,
                       static_cast<std::size_t>(q * static_cast<double>(us.size())))];
  };
  std::printf("%-8s calls %zu  p50 %.1f us  p99 %.1f us  max %.1f us\n", name, us.size(), at(0.50),
              at(0.99), us.back());
}

}  // namespace

int main(int argc, char** argv) {
  const int calls = argc > 1 ? std::max(10, std::atoi(argv[1])) : 2000;
  const control::RobotModel& model = fw::test::model();

  sim::Scene scene;
  if (scene.set_cube({{2.5, 0.0, 1.0}, 2.0, 0.0}) != sim::SceneResult::ok) {
    return 1;
  }
  for (int i = 0; i < 8; ++i) {
    if (scene.add_cylinder({-1.0 + 0.3 * i, (i % 2 ? 0.9 : -0.9), 0.05, sim::kInfiniteHeight}) !=
        sim::SceneResult::ok) {
      return 1;
    }
  }
  constexpr int kDistinct = 200;  // scans made beforehand, cycled
  std::vector<hal::RangeReading> scene_scans;
  std::vector<hal::RangeReading> clutter_scans;
  std::vector<control::BasePose> poses;
  sim::Rng rng(3);
  for (int k = 0; k < kDistinct; ++k) {
    poses.push_back({0.002 * k, 0.0, fw::test::deg(3.0 * k)});
    scene_scans.push_back(fw::test::scan_scene(scene, poses.back(), 0));
    hal::RangeReading c = fw::test::empty_scan(0);
    for (int i = 0; i < c.count; ++i) {
      c.rays[static_cast<std::size_t>(i)].range = 0.05 + 2.5 * rng.uniform01();
      c.rays[static_cast<std::size_t>(i)].valid = true;
    }
    clutter_scans.push_back(c);
  }
  for (auto* set : {&scene_scans, &clutter_scans}) {
    auto mem = std::make_unique<fw::ObstacleMemory>();
    std::vector<double> us;
    us.reserve(static_cast<std::size_t>(calls));
    for (int k = 0; k < calls; ++k) {
      hal::RangeReading& s = (*set)[static_cast<std::size_t>(k % kDistinct)];
      s.stamp_ns = k * fw::test::kScanPeriodNs;
      const auto t0 = std::chrono::steady_clock::now();
      mem->integrate(s, model, poses[static_cast<std::size_t>(k % kDistinct)]);
      const auto t1 = std::chrono::steady_clock::now();
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    report(set == &scene_scans ? "scene" : "clutter", us);
  }
  return 0;
}
