// fw::ObstacleMemory against scans ray-cast in the simulator's scene: where the clusters land,
// that they are conservative for the footprint row, what is remembered behind the base, what free
// space clears, bad rays, capacity and determinism.
#include "orbit/fw/obstacle_memory.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "obstacle_test_util.hpp"

namespace orbit::fw {
namespace {

using test::deg;
using test::hit_point;
using test::kScanPeriodNs;
using test::kStep;
using test::model;
using test::scan_scene;
using test::true_distance;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<control::CircleObstacle> reported(const ObstacleMemory& m,
                                              const control::BasePose& pose) {
  std::array<control::CircleObstacle, control::kMaxObstacles> out{};
  const int n = m.nearest(out, pose);
  return {out.begin(), out.begin() + n};
}

// The smallest footprint distance over the reported circles that lie on the given cylinder
// (centre within its radius + the circle's own radius + tol); +inf if none.
double distance_of_circles_on(const std::vector<control::CircleObstacle>& obs,
                              const control::BasePose& pose, const Eigen::Vector2d& c, double r,
                              double tol = 0.02) {
  double best = kInf;
  for (const auto& o : obs) {
    if ((o.p_w - c).norm() <= r + o.radius + tol) {
      best = std::min(best, footprint_distance(model(), pose, o));
    }
  }
  return best;
}

sim::Scene wall_and_pole(const Eigen::Vector2d& pole, double pole_r) {
  sim::Scene s;
  // A cube of edge 2 m centred at x = 2.5: its face x = 1.5, |y| <= 1 is a wall in front.
  EXPECT_EQ(s.set_cube({{2.5, 0.0, 1.0}, 2.0, 0.0}), sim::SceneResult::ok);
  EXPECT_EQ(s.add_cylinder({pole.x(), pole.y(), pole_r, sim::kInfiniteHeight}),
            sim::SceneResult::ok);
  return s;
}

TEST(ObstacleMemoryConfig, DefaultsValidAndEachBadKeyNamed) {
  EXPECT_EQ(ObstacleMemoryConfig{}.validate(), "");
  const auto starts = [](std::string_view msg, std::string_view key) {
    return msg.substr(0, key.size()) == key;
  };
  ObstacleMemoryConfig c;
  c.max_points = 0;
  EXPECT_TRUE(starts(c.validate(), "max_points:"));
  c.max_points = control::kMaxObstacles + 1;
  EXPECT_TRUE(starts(c.validate(), "max_points:"));
  c = {};
  c.cluster_radius = kNaN;
  EXPECT_TRUE(starts(c.validate(), "cluster_radius:"));
  c = {};
  c.max_radius = -0.01;
  EXPECT_TRUE(starts(c.validate(), "max_radius:"));
  c = {};
  c.memory_time = kInf;
  EXPECT_TRUE(starts(c.validate(), "memory_time:"));
  c = {};
  c.clear_margin = -1.0;
  EXPECT_TRUE(starts(c.validate(), "clear_margin:"));
  c = {};
  c.max_distance = 0.0;
  EXPECT_TRUE(starts(c.validate(), "max_distance:"));
}

TEST(ObstacleMemory, WallAndPoleClustersWhereTheyAreAndConservative) {
  const Eigen::Vector2d pole(0.8, 0.5);
  constexpr double kPoleR = 0.05;
  const sim::Scene scene = wall_and_pole(pole, kPoleR);
  const control::BasePose pose{0.0, 0.0, 0.0};
  const hal::RangeReading scan = scan_scene(scene, pose, 0);

  ObstacleMemoryConfig cfg;
  cfg.max_points = control::kMaxObstacles;
  ObstacleMemory mem(cfg);
  mem.integrate(scan, model(), pose);
  const auto obs = reported(mem, pose);
  ASSERT_GT(obs.size(), 1u);
  EXPECT_LE(obs.size(), static_cast<std::size_t>(cfg.max_points));
  EXPECT_EQ(mem.counters().dropped_capacity, 0u);

  // Every circle lies on a real surface: its centre within its radius of the wall face or the
  // pole, and no larger than max_radius plus the ray-gap widening at the scanner's range.
  const double max_r = cfg.max_radius + 0.5 * scan.max_range * kStep;
  for (const auto& o : obs) {
    const double to_wall = std::abs(o.p_w.x() - 1.5);
    const double to_pole = std::abs((o.p_w - pole).norm() - kPoleR);
    EXPECT_LE(std::min(to_wall, to_pole), o.radius + 1e-9) << o.p_w.transpose();
    EXPECT_LE(o.radius, max_r);
    EXPECT_LE(std::abs(o.p_w.y()), 1.0 + o.radius + 1e-9);
  }
  // Every scan point within max_distance is covered by a circle (nothing was lost), which makes
  // each circle's footprint distance a lower bound of its points'.
  int points = 0;
  for (int i = 0; i < scan.count; ++i) {
    if (!scan.rays[static_cast<std::size_t>(i)].valid) {
      continue;
    }
    const Eigen::Vector2d p = hit_point(scan, i, pose);
    if (true_distance(pose, p, 0.0) > cfg.max_distance) {
      continue;
    }
    ++points;
    const bool covered = std::any_of(obs.begin(), obs.end(), [&](const auto& o) {
      return (p - o.p_w).norm() <= o.radius + 1e-9;
    });
    EXPECT_TRUE(covered) << "ray " << i << " at " << p.transpose();
  }
  EXPECT_GT(points, 200);
  EXPECT_EQ(mem.counters().points_in, static_cast<std::uint64_t>(points));

  // Conservative, and not grossly so: within two covering radii of the truth.
  const double d_pole_true = true_distance(pose, pole, kPoleR);
  const double d_pole = distance_of_circles_on(obs, pose, pole, kPoleR);
  EXPECT_LE(d_pole, d_pole_true);
  EXPECT_GE(d_pole, d_pole_true - 2.0 * max_r);
  const double d_wall_true = 1.5 - 0.5 * model().footprint.length;
  double d_wall = kInf;
  for (const auto& o : obs) {
    if (std::abs(o.p_w.x() - 1.5) <= o.radius + 1e-9) {
      d_wall = std::min(d_wall, footprint_distance(model(), pose, o));
    }
  }
  EXPECT_LE(d_wall, d_wall_true);
  EXPECT_GE(d_wall, d_wall_true - 2.0 * max_r);
  // The pole is the nearest obstacle and comes first.
  EXPECT_LE((obs.front().p_w - pole).norm(), kPoleR + obs.front().radius + 1e-9);
}

TEST(ObstacleMemory, DefaultCapacityKeepsTheNearest) {
  const Eigen::Vector2d pole(0.8, 0.5);
  const sim::Scene scene = wall_and_pole(pole, 0.05);
  const control::BasePose pose{0.0, 0.0, 0.0};
  ObstacleMemoryConfig cfg;
  cfg.max_points = 8;
  ObstacleMemory mem(cfg);
  mem.integrate(scan_scene(scene, pose, 0), model(), pose);
  const auto obs = reported(mem, pose);
  EXPECT_EQ(obs.size(), 8u);
  EXPECT_GT(mem.counters().dropped_capacity, 0u);
  EXPECT_LE(distance_of_circles_on(obs, pose, pole, 0.05), true_distance(pose, pole, 0.05));
  // Sorted by footprint distance, and of the wall only the middle (nearest) part is left.
  for (std::size_t i = 1; i < obs.size(); ++i) {
    EXPECT_LE(footprint_distance(model(), pose, obs[i - 1]),
              footprint_distance(model(), pose, obs[i]));
  }
  for (const auto& o : obs) {
    if (std::abs(o.p_w.x() - 1.5) <= o.radius + 1e-9) {
      EXPECT_LT(std::abs(o.p_w.y()), 0.5);
    }
  }
  std::array<control::CircleObstacle, 3> small{};
  EXPECT_EQ(mem.nearest(small, pose), 3);
  EXPECT_EQ(small[0].p_w, obs[0].p_w);
  EXPECT_EQ(small[2].radius, obs[2].radius);
}

// One return alone: a circle at the hit point, as wide as half the gap to the next rays there
// (the surface the scan could not see), or a bare point without the widening.
TEST(ObstacleMemory, SingleReturnWidenedByHalfTheRayGap) {
  const control::BasePose pose{1.0, 2.0, deg(90)};
  hal::RangeReading s = test::empty_scan(0);
  constexpr int kMid = test::kRays / 2;  // azimuth 0: straight ahead of the laser
  s.rays[kMid].valid = true;
  s.rays[kMid].range = 1.5;
  const Eigen::Vector2d expect = hit_point(s, kMid, pose);
  EXPECT_NEAR(expect.x(), 1.0, 1e-12);  // 0.3 m mount + 1.5 m ahead, turned to +y
  EXPECT_NEAR(expect.y(), 2.0 + model().base_to_laser.translation().x() + 1.5, 1e-12);
  for (const bool widen : {true, false}) {
    ObstacleMemoryConfig cfg;
    cfg.widen_by_ray_gap = widen;
    ObstacleMemory mem(cfg);
    mem.integrate(s, model(), pose);
    const auto obs = reported(mem, pose);
    ASSERT_EQ(obs.size(), 1u);
    EXPECT_NEAR((obs[0].p_w - expect).norm(), 0.0, 1e-12);
    EXPECT_NEAR(obs[0].radius, widen ? 0.5 * 1.5 * kStep : 0.0, 1e-12);
  }
}

// Rotating in place turns the pole out of the field of view: it stays reported, conservatively,
// until memory_time after the last scan that saw it, then expires.
TEST(ObstacleMemory, PoleBehindTheBaseRememberedUntilMemoryTime) {
  const Eigen::Vector2d pole(0.8, 0.3);
  constexpr double kPoleR = 0.04;
  sim::Scene scene;
  ASSERT_EQ(scene.add_cylinder({pole.x(), pole.y(), kPoleR, sim::kInfiniteHeight}),
            sim::SceneResult::ok);
  ObstacleMemoryConfig cfg;
  cfg.memory_time = 2.0;
  ObstacleMemory mem(cfg);

  std::int64_t t = 0;
  std::int64_t last_seen = -1;
  control::BasePose pose{0.0, 0.0, 0.0};
  const auto step = [&](double theta) {
    pose.theta = theta;
    const hal::RangeReading s = scan_scene(scene, pose, t);
    for (int i = 0; i < s.count; ++i) {
      if (s.rays[static_cast<std::size_t>(i)].valid) {
        last_seen = t;  // only the pole is there to be hit
      }
    }
    mem.integrate(s, model(), pose);
    t += kScanPeriodNs;
  };
  // 180 degrees in 18 scans (10 degrees per scan, 1.8 s).
  for (int k = 0; k <= 18; ++k) {
    step(deg(10.0 * k));
    const auto obs = reported(mem, pose);
    ASSERT_FALSE(obs.empty()) << "scan " << k;
    EXPECT_LE(distance_of_circles_on(obs, pose, pole, kPoleR), true_distance(pose, pole, kPoleR))
        << "scan " << k;
  }
  ASSERT_GE(last_seen, 0);
  ASSERT_LT(last_seen, t - kScanPeriodNs) << "the pole never left the field of view";
  // Keep scanning, turned away: reported until memory_time after last_seen, gone after.
  const std::int64_t limit = last_seen + static_cast<std::int64_t>(cfg.memory_time * 1e9);
  while (t <= limit) {
    step(deg(180.0));
    const auto obs = reported(mem, pose);
    ASSERT_FALSE(obs.empty()) << "t = " << t;
    for (const auto& o : obs) {  // all of it on the pole
      EXPECT_LE(std::abs((o.p_w - pole).norm() - kPoleR), o.radius + 1e-9);
    }
    const double d = distance_of_circles_on(obs, pose, pole, kPoleR);
    const double d_true = true_distance(pose, pole, kPoleR);
    EXPECT_LE(d, d_true);
    EXPECT_GE(d, d_true - 0.15);
  }
  const std::uint64_t expired_before = mem.counters().expired;
  const auto remembered = static_cast<std::uint64_t>(mem.size());
  step(deg(180.0));
  EXPECT_TRUE(reported(mem, pose).empty());
  EXPECT_EQ(mem.counters().expired, expired_before + remembered);
  EXPECT_EQ(mem.counters().cleared_free_space, 0u);
}

TEST(ObstacleMemory, ExpireWithoutScans) {
  sim::Scene scene;
  ASSERT_EQ(scene.add_cylinder({1.0, 0.0, 0.05, sim::kInfiniteHeight}), sim::SceneResult::ok);
  ObstacleMemory mem;  // memory_time 10 s
  const control::BasePose pose{};
  mem.integrate(scan_scene(scene, pose, 1'000'000'000), model(), pose);
  const int n = mem.size();
  ASSERT_GE(n, 1);
  mem.expire(11'000'000'000);
  EXPECT_EQ(mem.size(), n);
  mem.expire(11'000'000'001);
  EXPECT_EQ(mem.size(), 0);
  EXPECT_EQ(mem.counters().expired, static_cast<std::uint64_t>(n));
}

// The pole is taken away in view: the next scan sees the wall through where it was.
TEST(ObstacleMemory, RemovedObstacleClearedByFreeSpace) {
  const Eigen::Vector2d pole(1.0, 0.1);
  const control::BasePose pose{0.0, 0.0, 0.0};
  ObstacleMemory mem;
  mem.integrate(scan_scene(wall_and_pole(pole, 0.05), pose, 0), model(), pose);
  ASSERT_LT(distance_of_circles_on(reported(mem, pose), pose, pole, 0.05), kInf);

  sim::Scene wall_only;
  ASSERT_EQ(wall_only.set_cube({{2.5, 0.0, 1.0}, 2.0, 0.0}), sim::SceneResult::ok);
  mem.integrate(scan_scene(wall_only, pose, kScanPeriodNs), model(), pose);
  const auto obs = reported(mem, pose);
  EXPECT_EQ(distance_of_circles_on(obs, pose, pole, 0.05, 0.0), kInf);
  EXPECT_GE(mem.counters().cleared_free_space, 1u);
  // The wall behind it is still there, and the wall's circles were not cleared.
  for (const auto& o : obs) {
    EXPECT_LE(std::abs(o.p_w.x() - 1.5), o.radius + 1e-9);
  }
  EXPECT_FALSE(obs.empty());
}

// Rays that do not come in increasing azimuth cannot be looked up by bearing: such a scan adds
// points but clears nothing (and says so).
TEST(ObstacleMemory, UnorderedScanDoesNotClear) {
  const Eigen::Vector2d pole(1.0, 0.1);
  const control::BasePose pose{0.0, 0.0, 0.0};
  ObstacleMemory mem;
  mem.integrate(scan_scene(wall_and_pole(pole, 0.05), pose, 0), model(), pose);
  sim::Scene wall_only;
  ASSERT_EQ(wall_only.set_cube({{2.5, 0.0, 1.0}, 2.0, 0.0}), sim::SceneResult::ok);
  hal::RangeReading s = scan_scene(wall_only, pose, kScanPeriodNs);
  std::reverse(s.rays.begin(), s.rays.begin() + s.count);
  mem.integrate(s, model(), pose);
  EXPECT_LT(distance_of_circles_on(reported(mem, pose), pose, pole, 0.05), kInf);
  EXPECT_EQ(mem.counters().cleared_free_space, 0u);
  EXPECT_EQ(mem.counters().unordered_scans, 1u);
}

// Driven away from: beyond max_distance a remembered obstacle no longer matters.
TEST(ObstacleMemory, FarObstaclesDropped) {
  sim::Scene scene;
  ASSERT_EQ(scene.add_cylinder({1.0, 0.0, 0.05, sim::kInfiniteHeight}), sim::SceneResult::ok);
  ObstacleMemory mem;  // max_distance 2 m
  mem.integrate(scan_scene(scene, {}, 0), model(), {});
  const int n = mem.size();
  ASSERT_GE(n, 1);
  const control::BasePose near{-0.5, 0.0, std::numbers::pi};  // turned away, 1.2 m off
  mem.integrate(test::empty_scan(kScanPeriodNs), model(), near);
  EXPECT_EQ(mem.size(), n);
  const control::BasePose far{-1.5, 0.0, std::numbers::pi};  // 2.2 m off
  mem.integrate(test::empty_scan(2 * kScanPeriodNs), model(), far);
  EXPECT_EQ(mem.size(), 0);
  EXPECT_EQ(mem.counters().dropped_distance, static_cast<std::uint64_t>(n));
}

// No echo is no proof of free space, and a nearer object hides what is behind it: in both cases
// the remembered pole is kept (until memory_time).
TEST(ObstacleMemory, NoReturnOrOcclusionDoesNotClear) {
  const Eigen::Vector2d pole(1.0, 0.0);
  const control::BasePose pose{0.0, 0.0, 0.0};
  sim::Scene pole_only;
  ASSERT_EQ(pole_only.add_cylinder({pole.x(), pole.y(), 0.05, sim::kInfiniteHeight}),
            sim::SceneResult::ok);
  {
    ObstacleMemory mem;
    mem.integrate(scan_scene(pole_only, pose, 0), model(), pose);
    mem.integrate(scan_scene(sim::Scene{}, pose, kScanPeriodNs), model(), pose);
    EXPECT_LT(distance_of_circles_on(reported(mem, pose), pose, pole, 0.05), kInf);
    EXPECT_EQ(mem.counters().cleared_free_space, 0u);
  }
  {
    ObstacleMemory mem;
    mem.integrate(scan_scene(pole_only, pose, 0), model(), pose);
    sim::Scene occluded;  // a wider post half-way, and the wall behind
    ASSERT_EQ(occluded.set_cube({{2.5, 0.0, 1.0}, 2.0, 0.0}), sim::SceneResult::ok);
    ASSERT_EQ(occluded.add_cylinder({0.6, 0.0, 0.08, sim::kInfiniteHeight}), sim::SceneResult::ok);
    mem.integrate(scan_scene(occluded, pose, kScanPeriodNs), model(), pose);
    EXPECT_LT(distance_of_circles_on(reported(mem, pose), pose, pole, 0.05), kInf);
    EXPECT_EQ(mem.counters().cleared_free_space, 0u);
  }
}

TEST(ObstacleMemory, BadRaysIgnored) {
  const control::BasePose pose{0.3, -0.2, deg(30)};
  hal::RangeReading s = test::empty_scan(0);
  const double bad[] = {kNaN, kInf, -kInf, -1.0, 0.0, 0.01, 5.7, 1e300};
  for (int i = 0; i < s.count; ++i) {
    hal::RangeRay& r = s.rays[static_cast<std::size_t>(i)];
    r.valid = true;
    r.range = bad[i % 8];
  }
  s.rays[5].valid = false;  // a plausible range on an invalid ray
  s.rays[5].range = 1.0;
  s.rays[9].azimuth = kNaN;
  s.rays[9].range = 1.0;
  s.rays[13].elevation = kInf;
  s.rays[13].range = 1.0;
  ObstacleMemory mem;
  mem.integrate(s, model(), pose);
  EXPECT_EQ(mem.size(), 0);
  EXPECT_EQ(mem.counters().rays_ignored, static_cast<std::uint64_t>(s.count));
  EXPECT_EQ(mem.counters().points_in, 0u);

  // A pole scan with every third ray corrupted still finds the pole, and only the pole.
  const Eigen::Vector2d pole(1.2, 0.9);
  sim::Scene scene;
  ASSERT_EQ(scene.add_cylinder({pole.x(), pole.y(), 0.05, sim::kInfiniteHeight}),
            sim::SceneResult::ok);
  hal::RangeReading p = scan_scene(scene, pose, kScanPeriodNs);
  for (int i = 0; i < p.count; i += 3) {
    p.rays[static_cast<std::size_t>(i)].valid = true;
    p.rays[static_cast<std::size_t>(i)].range = bad[(i / 3) % 8];
  }
  mem.integrate(p, model(), pose);
  const auto obs = reported(mem, pose);
  ASSERT_FALSE(obs.empty());
  for (const auto& o : obs) {
    EXPECT_LE(std::abs((o.p_w - pole).norm() - 0.05), o.radius + 1e-9);
  }
  EXPECT_LE(distance_of_circles_on(obs, pose, pole, 0.05), true_distance(pose, pole, 0.05));

  // A pose that is not a number adds nothing.
  mem.clear();
  mem.integrate(scan_scene(scene, pose, 2 * kScanPeriodNs), model(), {kNaN, 0.0, 0.0});
  EXPECT_EQ(mem.size(), 0);
}

// 683 rays of random clutter: never more than max_points, and what is kept is the nearest
// (every point nearer than the farthest kept obstacle is covered by a kept one).
hal::RangeReading clutter(std::uint64_t seed, std::int64_t stamp) {
  hal::RangeReading s = test::empty_scan(stamp);
  sim::Rng rng(seed);
  for (int i = 0; i < s.count; ++i) {
    hal::RangeRay& r = s.rays[static_cast<std::size_t>(i)];
    r.range = 0.05 + 2.5 * rng.uniform01();
    r.valid = rng.uniform01() > 0.05;
  }
  return s;
}

TEST(ObstacleMemory, ClutterNeverExceedsCapacityAndKeepsTheNearest) {
  ObstacleMemory mem;  // 32
  const control::BasePose pose{0.5, 0.2, deg(-40)};
  const hal::RangeReading s = clutter(7, 0);
  mem.integrate(s, model(), pose);
  const auto obs = reported(mem, pose);
  ASSERT_EQ(obs.size(), 32u);
  EXPECT_GT(mem.counters().clusters, 32u);
  double d_kept_max = -kInf;
  for (const auto& o : obs) {
    d_kept_max = std::max(d_kept_max, footprint_distance(model(), pose, o));
  }
  int nearer = 0;
  for (int i = 0; i < s.count; ++i) {
    if (!s.rays[static_cast<std::size_t>(i)].valid) {
      continue;
    }
    const Eigen::Vector2d p = hit_point(s, i, pose);
    if (true_distance(pose, p, 0.0) < d_kept_max) {
      ++nearer;
      EXPECT_TRUE(std::any_of(obs.begin(), obs.end(),
                              [&](const auto& o) { return (p - o.p_w).norm() <= o.radius + 1e-9; }))
          << "ray " << i;
    }
  }
  EXPECT_GT(nearer, 0);

  // Moving on through more clutter: always within capacity.
  control::BasePose moving = pose;
  for (int k = 1; k < 50; ++k) {
    moving.x += 0.02;
    moving.theta += 0.05;
    mem.integrate(clutter(100 + static_cast<std::uint64_t>(k), k * kScanPeriodNs), model(), moving);
    EXPECT_LE(mem.size(), 32);
  }
}

TEST(ObstacleMemory, Deterministic) {
  ObstacleMemory a;
  ObstacleMemory b;
  const Eigen::Vector2d pole(0.8, 0.5);
  const sim::Scene scene = wall_and_pole(pole, 0.05);
  for (int k = 0; k < 40; ++k) {
    const control::BasePose pose{0.01 * k, -0.005 * k, deg(9.0 * k)};
    const hal::RangeReading s = (k % 3 == 0)
                                    ? clutter(static_cast<std::uint64_t>(k), k * kScanPeriodNs)
                                    : scan_scene(scene, pose, k * kScanPeriodNs);
    a.integrate(s, model(), pose);
    b.integrate(s, model(), pose);
    const auto oa = reported(a, pose);
    const auto ob = reported(b, pose);
    ASSERT_EQ(oa.size(), ob.size());
    for (std::size_t i = 0; i < oa.size(); ++i) {
      EXPECT_EQ(oa[i].p_w, ob[i].p_w);
      EXPECT_EQ(oa[i].radius, ob[i].radius);
    }
  }
  EXPECT_EQ(a.counters().merged, b.counters().merged);
  EXPECT_EQ(a.counters().dropped_capacity, b.counters().dropped_capacity);
  EXPECT_GT(a.counters().merged, 0u);
}

// A static scene seen again and again from a base that drives about: the memory stays bounded
// and conservative for every obstacle of the scene at every pose (none goes missing).
TEST(ObstacleMemory, DrivingPastStaysConservative) {
  sim::Scene scene;
  const std::array<Eigen::Vector2d, 4> poles{{{1.0, 0.6}, {1.4, -0.5}, {0.2, 0.9}, {-0.6, -0.8}}};
  for (const auto& p : poles) {
    ASSERT_EQ(scene.add_cylinder({p.x(), p.y(), 0.05, sim::kInfiniteHeight}), sim::SceneResult::ok);
  }
  ObstacleMemory mem;
  std::vector<bool> ever_seen(poles.size(), false);
  for (int k = 0; k < 60; ++k) {
    const control::BasePose pose{0.005 * k, 0.0, deg(6.0 * k)};  // one full turn
    const hal::RangeReading s = scan_scene(scene, pose, k * kScanPeriodNs);
    for (int i = 0; i < s.count; ++i) {
      if (!s.rays[static_cast<std::size_t>(i)].valid) {
        continue;
      }
      const Eigen::Vector2d h = hit_point(s, i, pose);
      for (std::size_t j = 0; j < poles.size(); ++j) {
        if ((h - poles[j]).norm() < 0.06) {
          ever_seen[j] = true;
        }
      }
    }
    mem.integrate(s, model(), pose);
    const auto obs = reported(mem, pose);
    EXPECT_LE(obs.size(), 32u);
    for (std::size_t j = 0; j < poles.size(); ++j) {
      if (ever_seen[j]) {
        EXPECT_LE(distance_of_circles_on(obs, pose, poles[j], 0.05),
                  true_distance(pose, poles[j], 0.05))
            << "scan " << k << " pole " << j;
      }
    }
  }
  EXPECT_TRUE(std::all_of(ever_seen.begin(), ever_seen.end(), [](bool b) { return b; }));
}

}  // namespace
}  // namespace orbit::fw
