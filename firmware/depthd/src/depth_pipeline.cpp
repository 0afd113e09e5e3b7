// orbit-depthd's per-frame work: frame -> rays -> estimate -> packet.
#include "orbit/fw/depthd/depth_pipeline.hpp"

#include <time.h>
#include <unistd.h>

#include <span>
#include <stdexcept>
#include <string>

namespace orbit::fw {

DepthPipeline::DepthPipeline(const DepthPipelineConfig& config, const DepthIntrinsics& intrinsics,
                             int width, int height)
    : estimator_(config.estimator) {
  const std::string_view bad = estimator_.validate();
  if (!bad.empty()) {
    throw std::invalid_argument("estimator: " + std::string(bad));
  }
  const std::string_view plan_error = build_ray_plan(
      intrinsics, width, height, {estimator_.roi_half_angle, config.max_rays}, plan_);
  if (!plan_error.empty()) {
    throw std::invalid_argument(std::string(plan_error));
  }
  packet_.session = config.session;
}

const hal::DepthPacket& DepthPipeline::process(const DepthFrameView& frame, bool device_ok,
                                               std::uint32_t frames_dropped) noexcept {
  const int n = frame_to_rays(plan_, frame, rays_);
  packet_.sequence = next_sequence_++;
  packet_.stamp_ns = frame.stamp_ns;
  packet_.device_ok = device_ok;
  packet_.frames_dropped = frames_dropped;
  // A frame of the wrong size gives no rays: an empty, not confident measurement.
  packet_.measurement = control::measure_surface_point(
      estimator_, std::span<const control::DepthRay>(rays_.data(), static_cast<std::size_t>(n)),
      ws_);
  return packet_;
}

std::uint32_t new_depth_session() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  std::uint64_t x = static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000u +
                    static_cast<std::uint64_t>(ts.tv_nsec) +
                    (static_cast<std::uint64_t>(::getpid()) << 40);
  x ^= x >> 33;  // a 64-bit finaliser (murmur3's): nearby inputs give unrelated sessions
  x *= 0xFF51AFD7ED558CCDull;
  x ^= x >> 33;
  return static_cast<std::uint32_t>(x);
}

}  // namespace orbit::fw
