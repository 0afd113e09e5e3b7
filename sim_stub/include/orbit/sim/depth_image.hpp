// A synthetic depth image of the scene, as an OpenNI2 depth stream delivers it: W x H pixels of
// uint16 millimetres of *z-depth* (distance along the optical axis, not along the pixel's ray),
// 0 = no measurement. For testing orbit-depthd's pipeline (frame -> rays -> estimate) on images.
//
// Camera model: pinhole, pixel (u, v) (u to the right, v down, row-major, index v * W + u) looks
// along the optical-frame direction c = ((u - cx) / fx, (v - cy) / fy, 1) (x right, y down, z
// forward). The sensor frame {e} of the project has x forward, y left, z up, so
//   d_e = R_e_c c,  R_e_c = [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]   (e_x = c_z, e_y = -c_x, e_z =
//   -c_y)
// and the scene ray is T_w_e applied to d_e / |d_e|.
#pragma once

#include <cstdint>
#include <span>

#include <Eigen/Geometry>

#include "orbit/sim/rng.hpp"
#include "orbit/sim/scene.hpp"

namespace orbit::sim {

struct DepthCamera {
  int width = 640;
  int height = 480;
  double fx = 0.0;         // px
  double fy = 0.0;         // px
  double cx = 0.0;         // px
  double cy = 0.0;         // px
  double min_range = 0.4;  // m of z-depth: nearer surfaces give 0 (a PrimeSense's near limit)
  double max_range = 4.0;  // m of z-depth: farther ones give 0
};

// OpenNI2's convention for a stream that reports only its fields of view: fx = W / (2 tan(hfov/2)),
// cx = W / 2 (and the same for y). The PrimeSense Carmine / Xtion: 58 x 45 deg.
DepthCamera depth_camera_from_fov(int width, int height, double hfov, double vfov) noexcept;

struct DepthImageNoise {
  // Gaussian z noise sigma at 1 m of depth, growing with z^2 (structured light: Khoshelham and
  // Elberink 2012 report the random error growing quadratically with distance).
  double z_std_at_1m = 0.0;    // m
  double hole_fraction = 0.0;  // [0, 1]: pixels set to 0 at random (speckle, dark spots)
};

// The pixels to ray-cast: u in [u_begin, u_end), v in [v_begin, v_end), clamped to the image;
// the others are set to 0. A test that reads only a region (orbit-depthd's ROI) renders only it:
// ray casting is the cost.
struct PixelWindow {
  int u_begin = 0;
  int v_begin = 0;
  int u_end = 1 << 30;
  int v_end = 1 << 30;
};

// Renders into out (width * height values, row-major); returns false (out untouched) when out is
// too small or the camera is invalid. rng supplies noise and holes (a fixed seed: a fixed image).
bool render_depth_image(const Scene& scene, const Eigen::Isometry3d& T_w_e,
                        const DepthCamera& camera, const DepthImageNoise& noise, Rng& rng,
                        std::span<std::uint16_t> out, const PixelWindow& window = {}) noexcept;

}  // namespace orbit::sim
