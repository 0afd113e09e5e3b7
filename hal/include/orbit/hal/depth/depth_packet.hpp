// The wrist depth datagram: one object measurement per depth frame, from orbit-depthd to orbitd
// over a local Unix datagram socket (hal/depth/depth_socket.hpp).
//
// Fixed size, explicit little-endian byte layout (never a struct memcpy: the layout must not
// depend on the compiler's padding or the host's byte order). Offsets in bytes:
//
//   0  magic           4 bytes 'O' 'D' 'E' 'P'
//   4  version         u16  = kDepthPacketVersion
//   6  kind            u8   = 1 (measurement)
//   7  flags           u8   bit 0 confident, bit 1 on_axis, bit 2 device_ok; bits 3..7 zero
//   8  session         u32  chosen by the sender at start: a restarted depthd counts from 0 again
//  12  sequence        u32  frame counter of the session (wraps)
//  16  stamp_ns        i64  CLOCK_MONOTONIC time of the frame (same host, same clock), >= 0
//  24  p_e.x           f64  IEEE 754 binary64, m, sensor frame {e}
//  32  p_e.y           f64
//  40  p_e.z           f64
//  48  median_range    f64  m
//  56  band            f64  m
//  64  inlier_fraction f64  [0, 1]
//  72  spread          f64  m
//  80  roi_rays        u16  <= kMaxDepthRays
//  82  valid_rays      u16  <= roi_rays
//  84  inliers         u16  <= valid_rays
//  86  reserved        u16  = 0
//  88  frames_dropped  u32  frames the source lost since its start (driver overruns, timeouts)
//  92  (end)
//
// decode() accepts exactly kDepthPacketSize bytes and checks every field; any byte string gives a
// defined result (a packet or a reason), never UB. Real-time path: noexcept, no heap.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "orbit/control/object_estimator.hpp"

namespace orbit::hal {

inline constexpr std::size_t kDepthPacketSize = 92;
inline constexpr std::uint16_t kDepthPacketVersion = 1;
inline constexpr std::uint8_t kDepthPacketKindMeasurement = 1;
inline constexpr std::array<std::uint8_t, 4> kDepthPacketMagic = {'O', 'D', 'E', 'P'};
// No wrist camera measures beyond a few metres; anything larger is a corrupt or hostile value.
inline constexpr double kDepthPacketMaxMetres = 20.0;

using DepthPacketBytes = std::array<std::uint8_t, kDepthPacketSize>;

struct DepthPacket {
  std::uint32_t session = 0;
  std::uint32_t sequence = 0;
  std::int64_t stamp_ns = 0;
  control::DepthMeasurement measurement{};
  // The source's health: the camera delivers frames, and how many it lost so far.
  bool device_ok = true;
  std::uint32_t frames_dropped = 0;
};

enum class DepthDecodeError : std::uint8_t {
  none,
  size,        // not exactly kDepthPacketSize bytes
  magic,       // not 'ODEP'
  version,     // another protocol version
  kind,        // not a measurement
  flags,       // a reserved flag bit or the reserved field is set
  stamp,       // negative stamp
  non_finite,  // a NaN or infinite double
  absurd,      // |p_e|, a range, band or spread beyond kDepthPacketMaxMetres or negative,
               // inlier_fraction outside [0, 1]
  counts,      // a count beyond kMaxDepthRays, or inliers > valid_rays > roi_rays
};
inline constexpr int kDepthDecodeErrorCount = 10;

std::string_view to_string(DepthDecodeError e) noexcept;

// Writes the packet's fields into bytes. Values are written as given (the sender's job is to send
// sane ones; decode() is the check).
void encode(const DepthPacket& packet, DepthPacketBytes& bytes) noexcept;

// Parses and checks one datagram; out is written only when the result is none.
DepthDecodeError decode(std::span<const std::uint8_t> bytes, DepthPacket& out) noexcept;

}  // namespace orbit::hal
