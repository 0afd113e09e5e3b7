// Measures orbit-depthd's per-frame cost on this machine: a rendered 640 x 480 image of the
// paper's cube -> ROI rays -> estimate -> packet -> sendto() to a bound receiver (drained after
// each frame, outside the timed span). Prints p50 / p99 / max over N frames.
// usage: depth_pipeline_timing [frames=3000]
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "orbit/fw/depthd/depth_pipeline.hpp"
#include "orbit/hal/depth/depth_socket.hpp"
#include "orbit/sim/depth_image.hpp"

int main(int argc, char** argv) {
  using namespace orbit;
  const int frames = argc > 1 ? std::atoi(argv[1]) : 3000;
  if (frames < 1) {
    std::fprintf(stderr, "usage: depth_pipeline_timing [frames]\n");
    return 1;
  }
  const double deg = std::numbers::pi / 180.0;
  sim::Scene scene;
  (void)scene.set_cube({Eigen::Vector3d(1.0, 0.0, 0.1), 0.2, 0.0});
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.3, 0.0, 0.1);
  sim::DepthCamera cam = sim::depth_camera_from_fov(640, 480, 58.0 * deg, 45.0 * deg);
  std::vector<std::uint16_t> pixels(640 * 480);
  sim::Rng rng(1);
  sim::render_depth_image(scene, T, cam, {0.003, 0.05}, rng, pixels);

  const std::string path = "/tmp/orbit_depth_timing_" + std::to_string(::getpid()) + ".sock";
  hal::DepthSocketReceiver rx(path);
  hal::DepthSocketSender tx(path);
  auto pipeline = std::make_unique<fw::DepthPipeline>(
      fw::DepthPipelineConfig{}, fw::DepthIntrinsics{cam.fx, cam.fy, cam.cx, cam.cy}, 640, 480);
  std::vector<double> us(static_cast<std::size_t>(frames));
  hal::ObjectPointReading reading;
  int confident = 0;
  for (int i = 0; i < frames; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const hal::DepthPacket& p = pipeline->process({pixels.data(), 640, 480, 640, i}, true, 0);
    tx.send(p);
    const auto t1 = std::chrono::steady_clock::now();
    us[static_cast<std::size_t>(i)] = std::chrono::duration<double, std::micro>(t1 - t0).count();
    confident += p.measurement.confident ? 1 : 0;
    (void)rx.read(reading);
  }
  std::sort(us.begin(), us.end());
  const auto pct = [&](double q) {
    return us[std::min(us.size() - 1,
                       static_cast<std::size_t>(q * static_cast<double>(us.size())))];
  };
  std::printf(
      "frame -> packet -> sendto, 640x480, %d rays (stride %d), %d frames: p50 %.1f us, "
      "p99 %.1f us, max %.1f us; %d confident, %llu sent, %llu received\n",
      pipeline->plan().count, pipeline->plan().stride, frames, pct(0.5), pct(0.99), us.back(),
      confident, static_cast<unsigned long long>(tx.counters().sent),
      static_cast<unsigned long long>(rx.counters().accepted));
  return 0;
}
