// orbit-depthd's per-frame work, without the camera and the socket: frame -> ROI rays ->
// control::measure_surface_point -> the DepthPacket to publish. One frame's process() is
// noexcept, allocation-free and bounded by kMaxDepthRays rays.
#pragma once

#include <array>
#include <cstdint>

#include "orbit/control/object_estimator.hpp"
#include "orbit/fw/depthd/depth_frame.hpp"
#include "orbit/fw/depthd/frame_to_rays.hpp"
#include "orbit/hal/depth/depth_packet.hpp"

namespace orbit::fw {

struct DepthPipelineConfig {
  control::ObjectEstimatorConfig estimator{};
  int max_rays = control::kMaxDepthRays;
  std::uint32_t session = 0;  // the packets' session (orbit-depthd: chosen at start)
};

class DepthPipeline {
 public:
  // Throws std::invalid_argument with "key: what is wrong" (estimator config or ray plan).
  DepthPipeline(const DepthPipelineConfig& config, const DepthIntrinsics& intrinsics, int width,
                int height);

  // One frame. device_ok / frames_dropped: the source's health, carried in the packet. The
  // packet's sequence counts processed frames from 0 (wrapping).
  const hal::DepthPacket& process(const DepthFrameView& frame, bool device_ok,
                                  std::uint32_t frames_dropped) noexcept;

  const RayPlan& plan() const noexcept { return plan_; }
  const hal::DepthPacket& packet() const noexcept { return packet_; }

 private:
  control::ObjectEstimatorConfig estimator_;
  RayPlan plan_{};
  std::array<control::DepthRay, control::kMaxDepthRays> rays_{};
  control::DepthWorkspace ws_{};
  hal::DepthPacket packet_{};
  std::uint32_t next_sequence_ = 0;
};

// A new session number per start (clock and pid mixed), so that orbitd accepts a restarted
// sender's sequence 0 (orbit-depthd, and the emulator standing in for it).
std::uint32_t new_depth_session() noexcept;

}  // namespace orbit::fw
