// The wrist depth datagram's byte layout (see depth_packet.hpp for the table).
#include "orbit/hal/depth/depth_packet.hpp"

#include <bit>
#include <cmath>

namespace orbit::hal {

namespace {

constexpr std::size_t kOffVersion = 4;
constexpr std::size_t kOffKind = 6;
constexpr std::size_t kOffFlags = 7;
constexpr std::size_t kOffSession = 8;
constexpr std::size_t kOffSequence = 12;
constexpr std::size_t kOffStamp = 16;
constexpr std::size_t kOffPx = 24;
constexpr std::size_t kOffPy = 32;
constexpr std::size_t kOffPz = 40;
constexpr std::size_t kOffMedian = 48;
constexpr std::size_t kOffBand = 56;
constexpr std::size_t kOffFraction = 64;
constexpr std::size_t kOffSpread = 72;
constexpr std::size_t kOffRoi = 80;
constexpr std::size_t kOffValid = 82;
constexpr std::size_t kOffInliers = 84;
constexpr std::size_t kOffReserved = 86;
constexpr std::size_t kOffDropped = 88;
static_assert(kOffDropped + 4 == kDepthPacketSize);

constexpr std::uint8_t kFlagConfident = 1u << 0;
constexpr std::uint8_t kFlagOnAxis = 1u << 1;
constexpr std::uint8_t kFlagDeviceOk = 1u << 2;
constexpr std::uint8_t kFlagsKnown = kFlagConfident | kFlagOnAxis | kFlagDeviceOk;

// Little-endian stores and loads, byte by byte: independent of the host's byte order.
template <typename T>
void put(DepthPacketBytes& b, std::size_t off, T v) noexcept {
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    b[off + i] = static_cast<std::uint8_t>(v >> (8 * i));
  }
}

template <typename T>
T get(std::span<const std::uint8_t> b, std::size_t off) noexcept {
  T v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    v = static_cast<T>(v | (static_cast<T>(b[off + i]) << (8 * i)));
  }
  return v;
}

void put_f64(DepthPacketBytes& b, std::size_t off, double v) noexcept {
  put<std::uint64_t>(b, off, std::bit_cast<std::uint64_t>(v));
}

double get_f64(std::span<const std::uint8_t> b, std::size_t off) noexcept {
  return std::bit_cast<double>(get<std::uint64_t>(b, off));
}

// A count as its u16 field; a value that does not fit becomes 0xFFFF, which decode() rejects.
std::uint16_t count_field(int n) noexcept {
  return (n >= 0 && n <= 0xFFFF) ? static_cast<std::uint16_t>(n) : std::uint16_t{0xFFFF};
}

bool metres_ok(double v) noexcept {
  return v >= 0.0 && v <= kDepthPacketMaxMetres;
}

}  // namespace

std::string_view to_string(DepthDecodeError e) noexcept {
  switch (e) {
    case DepthDecodeError::none:
      return "none";
    case DepthDecodeError::size:
      return "size";
    case DepthDecodeError::magic:
      return "magic";
    case DepthDecodeError::version:
      return "version";
    case DepthDecodeError::kind:
      return "kind";
    case DepthDecodeError::flags:
      return "flags";
    case DepthDecodeError::stamp:
      return "stamp";
    case DepthDecodeError::non_finite:
      return "non_finite";
    case DepthDecodeError::absurd:
      return "absurd";
    case DepthDecodeError::counts:
      return "counts";
  }
  return "unknown";
}

void encode(const DepthPacket& p, DepthPacketBytes& b) noexcept {
  const control::DepthMeasurement& m = p.measurement;
  for (std::size_t i = 0; i < kDepthPacketMagic.size(); ++i) {
    b[i] = kDepthPacketMagic[i];
  }
  put<std::uint16_t>(b, kOffVersion, kDepthPacketVersion);
  b[kOffKind] = kDepthPacketKindMeasurement;
  std::uint8_t flags = 0;
  flags |= m.confident ? kFlagConfident : 0;
  flags |= m.on_axis ? kFlagOnAxis : 0;
  flags |= p.device_ok ? kFlagDeviceOk : 0;
  b[kOffFlags] = flags;
  put<std::uint32_t>(b, kOffSession, p.session);
  put<std::uint32_t>(b, kOffSequence, p.sequence);
  put<std::uint64_t>(b, kOffStamp, static_cast<std::uint64_t>(p.stamp_ns));
  put_f64(b, kOffPx, m.p_e.x());
  put_f64(b, kOffPy, m.p_e.y());
  put_f64(b, kOffPz, m.p_e.z());
  put_f64(b, kOffMedian, m.median_range);
  put_f64(b, kOffBand, m.band);
  put_f64(b, kOffFraction, m.inlier_fraction);
  put_f64(b, kOffSpread, m.spread);
  put<std::uint16_t>(b, kOffRoi, count_field(m.roi_rays));
  put<std::uint16_t>(b, kOffValid, count_field(m.valid_rays));
  put<std::uint16_t>(b, kOffInliers, count_field(m.inliers));
  put<std::uint16_t>(b, kOffReserved, 0);
  put<std::uint32_t>(b, kOffDropped, p.frames_dropped);
}

DepthDecodeError decode(std::span<const std::uint8_t> b, DepthPacket& out) noexcept {
  if (b.size() != kDepthPacketSize) {
    return DepthDecodeError::size;
  }
  for (std::size_t i = 0; i < kDepthPacketMagic.size(); ++i) {
    if (b[i] != kDepthPacketMagic[i]) {
      return DepthDecodeError::magic;
    }
  }
  if (get<std::uint16_t>(b, kOffVersion) != kDepthPacketVersion) {
    return DepthDecodeError::version;
  }
  if (b[kOffKind] != kDepthPacketKindMeasurement) {
    return DepthDecodeError::kind;
  }
  const std::uint8_t flags = b[kOffFlags];
  if ((flags & ~kFlagsKnown) != 0 || get<std::uint16_t>(b, kOffReserved) != 0) {
    return DepthDecodeError::flags;
  }
  // Two's complement reinterpretation (defined in C++20).
  const auto stamp = static_cast<std::int64_t>(get<std::uint64_t>(b, kOffStamp));
  if (stamp < 0) {
    return DepthDecodeError::stamp;
  }
  const double px = get_f64(b, kOffPx);
  const double py = get_f64(b, kOffPy);
  const double pz = get_f64(b, kOffPz);
  const double median = get_f64(b, kOffMedian);
  const double band = get_f64(b, kOffBand);
  const double fraction = get_f64(b, kOffFraction);
  const double spread = get_f64(b, kOffSpread);
  for (const double v : {px, py, pz, median, band, fraction, spread}) {
    if (!std::isfinite(v)) {
      return DepthDecodeError::non_finite;
    }
  }
  const Eigen::Vector3d p_e(px, py, pz);
  if (!(p_e.norm() <= kDepthPacketMaxMetres) || !metres_ok(median) || !metres_ok(band) ||
      !metres_ok(spread) || !(fraction >= 0.0 && fraction <= 1.0)) {
    return DepthDecodeError::absurd;
  }
  const int roi = get<std::uint16_t>(b, kOffRoi);
  const int valid = get<std::uint16_t>(b, kOffValid);
  const int inliers = get<std::uint16_t>(b, kOffInliers);
  if (roi > control::kMaxDepthRays || valid > roi || inliers > valid) {
    return DepthDecodeError::counts;
  }

  out.session = get<std::uint32_t>(b, kOffSession);
  out.sequence = get<std::uint32_t>(b, kOffSequence);
  out.stamp_ns = stamp;
  out.device_ok = (flags & kFlagDeviceOk) != 0;
  out.frames_dropped = get<std::uint32_t>(b, kOffDropped);
  control::DepthMeasurement& m = out.measurement;
  m.confident = (flags & kFlagConfident) != 0;
  m.on_axis = (flags & kFlagOnAxis) != 0;
  m.p_e = p_e;
  m.median_range = median;
  m.band = band;
  m.inlier_fraction = fraction;
  m.spread = spread;
  m.roi_rays = roi;
  m.valid_rays = valid;
  m.inliers = inliers;
  return DepthDecodeError::none;
}

}  // namespace orbit::hal
