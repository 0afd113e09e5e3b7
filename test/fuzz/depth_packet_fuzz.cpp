// libFuzzer target: orbit-depthd's datagram decoder (hal/src/depth/depth_packet.cpp), which
// orbitd's RT thread runs on whatever arrives on its Unix socket. Invariants beyond "no crash, no
// UB": a decoded packet's measurement is finite and within the decoder's stated bounds, and it
// re-encodes to exactly the bytes it came from (every byte is a checked field; none is ignored).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>

#include "orbit/hal/depth/depth_packet.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace orbit::hal;
  DepthPacket packet;
  if (decode(std::span<const std::uint8_t>(data, size), packet) != DepthDecodeError::none) {
    return 0;
  }
  const auto& m = packet.measurement;
  if (size != kDepthPacketSize || !m.p_e.allFinite() || !(m.p_e.norm() <= 20.0) ||
      !(m.inlier_fraction >= 0.0 && m.inlier_fraction <= 1.0) || m.inliers > m.valid_rays ||
      m.valid_rays > m.roi_rays || m.roi_rays > 768) {
    std::abort();
  }
  DepthPacketBytes again{};
  encode(packet, again);
  if (std::memcmp(again.data(), data, kDepthPacketSize) != 0) {
    std::abort();
  }
  return 0;
}
