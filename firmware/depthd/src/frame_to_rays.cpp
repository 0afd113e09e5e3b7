// Depth image -> DepthRays of the region of interest (see frame_to_rays.hpp for the frames).
#include "orbit/fw/depthd/frame_to_rays.hpp"

#include <cmath>

namespace orbit::fw {

Eigen::Matrix3d optical_to_sensor() noexcept {
  Eigen::Matrix3d R_e_c;
  R_e_c << 0, 0, 1,  //
      -1, 0, 0,      //
      0, -1, 0;
  return R_e_c;
}

Eigen::Vector3d pixel_direction_e(const DepthIntrinsics& k, double u, double v) noexcept {
  const Eigen::Vector3d c((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
  return optical_to_sensor() * c.normalized();
}

namespace {

// Pixels of the grid with this stride inside the ROI; fills the plan when fill is set.
int select(const DepthIntrinsics& k, int width, int height, double tan2, int stride, int u0, int v0,
           int limit, RayPlan* plan) noexcept {
  const Eigen::Matrix3d R_e_c = optical_to_sensor();
  // Grid indices from the centre pixel outwards to the image border.
  const int i_lo = -(u0 / stride);
  const int i_hi = (width - 1 - u0) / stride;
  const int j_lo = -(v0 / stride);
  const int j_hi = (height - 1 - v0) / stride;
  int n = 0;
  for (int j = j_lo; j <= j_hi; ++j) {
    const int v = v0 + j * stride;
    const double y = (v - k.cy) / k.fy;
    if (y * y > tan2) {
      continue;
    }
    for (int i = i_lo; i <= i_hi; ++i) {
      const int u = u0 + i * stride;
      const double x = (u - k.cx) / k.fx;
      if (x * x + y * y > tan2) {
        continue;
      }
      if (n >= limit) {
        return n + 1;  // over the limit: the exact count does not matter
      }
      if (plan != nullptr) {
        const Eigen::Vector3d c(x, y, 1.0);
        const double norm = c.norm();
        const auto s = static_cast<std::size_t>(n);
        plan->u[s] = u;
        plan->v[s] = v;
        plan->d_e[s] = R_e_c * (c / norm);
        plan->metres_per_mm[s] = norm / 1000.0;
      }
      ++n;
    }
  }
  return n;
}

}  // namespace

std::string_view build_ray_plan(const DepthIntrinsics& k, int width, int height,
                                const RayPlanConfig& config, RayPlan& plan) noexcept {
  if (width <= 0 || height <= 0 || width > 8192 || height > 8192) {
    return "image size: need 1..8192 x 1..8192 pixels";
  }
  if (!(std::isfinite(k.fx) && std::isfinite(k.fy) && k.fx > 0.0 && k.fy > 0.0 &&
        std::isfinite(k.cx) && std::isfinite(k.cy))) {
    return "intrinsics: need finite fx, fy > 0 and finite cx, cy";
  }
  if (!(config.roi_half_angle > 0.0 && config.roi_half_angle < 1.5)) {
    return "roi_half_angle: need (0, 1.5) rad";
  }
  if (config.max_rays < 1 || config.max_rays > control::kMaxDepthRays) {
    return "max_rays: need 1..768";
  }
  const double t = std::tan(config.roi_half_angle);
  const double tan2 = t * t;
  const auto clamp_px = [](double c, int size) {
    const long r = std::lround(c);
    return static_cast<int>(r < 0 ? 0 : (r > size - 1 ? size - 1 : r));
  };
  const int u0 = clamp_px(k.cx, width);
  const int v0 = clamp_px(k.cy, height);
  // The smallest stride that fits: at most max(width, height) strides are tried.
  const int max_stride = width > height ? width : height;
  for (int stride = 1; stride <= max_stride; ++stride) {
    const int n = select(k, width, height, tan2, stride, u0, v0, config.max_rays, nullptr);
    if (n == 0) {
      return "roi_half_angle: the region of interest holds no pixel of the image";
    }
    if (n <= config.max_rays) {
      plan.width = width;
      plan.height = height;
      plan.stride = stride;
      plan.count = select(k, width, height, tan2, stride, u0, v0, config.max_rays, &plan);
      return {};
    }
  }
  return "max_rays: no grid stride fits";  // unreachable: stride max_stride keeps one pixel
}

int frame_to_rays(const RayPlan& plan, const DepthFrameView& frame,
                  std::span<control::DepthRay> out) noexcept {
  if (frame.pixels == nullptr || frame.width != plan.width || frame.height != plan.height ||
      frame.stride < frame.width || out.size() < static_cast<std::size_t>(plan.count)) {
    return 0;
  }
  for (int i = 0; i < plan.count; ++i) {
    const auto s = static_cast<std::size_t>(i);
    const std::uint16_t mm =
        frame.pixels[static_cast<std::size_t>(plan.v[s]) * static_cast<std::size_t>(frame.stride) +
                     static_cast<std::size_t>(plan.u[s])];
    control::DepthRay& r = out[s];
    r.d_e = plan.d_e[s];
    r.valid = mm != 0;
    r.range = r.valid ? mm * plan.metres_per_mm[s] : 0.0;
  }
  return plan.count;
}

}  // namespace orbit::fw
