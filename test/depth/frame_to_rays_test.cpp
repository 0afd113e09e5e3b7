// Depth image -> ROI rays: the optical-frame rotation, pixel directions against an independent
// angle computation, ROI selection by brute force, the subsampling bound, ranges from z-depth.
#include "orbit/fw/depthd/frame_to_rays.hpp"

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

namespace orbit::fw {
namespace {

double deg(double d) {
  return d * std::numbers::pi / 180.0;
}

// A PrimeSense Carmine / Xtion depth stream: 640 x 480, 58 x 45 degrees.
DepthIntrinsics carmine() {
  return intrinsics_from_fov(640, 480, deg(58.0), deg(45.0));
}

TEST(FrameToRays, OpticalFrameRotation) {
  const Eigen::Matrix3d R = optical_to_sensor();
  EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
  // Forward (optical z) is {e} x, image right (optical x) is {e} -y (y is left), image down
  // (optical y) is {e} -z (z is up).
  EXPECT_EQ(R * Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
  EXPECT_EQ(R * Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY());
  EXPECT_EQ(R * Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitZ());
}

TEST(FrameToRays, PixelDirectionsAgainstAngles) {
  const DepthIntrinsics k = carmine();
  EXPECT_NEAR(k.fx, 320.0 / std::tan(deg(29.0)), 1e-9);
  EXPECT_NEAR(k.cx, 320.0, 0.0);
  // The principal point looks along the optical axis.
  EXPECT_NEAR((pixel_direction_e(k, k.cx, k.cy) - Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-15);
  // The left image border is half the horizontal FOV to the left (+y), the top border half the
  // vertical FOV up (+z).
  const Eigen::Vector3d left = pixel_direction_e(k, 0.0, k.cy);
  EXPECT_NEAR(std::atan2(left.y(), left.x()), deg(29.0), 1e-12);
  EXPECT_NEAR(left.z(), 0.0, 1e-15);
  const Eigen::Vector3d top = pixel_direction_e(k, k.cx, 0.0);
  EXPECT_NEAR(std::atan2(top.z(), top.x()), deg(22.5), 1e-12);
  for (const double u : {0.0, 17.0, 200.0, 320.0, 411.0, 639.0}) {
    for (const double v : {0.0, 55.0, 240.0, 333.0, 479.0}) {
      const Eigen::Vector3d d = pixel_direction_e(k, u, v);
      EXPECT_NEAR(d.norm(), 1.0, 1e-14);
      EXPECT_GT(d.x(), 0.0);
      // Horizontal and vertical angles (projections onto {e}'s x-y and x-z planes).
      EXPECT_NEAR(std::atan2(d.y(), d.x()), -std::atan((u - k.cx) / k.fx), 1e-12);
      EXPECT_NEAR(std::atan2(d.z(), d.x()), -std::atan((v - k.cy) / k.fy), 1e-12);
      // Angle from the optical axis.
      const double off = std::hypot((u - k.cx) / k.fx, (v - k.cy) / k.fy);
      EXPECT_NEAR(std::acos(std::min(1.0, d.x())), std::atan(off), 1e-7);
    }
  }
}

bool in_roi(const DepthIntrinsics& k, int u, int v, double half_angle) {
  const double off = std::hypot((u - k.cx) / k.fx, (v - k.cy) / k.fy);
  return std::atan(off) <= half_angle + 1e-12;
}

TEST(FrameToRays, RoiSelectionByBruteForce) {
  const DepthIntrinsics k = carmine();
  const double half = deg(1.2);  // small enough for stride 1 (about 460 pixels)
  auto plan = std::make_unique<RayPlan>();
  ASSERT_TRUE(build_ray_plan(k, 640, 480, {half, 768}, *plan).empty());
  EXPECT_EQ(plan->stride, 1);
  int expected = 0;
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      expected += in_roi(k, u, v, half) ? 1 : 0;
    }
  }
  EXPECT_EQ(plan->count, expected);
  EXPECT_GT(expected, 100);
  for (int i = 0; i < plan->count; ++i) {
    const auto s = static_cast<std::size_t>(i);
    EXPECT_TRUE(in_roi(k, plan->u[s], plan->v[s], half));
    EXPECT_NEAR((plan->d_e[s] - pixel_direction_e(k, plan->u[s], plan->v[s])).norm(), 0.0, 1e-15);
    EXPECT_LE(std::acos(std::min(1.0, plan->d_e[s].x())), half + 1e-7);
  }
}

TEST(FrameToRays, SubsamplingBoundAndMinimalStride) {
  const DepthIntrinsics k = carmine();
  for (const double half_deg : {4.0, 8.0, 15.0, 25.0}) {
    for (const int max_rays : {768, 300, 50, 1}) {
      auto plan = std::make_unique<RayPlan>();
      ASSERT_TRUE(build_ray_plan(k, 640, 480, {deg(half_deg), max_rays}, *plan).empty());
      EXPECT_LE(plan->count, max_rays);
      EXPECT_GE(plan->count, 1);
      // The grid through the centre pixel (320, 240) with this stride, counted independently;
      // one stride finer would not fit.
      const auto grid_count = [&](int s) {
        int n = 0;
        for (int v = 240 % s; v < 480; v += s) {
          for (int u = 320 % s; u < 640; u += s) {
            n += in_roi(k, u, v, deg(half_deg)) ? 1 : 0;
          }
        }
        return n;
      };
      EXPECT_EQ(plan->count, grid_count(plan->stride)) << half_deg << " " << max_rays;
      if (plan->stride > 1) {
        EXPECT_GT(grid_count(plan->stride - 1), max_rays) << half_deg << " " << max_rays;
      }
      // The optical axis pixel is always one of them.
      bool centre = false;
      for (int i = 0; i < plan->count; ++i) {
        centre |= plan->u[static_cast<std::size_t>(i)] == 320 &&
                  plan->v[static_cast<std::size_t>(i)] == 240;
      }
      EXPECT_TRUE(centre);
    }
  }
}

TEST(FrameToRays, RangesFromZDepthAndHoles) {
  const DepthIntrinsics k = carmine();
  auto plan = std::make_unique<RayPlan>();
  ASSERT_TRUE(build_ray_plan(k, 640, 480, {deg(10.0), 768}, *plan).empty());
  // A wall perpendicular to the axis at 1.234 m: every pixel reads 1234 mm of z-depth; the
  // column u = 320 is a hole.
  std::vector<std::uint16_t> image(640 * 480, 1234);
  for (int v = 0; v < 480; ++v) {
    image[static_cast<std::size_t>(v) * 640 + 320] = 0;
  }
  DepthFrameView frame{image.data(), 640, 480, 640, 42};
  std::vector<control::DepthRay> rays(control::kMaxDepthRays);
  ASSERT_EQ(frame_to_rays(*plan, frame, rays), plan->count);
  int holes = 0;
  for (int i = 0; i < plan->count; ++i) {
    const control::DepthRay& r = rays[static_cast<std::size_t>(i)];
    if (plan->u[static_cast<std::size_t>(i)] == 320) {
      EXPECT_FALSE(r.valid);
      EXPECT_EQ(r.range, 0.0);
      ++holes;
      continue;
    }
    ASSERT_TRUE(r.valid);
    const Eigen::Vector3d p = r.range * r.d_e;
    EXPECT_NEAR(p.x(), 1.234, 1e-12);  // the point lies on the wall
    EXPECT_GT(r.range, 1.234 - 1e-12);
  }
  EXPECT_GT(holes, 0);

  // A frame with row padding (stride > width) reads the same pixels.
  std::vector<std::uint16_t> padded(700 * 480, 999);
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      padded[static_cast<std::size_t>(v) * 700 + static_cast<std::size_t>(u)] =
          image[static_cast<std::size_t>(v) * 640 + static_cast<std::size_t>(u)];
    }
  }
  std::vector<control::DepthRay> rays2(control::kMaxDepthRays);
  ASSERT_EQ(frame_to_rays(*plan, {padded.data(), 640, 480, 700, 42}, rays2), plan->count);
  for (int i = 0; i < plan->count; ++i) {
    EXPECT_EQ(rays2[static_cast<std::size_t>(i)].range, rays[static_cast<std::size_t>(i)].range);
  }

  // Wrong size, null pixels or a short output: nothing.
  EXPECT_EQ(frame_to_rays(*plan, {image.data(), 320, 240, 320, 0}, rays), 0);
  EXPECT_EQ(frame_to_rays(*plan, {nullptr, 640, 480, 640, 0}, rays), 0);
  EXPECT_EQ(frame_to_rays(*plan, frame, std::span<control::DepthRay>(rays.data(), 3)), 0);
}

TEST(FrameToRays, PlanRejectsBadInput) {
  auto plan = std::make_unique<RayPlan>();
  const DepthIntrinsics k = carmine();
  EXPECT_FALSE(build_ray_plan(k, 0, 480, {}, *plan).empty());
  EXPECT_FALSE(build_ray_plan({0.0, 500.0, 320.0, 240.0}, 640, 480, {}, *plan).empty());
  EXPECT_FALSE(build_ray_plan({NAN, 500.0, 320.0, 240.0}, 640, 480, {}, *plan).empty());
  EXPECT_FALSE(build_ray_plan(k, 640, 480, {0.0, 768}, *plan).empty());
  EXPECT_FALSE(build_ray_plan(k, 640, 480, {0.1, 0}, *plan).empty());
  EXPECT_FALSE(build_ray_plan(k, 640, 480, {0.1, 769}, *plan).empty());
  // Principal point far outside the image: the ROI holds no pixel.
  EXPECT_FALSE(build_ray_plan({500.0, 500.0, 5000.0, 240.0}, 640, 480, {0.05, 768}, *plan).empty());
}

}  // namespace
}  // namespace orbit::fw
