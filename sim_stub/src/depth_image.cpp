// Synthetic depth images: one scene ray per pixel, converted to quantised z-depth.
#include "orbit/sim/depth_image.hpp"

#include <cmath>

#include "orbit/sim/ray_cast.hpp"

namespace orbit::sim {

DepthCamera depth_camera_from_fov(int width, int height, double hfov, double vfov) noexcept {
  DepthCamera c;
  c.width = width;
  c.height = height;
  c.fx = width / (2.0 * std::tan(hfov / 2.0));
  c.fy = height / (2.0 * std::tan(vfov / 2.0));
  c.cx = width / 2.0;
  c.cy = height / 2.0;
  return c;
}

bool render_depth_image(const Scene& scene, const Eigen::Isometry3d& T_w_e,
                        const DepthCamera& camera, const DepthImageNoise& noise, Rng& rng,
                        std::span<std::uint16_t> out, const PixelWindow& window) noexcept {
  const bool valid = camera.width > 0 && camera.height > 0 && camera.fx > 0.0 && camera.fy > 0.0 &&
                     std::isfinite(camera.cx) && std::isfinite(camera.cy) &&
                     camera.min_range >= 0.0 && camera.max_range > camera.min_range &&
                     camera.max_range < 65.0;
  if (!valid || out.size() < static_cast<std::size_t>(camera.width) *
                                 static_cast<std::size_t>(camera.height)) {
    return false;
  }
  // Optical frame (x right, y down, z forward) into {e} (x forward, y left, z up).
  Eigen::Matrix3d R_e_c;
  R_e_c << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::Matrix3d R_w_c = T_w_e.linear() * R_e_c;
  Ray ray;
  ray.origin = T_w_e.translation();
  // Rays beyond max_range / cos(edge angle) cannot give a z within range: cast a little farther.
  const double cast_limit = camera.max_range * 2.0;
  const auto inside = [](int x, int lo, int hi) { return x >= lo && x < hi; };
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const std::size_t index =
          static_cast<std::size_t>(v) * static_cast<std::size_t>(camera.width) +
          static_cast<std::size_t>(u);
      if (!inside(u, window.u_begin, window.u_end) || !inside(v, window.v_begin, window.v_end)) {
        out[index] = 0;
        continue;
      }
      const Eigen::Vector3d c((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
      const double c_norm = c.norm();
      ray.direction = R_w_c * (c / c_norm);
      const RayHit hit = cast_ray(scene, ray, cast_limit);
      // Draw the random numbers for every pixel, hit or not, so one pixel's content never
      // shifts another's noise.
      const double g = rng.gaussian();
      const double h = rng.uniform01();
      std::uint16_t mm = 0;
      if (hit.kind != HitKind::none && h > noise.hole_fraction) {
        double z = hit.distance / c_norm;  // along the ray -> along the optical axis
        z += noise.z_std_at_1m * z * z * g;
        if (z >= camera.min_range && z <= camera.max_range) {
          mm = static_cast<std::uint16_t>(std::lround(z * 1000.0));
        }
      }
      out[index] = mm;
    }
  }
  return true;
}

}  // namespace orbit::sim
