// The wrist depth object estimator: per-frame accuracy on depth fans ray-cast by the simulator
// (cube at known poses, noise, holes, background wall, occlusion, flicker) against an independent
// ray-plane intersection; the hysteresis filter; lost and recovery; re-centre; no allocation.
#include "orbit/control/object_estimator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <span>

#include <gtest/gtest.h>

#include "orbit/hal/range_sensor.hpp"
#include "orbit/sim/rng.hpp"
#include "orbit/sim/scene.hpp"
#include "orbit/sim/sim_range_sensors.hpp"
#include "orbit/test/allocation_counter.hpp"

namespace orbit::control {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr double kTol = 0.01;  // m: issue 8's acceptance for the surface point

double deg(double d) {
  return d * std::numbers::pi / 180.0;
}

using RayBuffer = std::array<DepthRay, kMaxDepthRays>;

// A wrist fan like SimWristDepth's (ray 0 on the axis, then a grid x grid fan over +-half_angle
// without its centre cell), but denser than the 5 x 5 default so the ROI holds enough rays.
hal::RangeReading make_fan(int grid, double half_angle) {
  hal::RangeReading r;
  r.min_range = 0.1;
  r.max_range = 4.0;
  r.count = 1;
  for (int i = 0; i < grid; ++i) {
    for (int j = 0; j < grid; ++j) {
      if (grid % 2 == 1 && i == grid / 2 && j == grid / 2) {
        continue;
      }
      hal::RangeRay& ray = r.rays[static_cast<std::size_t>(r.count++)];
      ray.azimuth = -half_angle + 2.0 * half_angle * i / (grid - 1);
      ray.elevation = -half_angle + 2.0 * half_angle * j / (grid - 1);
    }
  }
  return r;
}

// The caller's conversion (the firmware will do the same): hal ray -> control view.
std::span<const DepthRay> to_depth_rays(const hal::RangeReading& r, RayBuffer& out) {
  const int n = std::min(r.count, kMaxDepthRays);
  for (int i = 0; i < n; ++i) {
    const hal::RangeRay& h = r.rays[static_cast<std::size_t>(i)];
    out[static_cast<std::size_t>(i)] = {sim::ray_direction(h.azimuth, h.elevation), h.range,
                                        h.valid};
  }
  return {out.data(), static_cast<std::size_t>(n)};
}

// Camera at p looking along world x rotated by yaw (about z) then pitch (positive = down).
Eigen::Isometry3d camera_pose(const Eigen::Vector3d& p, double yaw, double pitch) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(p);
  T.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()));
  return T;
}

// Independent reference: the optical axis intersected with the plane of the cube's side face that
// faces the camera (outward normal most opposed to the axis), checked to land on that face.
Eigen::Vector3d axis_face_hit(const sim::Cube& c, const Eigen::Isometry3d& T) {
  const Eigen::Vector3d o = T.translation();
  const Eigen::Vector3d a = T.linear().col(0);
  Eigen::Vector3d best_n = Eigen::Vector3d::Zero();
  for (int k = 0; k < 4; ++k) {
    const double ang = c.yaw + k * std::numbers::pi / 2;
    const Eigen::Vector3d n(std::cos(ang), std::sin(ang), 0.0);
    if (n.dot(a) < best_n.dot(a)) {
      best_n = n;
    }
  }
  const Eigen::Vector3d f = c.center + best_n * c.edge / 2;
  const double t = best_n.dot(f - o) / best_n.dot(a);
  const Eigen::Vector3d p = o + t * a;
  const Eigen::Vector3d q = p - f;
  EXPECT_LT(std::abs(q.z()), c.edge / 2);
  EXPECT_LT(q.head<2>().norm(), c.edge / 2);
  return p;
}

struct Render {
  hal::RangeReading reading;
  RayBuffer buffer;
  std::span<const DepthRay> rays;
};

void render(const sim::Scene& scene, const Eigen::Isometry3d& T, double noise, std::uint64_t seed,
            Render& out, int grid = 17, double half_angle = deg(9)) {
  out.reading = make_fan(grid, half_angle);
  sim::Rng rng(seed);
  sim::measure_ranges(scene, T, noise, rng, out.reading);
  out.rays = to_depth_rays(out.reading, out.buffer);
}

sim::Scene cube_scene(const sim::Cube& c) {
  sim::Scene s;
  EXPECT_EQ(s.set_cube(c), sim::SceneResult::ok);
  return s;
}

// Error of the measured point (placed in the world with the true pose) against the reference.
double world_error(const DepthMeasurement& m, const Eigen::Isometry3d& T, const sim::Cube& c) {
  return (T * m.p_e - axis_face_hit(c, T)).norm();
}

// ---------------------------------------------------------------------------------------------
// Per-frame accuracy

TEST(ObjectEstimatorMeasure, CubeAtKnownPosesWithNoiseWithinOneCentimetre) {
  ObjectEstimatorConfig cfg;
  DepthWorkspace ws;
  double worst = 0.0;
  std::uint64_t seed = 1;
  for (const double dist : {0.35, 0.7, 1.2, 2.0}) {
    for (const double cube_yaw : {0.0, deg(20), deg(-35)}) {
      for (const double pitch : {0.0, deg(12)}) {
        const Eigen::Isometry3d T = camera_pose({0.1, -0.2, 0.45}, deg(15), pitch);
        // Large enough for the ROI (+-8 deg) to stay on the one face at every distance.
        const double edge = std::max(0.3, 0.45 * dist);
        // Cube centre on the horizontal projection of the axis, a little off to the side.
        const Eigen::Vector3d fwd(std::cos(deg(15)), std::sin(deg(15)), 0.0);
        // The face's centre 2 cm to the side of the point dist ahead, 3 cm above the axis.
        const double yaw_c = deg(15) + cube_yaw;
        const Eigen::Vector3d inward(std::cos(yaw_c), std::sin(yaw_c), 0.0);
        const Eigen::Vector3d along(-inward.y(), inward.x(), 0.0);
        sim::Cube c{T.translation() + dist * fwd + (edge / 2) * inward + 0.02 * along, edge, yaw_c};
        c.center.z() = 0.45 - std::tan(pitch) * dist + 0.03;
        // The sweep is about the face geometry: the floor (which the pitched ROI reaches before
        // a far cube) is left out here; background rejection has its own test.
        sim::Scene scene = cube_scene(c);
        scene.set_floor_enabled(false);
        Render r;
        render(scene, T, 0.004, seed++, r);
        const DepthMeasurement m = measure_surface_point(cfg, r.rays, ws);
        ASSERT_TRUE(m.confident) << dist << " " << cube_yaw << " " << pitch << " f "
                                 << m.inlier_fraction << " s " << m.spread << " b " << m.band;
        const double e = world_error(m, T, c);
        EXPECT_LT(e, kTol) << dist << " " << cube_yaw << " " << pitch;
        worst = std::max(worst, e);
      }
    }
  }
  std::printf("[estimator] cube poses, noise 4 mm: worst error %.3f mm\n", worst * 1e3);
}

TEST(ObjectEstimatorMeasure, HolesDoNotBiasTheEstimate) {
  ObjectEstimatorConfig cfg;
  DepthWorkspace ws;
  const Eigen::Isometry3d T = camera_pose({0.0, 0.0, 0.5}, 0.0, 0.0);
  const sim::Cube c{{0.8 + 0.2, 0.0, 0.5}, 0.4, deg(25)};
  const sim::Scene scene = cube_scene(c);
  Render r;
  render(scene, T, 0.003, 7, r);
  // Knock out 40 % of the rays (seeded), the axis ray among them.
  sim::Rng rng(99);
  RayBuffer holed = r.buffer;
  int holes = 0;
  for (std::size_t i = 0; i < r.rays.size(); ++i) {
    if (i == 0 || rng.uniform01() < 0.4) {
      holed[i].valid = false;
      holed[i].range = 0.0;
      ++holes;
    }
  }
  const DepthMeasurement m =
      measure_surface_point(cfg, std::span<const DepthRay>(holed.data(), r.rays.size()), ws);
  ASSERT_TRUE(m.confident);
  EXPECT_LT(m.valid_rays, m.roi_rays * 7 / 10);  // the holes really hit the ROI
  const double e = world_error(m, T, c);
  EXPECT_LT(e, kTol);
  std::printf("[estimator] %d holes of %zu rays: error %.3f mm\n", holes, r.rays.size(), e * 1e3);

  // Too many holes: no confidence (the fraction counts holes against it).
  for (std::size_t i = 0; i < r.rays.size(); ++i) {
    holed[i].valid = (i % 5 == 0) && r.buffer[i].valid;
  }
  const DepthMeasurement sparse =
      measure_surface_point(cfg, std::span<const DepthRay>(holed.data(), r.rays.size()), ws);
  EXPECT_FALSE(sparse.confident);
  EXPECT_LT(sparse.inlier_fraction, cfg.min_inlier_fraction);
}

TEST(ObjectEstimatorMeasure, BackgroundWallBehindASmallCubeIsRejected) {
  ObjectEstimatorConfig cfg;
  DepthWorkspace ws;
  const Eigen::Isometry3d T = camera_pose({0.0, 0.0, 0.5}, 0.0, 0.0);
  // A 0.1 m cube at 0.5 m covers about +-5.7 deg of the +-8 deg ROI; the rest sees a wall
  // (a 3 m-radius pillar, flat enough) 1 m behind the cube.
  const sim::Cube c{{0.5 + 0.05, 0.01, 0.5}, 0.1, 0.0};
  sim::Scene scene = cube_scene(c);
  ASSERT_EQ(scene.add_cylinder({0.5 + 0.1 + 1.0 + 3.0, 0.0, 3.0, sim::kInfiniteHeight}),
            sim::SceneResult::ok);
  Render r;
  render(scene, T, 0.003, 11, r);
  // The scene really has the wall in the ROI: the plain mean range is far from the face.
  double sum = 0.0;
  int n = 0;
  int wall = 0;
  for (const DepthRay& ray : r.rays) {
    if (ray.valid && ray.d_e.x() >= std::cos(cfg.roi_half_angle)) {
      sum += ray.range;
      ++n;
      wall += ray.range > 1.0 ? 1 : 0;
    }
  }
  ASSERT_GT(wall, 10);
  EXPECT_GT(sum / n - 0.5, 0.1);
  const DepthMeasurement m = measure_surface_point(cfg, r.rays, ws);
  ASSERT_TRUE(m.confident);
  EXPECT_TRUE(m.on_axis);
  EXPECT_LE(m.inliers, m.valid_rays - wall);
  const double e = world_error(m, T, c);
  EXPECT_LT(e, kTol);
  std::printf(
      "[estimator] wall: %d of %d ROI rays on the wall, inliers %d, spread %.2f mm, error %.3f "
      "mm\n",
      wall, m.roi_rays, m.inliers, m.spread * 1e3, e * 1e3);
}

TEST(ObjectEstimatorMeasure, PartialOcclusionByAPoleInFront) {
  ObjectEstimatorConfig cfg;
  DepthWorkspace ws;
  const Eigen::Isometry3d T = camera_pose({0.0, 0.0, 0.5}, 0.0, deg(5));
  const sim::Cube c{{0.7 + 0.15, 0.0, 0.45}, 0.3, deg(-10)};
  sim::Scene scene = cube_scene(c);
  // A 2 cm pole 0.3 m ahead, 3.5 cm to the left: it hides a vertical band of the ROI.
  ASSERT_EQ(scene.add_cylinder({0.3, 0.035, 0.01, sim::kInfiniteHeight}), sim::SceneResult::ok);
  Render r;
  render(scene, T, 0.003, 13, r);
  int occluded = 0;
  for (const DepthRay& ray : r.rays) {
    occluded += (ray.valid && ray.range < 0.4) ? 1 : 0;
  }
  ASSERT_GT(occluded, 5);
  const DepthMeasurement m = measure_surface_point(cfg, r.rays, ws);
  ASSERT_TRUE(m.confident);
  const double e = world_error(m, T, c);
  EXPECT_LT(e, kTol);
  std::printf("[estimator] occlusion: %d rays on the pole, error %.3f mm\n", occluded, e * 1e3);
}

TEST(ObjectEstimatorMeasure, FlickeringPixelsAreOutliers) {
  ObjectEstimatorConfig cfg;
  DepthWorkspace ws;
  const Eigen::Isometry3d T = camera_pose({0.0, 0.0, 0.5}, 0.0, 0.0);
  const sim::Cube c{{1.0 + 0.15, 0.0, 0.5}, 0.3, 0.0};
  const sim::Scene scene = cube_scene(c);
  Render r;
  render(scene, T, 0.002, 17, r);
  sim::Rng rng(5);
  int flicker = 0;
  for (std::size_t i = 0; i < r.rays.size(); i += 4) {
    r.buffer[i].range = 0.15 + 3.5 * rng.uniform01();  // anywhere in the measuring range
    ++flicker;
  }
  const DepthMeasurement m = measure_surface_point(cfg, r.rays, ws);
  ASSERT_TRUE(m.confident);
  EXPECT_LT(m.spread, 0.01);
  const double e = world_error(m, T, c);
  EXPECT_LT(e, kTol);
  std::printf("[estimator] %d flickering rays: error %.3f mm\n", flicker, e * 1e3);
}

TEST(ObjectEstimatorMeasure, EmptyOrScatteredSceneIsNotConfident) {
  ObjectEstimatorConfig cfg;
  DepthWorkspace ws;
  const Eigen::Isometry3d T = camera_pose({0.0, 0.0, 0.5}, 0.0, 0.0);
  sim::Scene empty;
  empty.set_floor_enabled(false);  // nothing at all within the measuring range
  Render r;
  render(empty, T, 0.0, 1, r);
  DepthMeasurement m = measure_surface_point(cfg, r.rays, ws);
  EXPECT_FALSE(m.confident);
  EXPECT_EQ(m.valid_rays, 0);
  EXPECT_GT(m.roi_rays, 100);
  // Ranges scattered uniformly over 1 m: the inliers' spread is too large.
  sim::Rng rng(3);
  for (std::size_t i = 0; i < r.rays.size(); ++i) {
    r.buffer[i].valid = true;
    r.buffer[i].range = 1.0 + rng.uniform01();
  }
  m = measure_surface_point(cfg, r.rays, ws);
  EXPECT_FALSE(m.confident);
  // NaN ranges flagged valid (a garbage driver) are holes, not numbers.
  for (std::size_t i = 0; i < r.rays.size(); ++i) {
    r.buffer[i].range = std::nan("");
  }
  m = measure_surface_point(cfg, r.rays, ws);
  EXPECT_FALSE(m.confident);
  EXPECT_EQ(m.valid_rays, 0);
}

TEST(ObjectEstimatorMeasure, WithoutAPlaneTheMedianAlongTheMeanDirectionIsUsed) {
  ObjectEstimatorConfig cfg;
  DepthWorkspace ws;
  // One horizontal row of rays (a line of points: no plane to fit) on a face 1.2 m ahead,
  // perpendicular to the axis, seen off-centre (azimuth 2..8 deg): the fallback point lies on
  // the face along the inliers' mean direction.
  RayBuffer b;
  int n = 0;
  for (int i = 0; i < 13; ++i) {
    const Eigen::Vector3d d = sim::ray_direction(deg(2.0 + 0.5 * i), 0.0);
    b[static_cast<std::size_t>(n++)] = {d, 1.2 / d.x(), true};
  }
  const DepthMeasurement m = measure_surface_point(
      cfg, std::span<const DepthRay>(b.data(), static_cast<std::size_t>(n)), ws);
  ASSERT_TRUE(m.confident);
  EXPECT_FALSE(m.on_axis);
  EXPECT_NEAR(m.p_e.x(), 1.2, 1e-3);                                  // on the face plane
  EXPECT_NEAR(std::atan2(m.p_e.y(), m.p_e.x()), deg(5.0), deg(0.1));  // mean direction
  // The same rays as a 2-D patch: the plane is fitted and the point is on the axis.
  n = 0;
  for (int i = 0; i < 13; ++i) {
    for (int j = 0; j < 5; ++j) {
      const Eigen::Vector3d d = sim::ray_direction(deg(2.0 + 0.5 * i), deg(-2.0 + j));
      b[static_cast<std::size_t>(n++)] = {d, 1.2 / d.x(), true};
    }
  }
  const DepthMeasurement p = measure_surface_point(
      cfg, std::span<const DepthRay>(b.data(), static_cast<std::size_t>(n)), ws);
  ASSERT_TRUE(p.confident);
  EXPECT_TRUE(p.on_axis);
  EXPECT_NEAR((p.p_e - Eigen::Vector3d(1.2, 0, 0)).norm(), 0.0, 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Temporal filter (hand-built fans: a plane perpendicular to the axis at a given depth)

struct PlaneFan {
  RayBuffer buffer;
  std::span<const DepthRay> rays;
};

PlaneFan plane_fan(double depth) {
  PlaneFan f;
  int n = 0;
  for (int i = 0; i < 11; ++i) {
    for (int j = 0; j < 11; ++j) {
      const Eigen::Vector3d d = sim::ray_direction(deg(-6 + 1.2 * i), deg(-6 + 1.2 * j));
      f.buffer[static_cast<std::size_t>(n++)] = {d, depth / d.x(), true};
    }
  }
  f.rays = {f.buffer.data(), static_cast<std::size_t>(n)};
  return f;
}

PlaneFan no_return() {
  PlaneFan f = plane_fan(1.0);
  for (DepthRay& r : f.buffer) {
    r.valid = false;
  }
  return f;
}

const Eigen::Isometry3d kIdentity = Eigen::Isometry3d::Identity();

TEST(ObjectEstimatorFilter, OneFrameOutlierNeverMovesThePivotPersistentChangeDoes) {
  ObjectEstimatorConfig cfg;
  cfg.jump_frames = 3;
  ObjectEstimator est(cfg);
  const PlaneFan near = plane_fan(1.0);
  const PlaneFan far = plane_fan(1.3);
  const PlaneFan farther = plane_fan(1.6);
  std::int64_t t = 0;
  for (int k = 0; k < 5; ++k) {
    est.update(near.rays, kIdentity, t += 33 * kMs);
  }
  ASSERT_TRUE(est.estimate().has_pivot);
  EXPECT_FALSE(est.estimate().lost);
  EXPECT_NEAR((est.estimate().p_o_w - Eigen::Vector3d(1.0, 0, 0)).norm(), 0.0, 1e-9);
  const Eigen::Vector3d held = est.estimate().p_o_w;

  // One-frame outliers, and alternating ones that never agree with each other.
  est.update(far.rays, kIdentity, t += 33 * kMs);
  EXPECT_EQ(est.estimate().p_o_w, held);
  est.update(near.rays, kIdentity, t += 33 * kMs);
  for (int k = 0; k < 10; ++k) {
    est.update((k % 2) ? far.rays : farther.rays, kIdentity, t += 33 * kMs);
    EXPECT_EQ(est.estimate().p_o_w, held) << k;
  }
  // N - 1 frames of a change followed by a gap: still held.
  est.update(near.rays, kIdentity, t += 33 * kMs);
  est.update(far.rays, kIdentity, t += 33 * kMs);
  est.update(far.rays, kIdentity, t += 33 * kMs);
  est.update(no_return().rays, kIdentity, t += 33 * kMs);
  est.update(far.rays, kIdentity, t += 33 * kMs);
  EXPECT_NEAR(est.estimate().p_o_w.x(), held.x(), 1e-3);
  // A persistent change: moves on the N-th consecutive frame.
  est.update(far.rays, kIdentity, t += 33 * kMs);
  EXPECT_NEAR(est.estimate().p_o_w.x(), held.x(), 1e-3);
  EXPECT_EQ(est.estimate().pending_frames, 2);
  est.update(far.rays, kIdentity, t += 33 * kMs);
  EXPECT_NEAR(est.estimate().p_o_w.x(), 1.3, 1e-9);
}

TEST(ObjectEstimatorFilter, SmallDifferencesAreLowPassFiltered) {
  ObjectEstimatorConfig cfg;
  cfg.filter_gain = 0.25;
  ObjectEstimator est(cfg);
  std::int64_t t = 0;
  est.update(plane_fan(1.0).rays, kIdentity, t += 33 * kMs);
  const PlaneFan step = plane_fan(1.02);
  est.update(step.rays, kIdentity, t += 33 * kMs);
  EXPECT_NEAR(est.estimate().p_o_w.x(), 1.0 + 0.25 * 0.02, 1e-9);
  for (int k = 0; k < 60; ++k) {
    est.update(step.rays, kIdentity, t += 33 * kMs);
  }
  EXPECT_NEAR(est.estimate().p_o_w.x(), 1.02, 1e-6);
}

TEST(ObjectEstimatorFilter, PivotIsHeldInTheWorldWhileTheCameraMoves) {
  ObjectEstimator est;
  std::int64_t t = 0;
  Eigen::Isometry3d T = camera_pose({0.2, 0.1, 0.4}, deg(30), 0.0);
  est.update(plane_fan(1.0).rays, T, t += 33 * kMs);
  const Eigen::Vector3d p0 = est.estimate().p_o_w;
  EXPECT_NEAR((p0 - (T.translation() + T.linear().col(0))).norm(), 0.0, 1e-9);
  // The camera backs off 0.2 m along its axis: the sensor sees the same point at 1.2 m, the
  // world pivot stays (no jump pending).
  for (int k = 0; k < 5; ++k) {
    T.translation() -= 0.04 * T.linear().col(0);
    est.update(plane_fan(1.0 + 0.04 * (k + 1)).rays, T, t += 33 * kMs);
    EXPECT_EQ(est.estimate().pending_frames, 0);
    EXPECT_NEAR((est.estimate().p_o_w - p0).norm(), 0.0, 1e-9);
  }
}

TEST(ObjectEstimatorFilter, LostAfterTheTimeoutAndRecovery) {
  ObjectEstimatorConfig cfg;
  cfg.lost_timeout_ns = 300 * kMs;
  ObjectEstimator est(cfg);
  EXPECT_TRUE(est.estimate().lost);  // nothing seen yet
  EXPECT_FALSE(est.estimate().has_pivot);
  const PlaneFan none = no_return();
  est.update(none.rays, kIdentity, 0);
  EXPECT_TRUE(est.estimate().lost);
  est.update(plane_fan(1.0).rays, kIdentity, 100 * kMs);
  EXPECT_FALSE(est.estimate().lost);
  est.update(none.rays, kIdentity, 200 * kMs);
  est.update(none.rays, kIdentity, 399 * kMs);
  EXPECT_FALSE(est.estimate().lost);  // 299 ms without
  est.update(none.rays, kIdentity, 400 * kMs);
  EXPECT_TRUE(est.estimate().lost);  // 300 ms without
  EXPECT_TRUE(est.estimate().has_pivot);
  EXPECT_NEAR(est.estimate().p_o_w.x(), 1.0, 1e-9);  // last pivot kept for the supervisor
  // Recovery takes the new estimate at once (no hysteresis: the old pivot is stale).
  est.update(plane_fan(1.5).rays, kIdentity, 433 * kMs);
  EXPECT_FALSE(est.estimate().lost);
  EXPECT_NEAR(est.estimate().p_o_w.x(), 1.5, 1e-9);
  // Unconfident frames (too few inliers) count as "no estimate" as well.
  PlaneFan sparse = plane_fan(1.5);
  for (std::size_t i = 0; i < sparse.rays.size(); ++i) {
    sparse.buffer[i].valid = (i % 10 == 0);
  }
  est.update(sparse.rays, kIdentity, 600 * kMs);
  EXPECT_FALSE(est.estimate().measurement.confident);
  est.update(sparse.rays, kIdentity, 733 * kMs);
  EXPECT_TRUE(est.estimate().lost);
}

TEST(ObjectEstimatorFilter, RecentreTakesTheCurrentEstimateAtOnce) {
  ObjectEstimator est;
  std::int64_t t = 0;
  est.update(plane_fan(1.0).rays, kIdentity, t += 33 * kMs);
  est.update(plane_fan(1.2).rays, kIdentity, t += 33 * kMs);
  EXPECT_NEAR(est.estimate().p_o_w.x(), 1.0, 1e-9);
  est.request_recentre();
  est.update(plane_fan(1.2).rays, kIdentity, t += 33 * kMs);
  EXPECT_NEAR(est.estimate().p_o_w.x(), 1.2, 1e-9);
  // A request during a frame without an estimate waits for the next confident one.
  est.request_recentre();
  est.update(no_return().rays, kIdentity, t += 33 * kMs);
  EXPECT_NEAR(est.estimate().p_o_w.x(), 1.2, 1e-9);
  est.update(plane_fan(0.8).rays, kIdentity, t += 33 * kMs);
  EXPECT_NEAR(est.estimate().p_o_w.x(), 0.8, 1e-9);
  // Served once: the next far frame is an outlier again.
  est.update(plane_fan(1.1).rays, kIdentity, t += 33 * kMs);
  EXPECT_NEAR(est.estimate().p_o_w.x(), 0.8, 1e-9);
}

// The measurement overload (a frame measured elsewhere: orbit-depthd) is the same filter: the
// same frames give bit-identical estimates either way.
TEST(ObjectEstimatorFilter, MeasuredFramesGiveTheSameEstimatesAsRays) {
  ObjectEstimator from_rays;
  ObjectEstimator from_measurements;
  DepthWorkspace ws;
  std::int64_t t = 0;
  const Eigen::Isometry3d T = camera_pose({0.1, -0.2, 0.3}, deg(10), deg(-5));
  for (const double depth : {1.0, 1.01, 1.5, 1.5, 1.5, 0.9, 0.0}) {
    const PlaneFan f = depth > 0.0 ? plane_fan(depth) : no_return();
    t += 33 * kMs;
    const ObjectEstimate& a = from_rays.update(f.rays, T, t);
    const ObjectEstimate& b =
        from_measurements.update(measure_surface_point(from_rays.config(), f.rays, ws), T, t);
    ASSERT_EQ(a.p_o_w, b.p_o_w) << depth;
    ASSERT_EQ(a.lost, b.lost);
    ASSERT_EQ(a.pending_frames, b.pending_frames);
  }
}

// depth_offset puts the pivot behind the seen surface along the line of sight (DESIGN §4); the
// re-centre that takes a frame says so once.
TEST(ObjectEstimatorFilter, DepthOffsetPlacesThePivotBehindTheSurfaceAlongTheView) {
  ObjectEstimatorConfig c;
  c.depth_offset = 0.1;
  ObjectEstimator est(c);
  const Eigen::Isometry3d T = camera_pose({0.5, 0.5, 0.4}, deg(30), deg(-20));
  const ObjectEstimate& e = est.update(plane_fan(0.8).rays, T, 33 * kMs);
  ASSERT_TRUE(e.has_pivot);
  // The surface point on the axis is 0.8 m along {e} x; the pivot 0.9 m.
  EXPECT_LT((e.p_o_w - T * Eigen::Vector3d(0.9, 0.0, 0.0)).norm(), 1e-9);
  EXPECT_FALSE(e.recentred);
  est.request_recentre();
  EXPECT_TRUE(est.update(plane_fan(0.6).rays, T, 66 * kMs).recentred);
  EXPECT_LT((est.estimate().p_o_w - T * Eigen::Vector3d(0.7, 0.0, 0.0)).norm(), 1e-9);
  EXPECT_FALSE(est.update(plane_fan(0.6).rays, T, 99 * kMs).recentred);
  // A cancelled request is not carried out by a later frame.
  est.request_recentre();
  est.cancel_recentre();
  est.update(plane_fan(0.9).rays, T, 132 * kMs);
  EXPECT_LT((est.estimate().p_o_w - T * Eigen::Vector3d(0.7, 0.0, 0.0)).norm(), 1e-9);
  c.depth_offset = -0.01;
  EXPECT_EQ(c.validate(), "depth_offset: must be in [0, 1] m");
}

TEST(ObjectEstimatorFilter, NonFinitePoseIsNoEstimate) {
  ObjectEstimator est;
  Eigen::Isometry3d bad = kIdentity;
  bad.translation().x() = std::nan("");
  est.update(plane_fan(1.0).rays, bad, 0);
  EXPECT_FALSE(est.estimate().has_pivot);
  EXPECT_TRUE(est.estimate().p_o_w.allFinite());
}

// ---------------------------------------------------------------------------------------------
// Config and real-time properties

TEST(ObjectEstimatorConfig, DefaultsAreValidAndEachBadFieldIsNamed) {
  EXPECT_TRUE(ObjectEstimatorConfig{}.validate().empty());
  auto named = [](ObjectEstimatorConfig c, std::string_view key) {
    const std::string_view what = c.validate();
    EXPECT_NE(what.find(key), std::string_view::npos) << what;
  };
  ObjectEstimatorConfig c;
  c.roi_half_angle = 0.0;
  named(c, "roi_half_angle");
  c = {};
  c.roi_half_angle = std::nan("");
  named(c, "roi_half_angle");
  c = {};
  c.max_range = c.min_range;
  named(c, "max_range");
  c = {};
  c.mad_k = -1.0;
  named(c, "mad_k");
  c = {};
  c.max_band = c.min_band / 2;
  named(c, "max_band");
  c = {};
  c.min_inlier_fraction = 1.5;
  named(c, "min_inlier_fraction");
  c = {};
  c.min_inliers = 0;
  named(c, "min_inliers");
  c = {};
  c.max_spread = 0.0;
  named(c, "max_spread");
  c = {};
  c.jump_threshold = -0.1;
  named(c, "jump_threshold");
  c = {};
  c.jump_frames = 0;
  named(c, "jump_frames");
  c = {};
  c.filter_gain = 0.0;
  named(c, "filter_gain");
  c = {};
  c.lost_timeout_ns = 0;
  named(c, "lost_timeout_ns");
}

TEST(ObjectEstimatorRealTime, UpdateAllocatesNothing) {
  const Eigen::Isometry3d T = camera_pose({0.0, 0.0, 0.5}, 0.0, 0.0);
  const sim::Cube c{{0.8 + 0.15, 0.0, 0.5}, 0.3, deg(10)};
  const sim::Scene scene = cube_scene(c);
  auto r = std::make_unique<Render>();
  render(scene, T, 0.003, 21, *r);
  auto est = std::make_unique<ObjectEstimator>();
  // A full-capacity frame too (the bound of every loop).
  auto full = std::make_unique<RayBuffer>();
  for (DepthRay& ray : *full) {
    ray = {Eigen::Vector3d::UnitX(), 1.0, true};
  }
  long allocs = 0;
  {
    test::AllocationCounter counter;
    std::int64_t t = 0;
    for (int k = 0; k < 100; ++k) {
      est->update(r->rays, T, t += 33 * kMs);
      if (k % 10 == 0) {
        est->request_recentre();
        est->update(*full, T, t += 33 * kMs);
      }
    }
    allocs = counter.allocations();
  }
  EXPECT_EQ(allocs, 0);
  EXPECT_NE(std::string_view(test::allocation_counting_mechanism()), "none");
  EXPECT_TRUE(est->estimate().has_pivot);
}

}  // namespace
}  // namespace orbit::control
