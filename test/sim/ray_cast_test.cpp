// Ray casting against analytic distances. The reference is constructive: pick a point on a
// surface, a direction entering the solid there, and start the ray a known distance t before it.
// For a convex solid the ray then first touches it at exactly t (every earlier point lies in the
// open outer half-space of the tangent plane), so the expected distance needs no intersection
// code at all.
#include <cmath>

#include <numbers>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "orbit/sim/ray_cast.hpp"
#include "orbit/sim/rng.hpp"

#include <cstdio>

namespace orbit::sim {
namespace {

constexpr double kTol = 1e-9;

double uniform(Rng& rng, double lo, double hi) {
  return lo + (hi - lo) * rng.uniform01();
}

Eigen::Vector3d random_unit(Rng& rng) {
  const Eigen::Vector3d v(rng.gaussian(), rng.gaussian(), rng.gaussian());
  return v.normalized();
}

// A unit direction that enters a surface of outward normal n at least at angle asin(0.05).
Eigen::Vector3d entering_direction(Rng& rng, const Eigen::Vector3d& n) {
  Eigen::Vector3d d = random_unit(rng);
  while (d.dot(n) >= -0.05) {
    d = random_unit(rng);
  }
  return d;
}

Eigen::Matrix3d rot_z(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
}

TEST(RayCastBox, RandomRaysHitFacesEdgesAndCornersAtTheAnalyticDistance) {
  Rng rng(12345);
  const Eigen::Vector3d c(1.2, -0.4, 0.35);
  const double h = 0.075;
  int edges = 0;
  double worst = 0.0;
  for (double yaw : {0.0, 0.3, -2.5}) {
    for (int trial = 0; trial < 3000; ++trial) {
      const int axis = static_cast<int>(rng.next_u64() % 3);
      const double sign = (rng.next_u64() & 1) ? 1.0 : -1.0;
      Eigen::Vector3d p_loc(uniform(rng, -h, h), uniform(rng, -h, h), uniform(rng, -h, h));
      p_loc[axis] = sign * h;
      // A quarter of the points on an edge, some of them on a corner.
      if (trial % 4 == 0) {
        const int other = (axis + 1 + static_cast<int>(rng.next_u64() % 2)) % 3;
        p_loc[other] = (rng.next_u64() & 1) ? h : -h;
        ++edges;
        if (trial % 16 == 0) {
          p_loc[3 - axis - other] = (rng.next_u64() & 1) ? h : -h;
        }
      }
      // The ray must enter through every face the point lies on: a ray that only touches an
      // edge (entering one face, leaving by the next at the same point) is a measure-zero graze
      // that rounding may turn into a miss either way.
      Eigen::Matrix3d normals = Eigen::Matrix3d::Zero();
      for (int i = 0; i < 3; ++i) {
        if (std::abs(p_loc[i]) == h) {
          normals(i, i) = p_loc[i] > 0 ? 1.0 : -1.0;
        }
      }
      const Eigen::Vector3d p = c + rot_z(yaw) * p_loc;
      Eigen::Vector3d d;
      for (;;) {
        d = random_unit(rng);
        const Eigen::Vector3d d_loc = rot_z(yaw).transpose() * d;
        bool ok = true;
        for (int i = 0; i < 3; ++i) {
          if (normals(i, i) != 0.0 && normals(i, i) * d_loc[i] > -0.05) {
            ok = false;
          }
        }
        if (ok) {
          break;
        }
      }
      const double t = uniform(rng, 0.01, 4.0);
      const Ray ray{p - t * d, d};
      const double got = ray_box(ray, c, Eigen::Vector3d(h, h, h), yaw);
      ASSERT_NEAR(got, t, kTol) << "yaw " << yaw << " trial " << trial;
      worst = std::max(worst, std::abs(got - t));
    }
  }
  EXPECT_GT(edges, 2000);
  std::printf("[ measured ] box: worst |error| %.3g m over 9000 rays\n", worst);
}

TEST(RayCastBox, NonCubicBoxAndAxisParallelRays) {
  const Eigen::Vector3d c(0, 0, 1);
  const Eigen::Vector3d half(0.5, 0.2, 0.1);
  // Axis-parallel rays: direction components exactly 0 take the explicit branch.
  EXPECT_NEAR(ray_box({{-3, 0, 1}, {1, 0, 0}}, c, half, 0.0), 2.5, kTol);
  EXPECT_NEAR(ray_box({{0, 2, 1.05}, {0, -1, 0}}, c, half, 0.0), 1.8, kTol);
  EXPECT_NEAR(ray_box({{0.1, 0.1, 5}, {0, 0, -1}}, c, half, 0.0), 3.9, kTol);
  // Exactly in a face plane, parallel to it: touching counts (closed solid).
  EXPECT_NEAR(ray_box({{-3, 0.2, 1}, {1, 0, 0}}, c, half, 0.0), 2.5, kTol);
  // Just outside that plane: a miss.
  EXPECT_EQ(ray_box({{-3, 0.2000001, 1}, {1, 0, 0}}, c, half, 0.0), kNoHit);
  // Rotated by 90 degrees the long side lies along y.
  EXPECT_NEAR(ray_box({{0, -3, 1}, {0, 1, 0}}, c, half, std::numbers::pi / 2), 2.5, kTol);
}

TEST(RayCastBox, MissesAndInside) {
  Rng rng(777);
  const Eigen::Vector3d c(0.3, 0.2, 0.5);
  const double h = 0.1;
  for (int trial = 0; trial < 2000; ++trial) {
    // Origin outside face (axis, sign), direction not towards that face's plane: provably a miss.
    const int axis = static_cast<int>(rng.next_u64() % 3);
    const double sign = (rng.next_u64() & 1) ? 1.0 : -1.0;
    Eigen::Vector3d o_loc(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
    o_loc[axis] = sign * uniform(rng, h * 1.001, 1.0);
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n[axis] = sign;
    Eigen::Vector3d d = random_unit(rng);
    if (d.dot(n) < 0) {
      d -= 2 * d.dot(n) * n;  // mirror to point away
    }
    EXPECT_EQ(ray_box({c + rot_z(0.4) * o_loc, rot_z(0.4) * d}, c, {h, h, h}, 0.4), kNoHit);
  }
  // Starting inside: 0 by convention.
  EXPECT_EQ(ray_box({c, {1, 0, 0}}, c, {h, h, h}, 0.4), 0.0);
}

TEST(RayCastCylinder, RandomRaysHitTheSideAndCapsAtTheAnalyticDistance) {
  Rng rng(2024);
  const double cx = -0.7;
  const double cy = 1.1;
  const double r = 0.25;
  const double height = 0.8;
  double worst = 0.0;
  for (int trial = 0; trial < 6000; ++trial) {
    Eigen::Vector3d p;
    Eigen::Vector3d n;
    const int where = trial % 3;  // side, top cap, bottom cap
    if (where == 0) {
      const double a = uniform(rng, -std::numbers::pi, std::numbers::pi);
      p = {cx + r * std::cos(a), cy + r * std::sin(a), uniform(rng, 0.0, height)};
      n = {std::cos(a), std::sin(a), 0.0};
    } else {
      const double a = uniform(rng, -std::numbers::pi, std::numbers::pi);
      const double rho = r * std::sqrt(rng.uniform01());
      p = {cx + rho * std::cos(a), cy + rho * std::sin(a), where == 1 ? height : 0.0};
      n = {0.0, 0.0, where == 1 ? 1.0 : -1.0};
    }
    const Eigen::Vector3d d = entering_direction(rng, n);
    const double t = uniform(rng, 0.01, 4.0);
    const double got = ray_vertical_cylinder({p - t * d, d}, cx, cy, r, 0.0, height);
    ASSERT_NEAR(got, t, kTol) << "trial " << trial;
    worst = std::max(worst, std::abs(got - t));
  }
  std::printf("[ measured ] cylinder: worst |error| %.3g m over 6000 rays\n", worst);
}

TEST(RayCastCylinder, InfiniteHeightAndSpecialRays) {
  const double r = 0.3;
  // Horizontal ray through the axis: D - r.
  EXPECT_NEAR(ray_vertical_cylinder({{-2, 0, 50}, {1, 0, 0}}, 0, 0, r, 0, kInfiniteHeight), 1.7,
              kTol);
  // Offset horizontal ray at lateral offset e: D - sqrt(r^2 - e^2).
  const double e = 0.2;
  EXPECT_NEAR(ray_vertical_cylinder({{-2, e, 1}, {1, 0, 0}}, 0, 0, r, 0, kInfiniteHeight),
              2.0 - std::sqrt(r * r - e * e), kTol);
  // Tangent ray: touches at the tangent point.
  EXPECT_NEAR(ray_vertical_cylinder({{-2, r, 1}, {1, 0, 0}}, 0, 0, r, 0, kInfiniteHeight), 2.0,
              1e-7);
  EXPECT_EQ(ray_vertical_cylinder({{-2, r + 1e-6, 1}, {1, 0, 0}}, 0, 0, r, 0, kInfiniteHeight),
            kNoHit);
  // Finite cylinder: passing above its top misses; vertical rays hit the cap or miss.
  EXPECT_EQ(ray_vertical_cylinder({{-2, 0, 1.01}, {1, 0, 0}}, 0, 0, r, 0, 1.0), kNoHit);
  EXPECT_NEAR(ray_vertical_cylinder({{0.1, 0.1, 3}, {0, 0, -1}}, 0, 0, r, 0, 1.0), 2.0, kTol);
  EXPECT_EQ(ray_vertical_cylinder({{0.4, 0, 3}, {0, 0, -1}}, 0, 0, r, 0, 1.0), kNoHit);
  // Inside: 0. Pointing away: miss.
  EXPECT_EQ(ray_vertical_cylinder({{0, 0, 0.5}, {1, 0, 0}}, 0, 0, r, 0, 1.0), 0.0);
  EXPECT_EQ(ray_vertical_cylinder({{-2, 0, 0.5}, {-1, 0, 0}}, 0, 0, r, 0, 1.0), kNoHit);
}

TEST(RayCastFloor, RandomRaysHitTheFloorAtTheAnalyticDistance) {
  Rng rng(99);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double worst = 0.0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Eigen::Vector3d p(uniform(rng, -5, 5), uniform(rng, -5, 5), 0.0);
    const Eigen::Vector3d d = entering_direction(rng, up);
    const double t = uniform(rng, 0.01, 6.0);
    ASSERT_NEAR(ray_floor({p - t * d, d}), t, kTol);
    worst = std::max(worst, std::abs(ray_floor({p - t * d, d}) - t));
    // The same ray reversed goes up and never returns.
    EXPECT_EQ(ray_floor({p - t * d, -d}), kNoHit);
  }
  std::printf("[ measured ] floor: worst |error| %.3g m over 3000 rays\n", worst);
  EXPECT_EQ(ray_floor({{0, 0, 1}, {1, 0, 0}}), kNoHit);
  EXPECT_EQ(ray_floor({{0, 0, -0.1}, {1, 0, 0}}), 0.0);
}

Scene sample_scene() {
  Scene s;
  EXPECT_EQ(s.set_cube({{2.0, 0.0, 0.3}, 0.2, 0.0}), SceneResult::ok);
  EXPECT_EQ(s.add_cylinder({1.0, 0.0, 0.1, 0.2}), SceneResult::ok);  // short, in front of the cube
  EXPECT_EQ(s.add_cylinder({0.0, 3.0, 0.5, kInfiniteHeight}), SceneResult::ok);
  EXPECT_EQ(s.add_point_obstacle({-2.0, 0.0}), SceneResult::ok);
  return s;
}

TEST(RayCastScene, NearestHitWins) {
  const Scene s = sample_scene();
  // Low ray along +x: the short cylinder (front at x = 0.9) hides the cube.
  RayHit h = cast_ray(s, {{0, 0, 0.1}, {1, 0, 0}}, 10.0);
  EXPECT_EQ(h.kind, HitKind::cylinder);
  EXPECT_EQ(h.index, 0);
  EXPECT_NEAR(h.distance, 0.9, kTol);
  // Higher, above the short cylinder: the cube's face at x = 1.9.
  h = cast_ray(s, {{0, 0, 0.3}, {1, 0, 0}}, 10.0);
  EXPECT_EQ(h.kind, HitKind::cube);
  EXPECT_NEAR(h.distance, 1.9, kTol);
  // Towards +y: the tall cylinder at 3 - 0.5.
  h = cast_ray(s, {{0, 0, 1.0}, {0, 1, 0}}, 10.0);
  EXPECT_EQ(h.kind, HitKind::cylinder);
  EXPECT_EQ(h.index, 1);
  EXPECT_NEAR(h.distance, 2.5, kTol);
  // Towards -x: the point obstacle as a pole of radius kPointPoleRadius.
  h = cast_ray(s, {{0, 0, 0.2}, {-1, 0, 0}}, 10.0);
  EXPECT_EQ(h.kind, HitKind::point_pole);
  EXPECT_NEAR(h.distance, 2.0 - kPointPoleRadius, kTol);
  // Down: the floor.
  h = cast_ray(s, {{0, 0, 0.2}, {0, 0, -1}}, 10.0);
  EXPECT_EQ(h.kind, HitKind::floor);
  EXPECT_NEAR(h.distance, 0.2, kTol);
  // Beyond max range: nothing.
  h = cast_ray(s, {{0, 0, 0.3}, {1, 0, 0}}, 1.5);
  EXPECT_EQ(h.kind, HitKind::none);
  EXPECT_EQ(h.distance, kNoHit);
}

TEST(RayCastScene, EqualsTheMinimumOverThePrimitives) {
  const Scene s = sample_scene();
  Rng rng(5);
  for (int trial = 0; trial < 2000; ++trial) {
    const Ray ray{{uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, 0.05, 1)},
                  random_unit(rng)};
    double ref = ray_floor(ray);
    ref = std::min(ref, ray_box(ray, s.cube().center, Eigen::Vector3d::Constant(0.1), 0.0));
    ref = std::min(ref, ray_vertical_cylinder(ray, 1.0, 0.0, 0.1, 0.0, 0.2));
    ref = std::min(ref, ray_vertical_cylinder(ray, 0.0, 3.0, 0.5, 0.0, kInfiniteHeight));
    ref = std::min(ref,
                   ray_vertical_cylinder(ray, -2.0, 0.0, kPointPoleRadius, 0.0, kInfiniteHeight));
    const RayHit h = cast_ray(s, ray, 1e9);
    EXPECT_EQ(h.distance, ref);
    EXPECT_EQ(h.kind == HitKind::none, ref == kNoHit);
  }
}

TEST(RayCastScene, FloorCanBeDisabled) {
  Scene s;
  s.set_floor_enabled(false);
  EXPECT_EQ(cast_ray(s, {{0, 0, 1}, {0, 0, -1}}, 10.0).kind, HitKind::none);
}

TEST(SimScene, CapacitiesAndValidationAreEnforcedAtSetUp) {
  Scene s;
  for (int i = 0; i < kMaxCylinders; ++i) {
    ASSERT_EQ(s.add_cylinder({1.0 * i, 0, 0.1, 1.0}), SceneResult::ok);
  }
  EXPECT_EQ(s.add_cylinder({0, 0, 0.1, 1.0}), SceneResult::full);
  EXPECT_EQ(s.cylinder_count(), kMaxCylinders);
  for (int i = 0; i < kMaxPointObstacles; ++i) {
    ASSERT_EQ(s.add_point_obstacle({0, 1.0 * i}), SceneResult::ok);
  }
  EXPECT_EQ(s.add_point_obstacle({0, 0}), SceneResult::full);
  Scene t;
  EXPECT_EQ(t.add_cylinder({0, 0, 0.0, 1.0}), SceneResult::invalid);
  EXPECT_EQ(t.add_cylinder({0, 0, 0.1, std::nan("")}), SceneResult::invalid);
  EXPECT_EQ(t.add_cylinder({0, 0, 0.1, -1.0}), SceneResult::invalid);
  EXPECT_EQ(t.add_point_obstacle({std::nan(""), 0}), SceneResult::invalid);
  EXPECT_EQ(t.set_cube({{0, 0, 0}, -0.1, 0}), SceneResult::invalid);
  EXPECT_FALSE(t.has_cube());
  EXPECT_EQ(t.cylinder_count(), 0);
  s.clear_obstacles();
  EXPECT_EQ(s.cylinder_count(), 0);
  EXPECT_EQ(s.point_count(), 0);
}

}  // namespace
}  // namespace orbit::sim
