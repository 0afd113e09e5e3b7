// orbit-depthd's pipeline on rendered depth images (sim::render_depth_image): the paper's cube at
// known poses (0.4 to 1.0 m, tilted), with noise, holes, a background wall and a partial
// occlusion. The surface point on the optical axis must come out within 1 cm of the truth, which
// the test computes with its own ray/box intersection (slab method, not sim::ray_box).
#include "orbit/fw/depthd/depth_pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "orbit/hal/depth/depth_socket.hpp"
#include "orbit/sim/depth_image.hpp"
#include "orbit/sim/rng.hpp"
#include "orbit/sim/scene.hpp"
#include "orbit/test/allocation_counter.hpp"

namespace orbit::fw {
namespace {

constexpr double kTol = 0.01;  // m: issue 8's acceptance for the surface point

double deg(double d) {
  return d * std::numbers::pi / 180.0;
}

// config/scenarios/paper_case1.yaml: cube: {center: [1.0, 0.0, 0.1], edge: 0.2}.
sim::Cube paper_cube() {
  sim::Cube c;
  c.center = Eigen::Vector3d(1.0, 0.0, 0.1);
  c.edge = 0.2;
  return c;
}

// The camera looking at `target` from `distance` along its optical axis, the axis turned by yaw
// (about world z, positive to the left) and pitch (positive = looking down).
Eigen::Isometry3d look_at(const Eigen::Vector3d& target, double distance, double yaw,
                          double pitch) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                                .toRotationMatrix();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = target - distance * R.col(0);
  return T;
}

// Independent truth: the optical axis against the cube, slab method in the cube's frame. Returns
// the entry distance (the axis must start outside and hit).
double axis_cube_distance(const sim::Cube& c, const Eigen::Isometry3d& T_w_e) {
  const Eigen::Matrix3d R_w_b =
      Eigen::AngleAxisd(c.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d o = R_w_b.transpose() * (T_w_e.translation() - c.center);
  const Eigen::Vector3d d = R_w_b.transpose() * T_w_e.linear().col(0);
  double t_in = -1e9;
  double t_out = 1e9;
  for (int i = 0; i < 3; ++i) {
    const double h = c.edge / 2.0;
    if (std::abs(d[i]) < 1e-12) {
      EXPECT_LT(std::abs(o[i]), h);
      continue;
    }
    double t0 = (-h - o[i]) / d[i];
    double t1 = (h - o[i]) / d[i];
    if (t0 > t1) {
      std::swap(t0, t1);
    }
    t_in = std::max(t_in, t0);
    t_out = std::min(t_out, t1);
  }
  EXPECT_LT(t_in, t_out) << "the optical axis misses the cube";
  EXPECT_GT(t_in, 0.0) << "the camera is inside the cube";
  return t_in;
}

struct Case {
  std::string name;
  Eigen::Vector3d target;      // where the optical axis meets the cube (a point on the front face)
  double distance;             // m along the axis
  double yaw;                  // rad
  double pitch;                // rad
  double z_std_at_1m = 0.003;  // m: about twice a Carmine's at 1 m (pessimistic)
  double holes = 0.05;
  bool wall = false;      // a large cylinder 0.6 m behind the cube's front face
  bool occluder = false;  // a thin pole between the camera and the cube, off the axis
  bool floor = true;
  // The ROI (8 deg) reaches past the cube's edge onto a side face / the floor: the plane fit's
  // spread exceeds max_spread, so the estimator rightly withholds confidence; the point must
  // still be within the tolerance.
  bool edge_in_roi = false;
};

std::vector<Case> cases() {
  const Eigen::Vector3d face_centre(0.9, 0.0, 0.1);
  std::vector<Case> c;
  for (const double d : {0.4, 0.6, 0.8, 1.0}) {
    c.push_back(
        {"head_on_" + std::to_string(static_cast<int>(d * 100)) + "cm", face_centre, d, 0.0, 0.0});
  }
  c.push_back({"noise_free_0.7", face_centre, 0.7, 0.0, 0.0, 0.0, 0.0});
  c.push_back({"yaw_25_0.6", face_centre, 0.6, deg(25.0), 0.0});
  c.push_back({"yaw_m35_0.5", Eigen::Vector3d(0.9, 0.0, 0.1), 0.5, deg(-35.0), 0.0});
  c.push_back({"pitch_20_0.7", Eigen::Vector3d(0.9, 0.02, 0.12), 0.7, 0.0, deg(20.0)});
  c.push_back(
      {"yaw_15_pitch_30_0.5", Eigen::Vector3d(0.9, -0.03, 0.11), 0.5, deg(15.0), deg(30.0)});
  c.push_back({"off_centre_0.9", Eigen::Vector3d(0.9, 0.05, 0.06), 0.9, deg(-5.0), deg(5.0)});
  c.push_back({"holes_30_0.6", face_centre, 0.6, deg(10.0), 0.0, 0.003, 0.30});
  Case wall{"wall_1.0", face_centre, 1.0, 0.0, 0.0};
  wall.wall = true;
  c.push_back(wall);
  Case occl{"occluded_0.8", face_centre, 0.8, 0.0, 0.0};
  occl.occluder = true;
  c.push_back(occl);
  Case both{"wall_occluded_yaw_20_0.6", face_centre, 0.6, deg(20.0), deg(10.0)};
  both.wall = true;
  both.occluder = true;
  c.push_back(both);
  Case edge1{"edge_in_roi_yaw_m35_0.8", Eigen::Vector3d(0.9, 0.02, 0.1), 0.8, deg(-35.0), 0.0};
  edge1.edge_in_roi = true;
  c.push_back(edge1);
  Case edge2{"edge_in_roi_wall_occl_0.9", face_centre, 0.9, deg(20.0), deg(10.0)};
  edge2.wall = true;
  edge2.occluder = true;
  edge2.edge_in_roi = true;
  c.push_back(edge2);
  return c;
}

struct Rendered {
  sim::DepthCamera camera;
  std::vector<std::uint16_t> pixels;
};

// Only the ROI's bounding box is ray-cast (the pipeline reads nothing else): 0.14 rad on this
// camera is 81 px around the centre; 90 px leaves a margin. Keeps the suite fast under ASan.
const sim::PixelWindow kRoiWindow{320 - 90, 240 - 90, 320 + 91, 240 + 91};

Rendered render(const Case& k, std::uint64_t seed, const sim::PixelWindow& window = kRoiWindow) {
  sim::Scene scene;
  EXPECT_EQ(scene.set_cube(paper_cube()), sim::SceneResult::ok);
  scene.set_floor_enabled(k.floor);
  const Eigen::Isometry3d T = look_at(k.target, k.distance, k.yaw, k.pitch);
  if (k.wall) {
    // Radius 3 m, its near surface 0.6 m behind the face, across the view.
    EXPECT_EQ(scene.add_cylinder({0.9 + 0.6 + 3.0, 0.0, 3.0, sim::kInfiniteHeight}),
              sim::SceneResult::ok);
  }
  if (k.occluder) {
    // A 3 cm pole halfway, beside the axis: it hides a strip of the ROI, not the axis.
    const Eigen::Vector3d mid = T.translation() + 0.5 * k.distance * T.linear().col(0);
    const Eigen::Vector3d side = T.linear().col(1);  // {e} y: left
    const Eigen::Vector3d at = mid + 0.035 * side;
    EXPECT_EQ(scene.add_cylinder({at.x(), at.y(), 0.015, sim::kInfiniteHeight}),
              sim::SceneResult::ok);
  }
  Rendered r;
  r.camera = sim::depth_camera_from_fov(640, 480, deg(58.0), deg(45.0));
  r.camera.min_range = 0.35;
  r.camera.max_range = 4.0;
  r.pixels.resize(640 * 480);
  sim::Rng rng(seed);
  EXPECT_TRUE(
      sim::render_depth_image(scene, T, r.camera, {k.z_std_at_1m, k.holes}, rng, r.pixels, window));
  return r;
}

DepthIntrinsics intrinsics_of(const sim::DepthCamera& c) {
  return {c.fx, c.fy, c.cx, c.cy};
}

TEST(DepthPipeline, SurfacePointOnRenderedImagesWithin1cm) {
  double worst = 0.0;
  std::string worst_case;
  std::uint64_t seed = 100;
  for (const Case& k : cases()) {
    const Rendered img = render(k, ++seed);
    auto pipeline =
        std::make_unique<DepthPipeline>(DepthPipelineConfig{}, intrinsics_of(img.camera), 640, 480);
    const DepthFrameView frame{img.pixels.data(), 640, 480, 640, 123'000'000};
    const hal::DepthPacket& p = pipeline->process(frame, true, 0);
    const Eigen::Isometry3d T = look_at(k.target, k.distance, k.yaw, k.pitch);
    const double t = axis_cube_distance(paper_cube(), T);
    const Eigen::Vector3d truth_e(t, 0.0, 0.0);  // on the axis, in {e}
    const double err = (p.measurement.p_e - truth_e).norm();
    std::printf(
        "  %-26s truth %.4f m  est (%.4f %+.4f %+.4f)  err %.2f mm  roi %d valid %d "
        "inliers %d spread %.2f mm\n",
        k.name.c_str(), t, p.measurement.p_e.x(), p.measurement.p_e.y(), p.measurement.p_e.z(),
        err * 1e3, p.measurement.roi_rays, p.measurement.valid_rays, p.measurement.inliers,
        p.measurement.spread * 1e3);
    if (k.edge_in_roi) {
      EXPECT_GT(p.measurement.spread, DepthPipelineConfig{}.estimator.max_spread) << k.name;
    } else {
      EXPECT_TRUE(p.measurement.confident) << k.name;
    }
    EXPECT_TRUE(p.measurement.on_axis) << k.name;
    EXPECT_LT(err, kTol) << k.name;
    EXPECT_EQ(p.stamp_ns, 123'000'000);
    if (err > worst && !k.edge_in_roi) {
      worst = err;
      worst_case = k.name;
    }
  }
  std::printf("  worst error of the confident cases %.2f mm (%s)\n", worst * 1e3,
              worst_case.c_str());
}

// The image really contains what the cases claim: the rendered z-depth at the principal point
// equals the truth's z (the axis pixel's z-depth is its range), to the mm quantisation.
TEST(DepthPipeline, RenderedAxisPixelMatchesTheTruth) {
  Case k{"noise_free", Eigen::Vector3d(0.9, 0.01, 0.1), 0.65, deg(12.0), deg(-6.0), 0.0, 0.0};
  const Rendered img = render(k, 1, sim::PixelWindow{});  // the whole image
  const double t = axis_cube_distance(paper_cube(), look_at(k.target, k.distance, k.yaw, k.pitch));
  EXPECT_NEAR(img.pixels[240 * 640 + 320] * 1e-3, t, 0.0005 + 1e-9);
  // The windowed render is the full one inside the window and 0 outside.
  const Rendered win = render(k, 1);
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * 640 + static_cast<std::size_t>(u);
      const bool inside = u >= kRoiWindow.u_begin && u < kRoiWindow.u_end &&
                          v >= kRoiWindow.v_begin && v < kRoiWindow.v_end;
      ASSERT_EQ(win.pixels[i], inside ? img.pixels[i] : 0) << u << " " << v;
    }
  }
}

// Pixels are z-depth, not range along the pixel's ray: a face square to the axis at 0.6 m reads
// 600 mm in every pixel that sees it, however far off the axis.
TEST(DepthPipeline, RenderedPixelsAreZDepth) {
  Case k{"square", Eigen::Vector3d(0.9, 0.0, 0.1), 0.6, 0.0, 0.0, 0.0, 0.0};
  k.floor = false;
  const Rendered img = render(k, 1);
  int face = 0;
  for (int v = kRoiWindow.v_begin; v < kRoiWindow.v_end; ++v) {
    for (int u = kRoiWindow.u_begin; u < kRoiWindow.u_end; ++u) {
      const std::uint16_t mm =
          img.pixels[static_cast<std::size_t>(v) * 640 + static_cast<std::size_t>(u)];
      // The face spans +-0.1 m at 0.6 m: +-96 px horizontally, all of the window.
      ASSERT_EQ(mm, 600) << u << " " << v;
      ++face;
    }
  }
  EXPECT_EQ(face, 181 * 181);
}

TEST(DepthPipeline, NoObjectInViewIsNotConfident) {
  sim::Scene scene;
  scene.set_floor_enabled(false);  // nothing at all: every pixel is a hole
  const sim::DepthCamera cam = sim::depth_camera_from_fov(640, 480, deg(58.0), deg(45.0));
  std::vector<std::uint16_t> pixels(640 * 480, 1);
  sim::Rng rng(3);
  ASSERT_TRUE(sim::render_depth_image(scene, Eigen::Isometry3d::Identity(), cam, {}, rng, pixels,
                                      kRoiWindow));
  EXPECT_TRUE(std::all_of(pixels.begin(), pixels.end(), [](std::uint16_t p) { return p == 0; }));
  DepthPipeline pipeline({}, intrinsics_of(cam), 640, 480);
  const hal::DepthPacket& p = pipeline.process({pixels.data(), 640, 480, 640, 5}, true, 0);
  EXPECT_FALSE(p.measurement.confident);
  EXPECT_GT(p.measurement.roi_rays, 0);
  EXPECT_EQ(p.measurement.valid_rays, 0);
  // A frame of another size: no rays at all, not confident.
  const hal::DepthPacket& q = pipeline.process({pixels.data(), 320, 240, 320, 6}, true, 0);
  EXPECT_FALSE(q.measurement.confident);
  EXPECT_EQ(q.measurement.roi_rays, 0);
}

TEST(DepthPipeline, PacketFieldsAndNoAllocationPerFrame) {
  const Case k{"alloc", Eigen::Vector3d(0.9, 0.0, 0.1), 0.6, 0.0, 0.0};
  const Rendered img = render(k, 9);
  DepthPipelineConfig cfg;
  cfg.session = 0xBEEF;
  auto pipeline = std::make_unique<DepthPipeline>(cfg, intrinsics_of(img.camera), 640, 480);
  EXPECT_LE(pipeline->plan().count, control::kMaxDepthRays);
  // 0.14 rad on a Carmine (fx 577 px): a disc of radius 81 px, about 20600 pixels; stride 5
  // would keep about 830, stride 6 keeps 581.
  EXPECT_EQ(pipeline->plan().stride, 6);
  EXPECT_EQ(pipeline->plan().count, 581);
  long allocations = 0;
  {
    test::AllocationCounter counter;
    for (int i = 0; i < 20; ++i) {
      (void)pipeline->process({img.pixels.data(), 640, 480, 640, 1000 + i}, i % 2 == 0,
                              static_cast<std::uint32_t>(i));
    }
    allocations = counter.allocations();
  }
  EXPECT_EQ(allocations, 0);
  const hal::DepthPacket& p = pipeline->packet();
  EXPECT_EQ(p.session, 0xBEEFu);
  EXPECT_EQ(p.sequence, 19u);
  EXPECT_EQ(p.stamp_ns, 1019);
  EXPECT_FALSE(p.device_ok);
  EXPECT_EQ(p.frames_dropped, 19u);
  // The packet it makes passes the receiver's checks.
  hal::DepthPacketBytes bytes{};
  hal::encode(p, bytes);
  hal::DepthPacket back;
  EXPECT_EQ(hal::decode(bytes, back), hal::DepthDecodeError::none);
}

// What orbitd's cycle reads is what depthd measured: image -> pipeline -> socket -> reading.
TEST(DepthPipeline, EndToEndThroughTheSocket) {
  const Case k{"e2e", Eigen::Vector3d(0.9, 0.03, 0.08), 0.7, deg(8.0), deg(4.0)};
  const Rendered img = render(k, 21);
  char dir[] = "/tmp/orbit_depth_e2e_XXXXXX";
  ASSERT_NE(::mkdtemp(dir), nullptr);
  const std::string path = std::string(dir) + "/depth.sock";
  {
    hal::DepthSocketReceiver rx(path);
    hal::DepthSocketSender tx(path);
    auto pipeline =
        std::make_unique<DepthPipeline>(DepthPipelineConfig{}, intrinsics_of(img.camera), 640, 480);
    hal::ObjectPointReading reading;
    for (int i = 0; i < 3; ++i) {
      const hal::DepthPacket& p =
          pipeline->process({img.pixels.data(), 640, 480, 640, 5'000'000 + i}, true, 0);
      ASSERT_EQ(tx.send(p), hal::DepthSendResult::sent);
    }
    ASSERT_EQ(rx.read(reading), hal::IoResult::ok);
    EXPECT_EQ(reading.sequence, 2u);
    EXPECT_EQ(reading.stamp_ns, 5'000'002);
    EXPECT_EQ(reading.measurement.p_e, pipeline->packet().measurement.p_e);
    EXPECT_TRUE(reading.measurement.confident);
    const double t =
        axis_cube_distance(paper_cube(), look_at(k.target, k.distance, k.yaw, k.pitch));
    EXPECT_LT((reading.measurement.p_e - Eigen::Vector3d(t, 0.0, 0.0)).norm(), kTol);
  }
  ::rmdir(dir);
}

TEST(DepthPipeline, BadConfigurationThrows) {
  const DepthIntrinsics k = intrinsics_from_fov(640, 480, deg(58.0), deg(45.0));
  DepthPipelineConfig cfg;
  cfg.estimator.roi_half_angle = -1.0;
  EXPECT_THROW(DepthPipeline(cfg, k, 640, 480), std::invalid_argument);
  cfg = {};
  cfg.max_rays = 0;
  EXPECT_THROW(DepthPipeline(cfg, k, 640, 480), std::invalid_argument);
  EXPECT_THROW(DepthPipeline({}, k, 0, 480), std::invalid_argument);
}

}  // namespace
}  // namespace orbit::fw
