// Depth image -> the DepthRays of the region of interest around the optical axis, the input of
// control::measure_surface_point.
//
// Frames: the camera's optical frame {c} has x right, y down, z forward (image u right, v down);
// the project's sensor frame {e} has x forward (the optical axis), y left, z up. So
//   e_x = c_z, e_y = -c_x, e_z = -c_y,   d_e = R_e_c d_c,
//   R_e_c = | 0  0  1 |
//           |-1  0  0 |
//           | 0 -1  0 |     (det +1: a proper rotation).
// A pixel (u, v) has c = ((u - cx) / fx, (v - cy) / fy, 1); its angle from the axis is
// atan(|(c_x, c_y)|). A depth value is z-depth, so the range along the pixel's ray is z |c|.
//
// The plan (init time) selects the pixels: a square grid with stride s centred on the pixel
// nearest the principal point, keeping the pixels within roi_half_angle of the axis; s is the
// smallest stride that keeps at most max_rays pixels. Per frame (real-time safe: noexcept, no
// heap, at most kMaxDepthRays pixels) the ranges are read at those pixels.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include <Eigen/Core>

#include "orbit/control/object_estimator.hpp"
#include "orbit/fw/depthd/depth_frame.hpp"

namespace orbit::fw {

// The rotation above, {c} -> {e}.
Eigen::Matrix3d optical_to_sensor() noexcept;

// Unit direction in {e} of pixel (u, v) (pixel centres at integer coordinates).
Eigen::Vector3d pixel_direction_e(const DepthIntrinsics& k, double u, double v) noexcept;

struct RayPlanConfig {
  double roi_half_angle = 0.14;           // rad: as ObjectEstimatorConfig's (or a little more)
  int max_rays = control::kMaxDepthRays;  // 1..kMaxDepthRays
};

struct RayPlan {
  int width = 0;
  int height = 0;
  int stride = 1;  // grid step in pixels
  int count = 0;   // rays, <= max_rays
  std::array<std::int32_t, control::kMaxDepthRays> u{};
  std::array<std::int32_t, control::kMaxDepthRays> v{};
  std::array<Eigen::Vector3d, control::kMaxDepthRays> d_e{};   // unit, {e}
  std::array<double, control::kMaxDepthRays> metres_per_mm{};  // |c| / 1000: z mm -> range m
};

// Empty on success; otherwise what is wrong (init time). Fails when the ROI holds no pixel.
std::string_view build_ray_plan(const DepthIntrinsics& intrinsics, int width, int height,
                                const RayPlanConfig& config, RayPlan& plan) noexcept;

// The plan's rays with this frame's ranges (0 mm -> a hole, valid = false). Returns the rays
// written (plan.count), or 0 when the frame's size is not the plan's or out is too small.
int frame_to_rays(const RayPlan& plan, const DepthFrameView& frame,
                  std::span<control::DepthRay> out) noexcept;

}  // namespace orbit::fw
