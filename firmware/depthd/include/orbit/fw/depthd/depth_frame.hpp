// One depth image as orbit-depthd's pipeline sees it: a view of W x H uint16 millimetres of
// z-depth (OpenNI2 PIXEL_FORMAT_DEPTH_1_MM: distance along the optical axis; 0 = no measurement),
// the pinhole intrinsics, and the frame's CLOCK_MONOTONIC stamp. The view does not own the pixels.
#pragma once

#include <cmath>
#include <cstdint>

namespace orbit::fw {

// Pinhole intrinsics in pixels: pixel (u, v) (u right, v down) looks along the optical-frame
// direction ((u - cx) / fx, (v - cy) / fy, 1) (x right, y down, z forward).
struct DepthIntrinsics {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
};

// What OpenNI2 reports is the stream's horizontal and vertical field of view; its own
// depth-to-world conversion (CoordinateConverter) uses exactly fx = W / (2 tan(hfov / 2)) and
// cx = W / 2, so we do too.
inline DepthIntrinsics intrinsics_from_fov(int width, int height, double hfov,
                                           double vfov) noexcept {
  return {width / (2.0 * std::tan(hfov / 2.0)), height / (2.0 * std::tan(vfov / 2.0)), width / 2.0,
          height / 2.0};
}

struct DepthFrameView {
  const std::uint16_t* pixels = nullptr;  // row v starts at pixels + v * stride
  int width = 0;
  int height = 0;
  int stride = 0;             // pixels per row (>= width)
  std::int64_t stamp_ns = 0;  // CLOCK_MONOTONIC time of the frame
};

}  // namespace orbit::fw
