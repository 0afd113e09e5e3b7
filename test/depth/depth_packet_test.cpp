// The wrist depth datagram: round trips, golden bytes written down by hand from the layout table,
// every reject reason, and every truncation / single-bit flip decoding to a defined result.
#include "orbit/hal/depth/depth_packet.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "orbit/sim/rng.hpp"

namespace orbit::hal {
namespace {

DepthPacket sample_packet() {
  DepthPacket p;
  p.session = 0x01020304u;
  p.sequence = 0xA0B0C0D0u;
  p.stamp_ns = 0x0102030405060708;
  p.device_ok = true;
  p.frames_dropped = 7;
  control::DepthMeasurement& m = p.measurement;
  m.confident = true;
  m.on_axis = true;
  m.p_e = Eigen::Vector3d(1.0, -0.5, 0.25);
  m.median_range = 2.0;
  m.band = 0.0;
  m.inlier_fraction = 0.5;
  m.spread = 0.0;
  m.roi_rays = 300;
  m.valid_rays = 260;
  m.inliers = 258;
  return p;
}

// sample_packet() by hand: little-endian integers, IEEE 754 binary64 doubles
// (1.0 = 3FF0 0000 0000 0000, -0.5 = BFE0..., 0.25 = 3FD0..., 2.0 = 4000..., 0.5 = 3FE0...).
const DepthPacketBytes kGolden = {
    0x4F, 0x44, 0x45, 0x50,                          // 'O' 'D' 'E' 'P'
    0x01, 0x00,                                      // version 1
    0x01,                                            // kind: measurement
    0x07,                                            // confident | on_axis | device_ok
    0x04, 0x03, 0x02, 0x01,                          // session 0x01020304
    0xD0, 0xC0, 0xB0, 0xA0,                          // sequence 0xA0B0C0D0
    0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01,  // stamp 0x0102030405060708
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF0, 0x3F,  // p_e.x 1.0
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0xBF,  // p_e.y -0.5
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xD0, 0x3F,  // p_e.z 0.25
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x40,  // median_range 2.0
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // band 0.0
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0x3F,  // inlier_fraction 0.5
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // spread 0.0
    0x2C, 0x01,                                      // roi_rays 300
    0x04, 0x01,                                      // valid_rays 260
    0x02, 0x01,                                      // inliers 258
    0x00, 0x00,                                      // reserved
    0x07, 0x00, 0x00, 0x00,                          // frames_dropped 7
};

void expect_same(const DepthPacket& a, const DepthPacket& b) {
  EXPECT_EQ(a.session, b.session);
  EXPECT_EQ(a.sequence, b.sequence);
  EXPECT_EQ(a.stamp_ns, b.stamp_ns);
  EXPECT_EQ(a.device_ok, b.device_ok);
  EXPECT_EQ(a.frames_dropped, b.frames_dropped);
  const control::DepthMeasurement& x = a.measurement;
  const control::DepthMeasurement& y = b.measurement;
  EXPECT_EQ(x.confident, y.confident);
  EXPECT_EQ(x.on_axis, y.on_axis);
  // Bit-exact: the doubles travel as their binary64 patterns.
  EXPECT_EQ(x.p_e.x(), y.p_e.x());
  EXPECT_EQ(x.p_e.y(), y.p_e.y());
  EXPECT_EQ(x.p_e.z(), y.p_e.z());
  EXPECT_EQ(x.median_range, y.median_range);
  EXPECT_EQ(x.band, y.band);
  EXPECT_EQ(x.inlier_fraction, y.inlier_fraction);
  EXPECT_EQ(x.spread, y.spread);
  EXPECT_EQ(x.roi_rays, y.roi_rays);
  EXPECT_EQ(x.valid_rays, y.valid_rays);
  EXPECT_EQ(x.inliers, y.inliers);
}

TEST(DepthPacket, GoldenBytes) {
  DepthPacketBytes bytes{};
  encode(sample_packet(), bytes);
  EXPECT_EQ(bytes, kGolden);
  DepthPacket out;
  ASSERT_EQ(decode(kGolden, out), DepthDecodeError::none);
  expect_same(out, sample_packet());
}

TEST(DepthPacket, RoundTripOfManyValues) {
  sim::Rng rng(42);
  for (int n = 0; n < 5000; ++n) {
    DepthPacket p;
    p.session = static_cast<std::uint32_t>(rng.next_u64());
    p.sequence = static_cast<std::uint32_t>(rng.next_u64());
    p.stamp_ns = static_cast<std::int64_t>(rng.next_u64() >> 1);
    p.device_ok = (rng.next_u64() & 1) != 0;
    p.frames_dropped = static_cast<std::uint32_t>(rng.next_u64());
    control::DepthMeasurement& m = p.measurement;
    m.confident = (rng.next_u64() & 1) != 0;
    m.on_axis = (rng.next_u64() & 1) != 0;
    m.p_e = Eigen::Vector3d(rng.gaussian(), rng.gaussian(), rng.gaussian()) * 3.0;
    m.median_range = 20.0 * (rng.uniform01() - 0x1.0p-53);
    m.band = 0.15 * rng.uniform01();
    m.inlier_fraction = rng.uniform01();
    m.spread = 0.02 * rng.uniform01();
    m.roi_rays = static_cast<int>(rng.next_u64() % (control::kMaxDepthRays + 1));
    m.valid_rays = m.roi_rays == 0 ? 0 : static_cast<int>(rng.next_u64() % (m.roi_rays + 1));
    m.inliers = m.valid_rays == 0 ? 0 : static_cast<int>(rng.next_u64() % (m.valid_rays + 1));
    DepthPacketBytes bytes{};
    encode(p, bytes);
    DepthPacket out;
    ASSERT_EQ(decode(bytes, out), DepthDecodeError::none) << "packet " << n;
    expect_same(out, p);
  }
  // Edge values are valid: zero everything, the extreme counts, the 20 m bound itself.
  DepthPacket edge;
  edge.measurement.p_e = Eigen::Vector3d(kDepthPacketMaxMetres, 0.0, 0.0);
  edge.measurement.median_range = kDepthPacketMaxMetres;
  edge.measurement.inlier_fraction = 1.0;
  edge.measurement.roi_rays = edge.measurement.valid_rays = edge.measurement.inliers =
      control::kMaxDepthRays;
  edge.sequence = 0xFFFFFFFFu;
  edge.stamp_ns = std::numeric_limits<std::int64_t>::max();
  DepthPacketBytes bytes{};
  encode(edge, bytes);
  DepthPacket out;
  ASSERT_EQ(decode(bytes, out), DepthDecodeError::none);
  expect_same(out, edge);
  encode(DepthPacket{}, bytes);
  EXPECT_EQ(decode(bytes, out), DepthDecodeError::none);
}

// Reject reasons: one field made bad at a time.
DepthDecodeError decode_with(const DepthPacket& p) {
  DepthPacketBytes bytes{};
  encode(p, bytes);
  DepthPacket out;
  return decode(bytes, out);
}

DepthDecodeError decode_patched(std::size_t offset, std::uint8_t value) {
  DepthPacketBytes bytes = kGolden;
  bytes[offset] = value;
  DepthPacket out;
  return decode(bytes, out);
}

TEST(DepthPacket, EveryRejectReason) {
  DepthPacket out;
  const std::vector<std::uint8_t> short_bytes(kGolden.begin(), kGolden.end() - 1);
  EXPECT_EQ(decode(short_bytes, out), DepthDecodeError::size);
  std::vector<std::uint8_t> long_bytes(kGolden.begin(), kGolden.end());
  long_bytes.push_back(0);
  EXPECT_EQ(decode(long_bytes, out), DepthDecodeError::size);
  EXPECT_EQ(decode(std::span<const std::uint8_t>(), out), DepthDecodeError::size);

  EXPECT_EQ(decode_patched(0, 'X'), DepthDecodeError::magic);
  EXPECT_EQ(decode_patched(3, 'Q'), DepthDecodeError::magic);
  EXPECT_EQ(decode_patched(4, 2), DepthDecodeError::version);
  EXPECT_EQ(decode_patched(5, 1), DepthDecodeError::version);
  EXPECT_EQ(decode_patched(6, 2), DepthDecodeError::kind);
  EXPECT_EQ(decode_patched(6, 0), DepthDecodeError::kind);
  EXPECT_EQ(decode_patched(7, 0x08 | 0x07), DepthDecodeError::flags);
  EXPECT_EQ(decode_patched(7, 0x80), DepthDecodeError::flags);
  EXPECT_EQ(decode_patched(86, 1), DepthDecodeError::flags);     // reserved field
  EXPECT_EQ(decode_patched(23, 0x80), DepthDecodeError::stamp);  // sign bit of stamp_ns

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  DepthPacket p = sample_packet();
  p.measurement.p_e.y() = nan;
  EXPECT_EQ(decode_with(p), DepthDecodeError::non_finite);
  p = sample_packet();
  p.measurement.p_e.z() = -inf;
  EXPECT_EQ(decode_with(p), DepthDecodeError::non_finite);
  p = sample_packet();
  p.measurement.median_range = inf;
  EXPECT_EQ(decode_with(p), DepthDecodeError::non_finite);
  p = sample_packet();
  p.measurement.band = nan;
  EXPECT_EQ(decode_with(p), DepthDecodeError::non_finite);
  p = sample_packet();
  p.measurement.inlier_fraction = nan;
  EXPECT_EQ(decode_with(p), DepthDecodeError::non_finite);
  p = sample_packet();
  p.measurement.spread = inf;
  EXPECT_EQ(decode_with(p), DepthDecodeError::non_finite);

  p = sample_packet();
  p.measurement.p_e = Eigen::Vector3d(12.0, 12.0, 12.0);  // each < 20 m, |p_e| = 20.8 m
  EXPECT_EQ(decode_with(p), DepthDecodeError::absurd);
  p = sample_packet();
  p.measurement.p_e.x() = 1e300;  // |p_e| overflows to inf
  EXPECT_EQ(decode_with(p), DepthDecodeError::absurd);
  p = sample_packet();
  p.measurement.median_range = 20.000001;
  EXPECT_EQ(decode_with(p), DepthDecodeError::absurd);
  p = sample_packet();
  p.measurement.median_range = -0.001;
  EXPECT_EQ(decode_with(p), DepthDecodeError::absurd);
  p = sample_packet();
  p.measurement.band = -1e-9;
  EXPECT_EQ(decode_with(p), DepthDecodeError::absurd);
  p = sample_packet();
  p.measurement.spread = 21.0;
  EXPECT_EQ(decode_with(p), DepthDecodeError::absurd);
  p = sample_packet();
  p.measurement.inlier_fraction = 1.0000001;
  EXPECT_EQ(decode_with(p), DepthDecodeError::absurd);
  p = sample_packet();
  p.measurement.inlier_fraction = -0.1;
  EXPECT_EQ(decode_with(p), DepthDecodeError::absurd);

  p = sample_packet();
  p.measurement.roi_rays = control::kMaxDepthRays + 1;
  EXPECT_EQ(decode_with(p), DepthDecodeError::counts);
  p = sample_packet();
  p.measurement.roi_rays = -1;  // encoded as 0xFFFF
  EXPECT_EQ(decode_with(p), DepthDecodeError::counts);
  p = sample_packet();
  p.measurement.valid_rays = p.measurement.roi_rays + 1;
  EXPECT_EQ(decode_with(p), DepthDecodeError::counts);
  p = sample_packet();
  p.measurement.inliers = p.measurement.valid_rays + 1;
  EXPECT_EQ(decode_with(p), DepthDecodeError::counts);
  p = sample_packet();
  p.measurement.roi_rays = 70000;  // does not fit u16
  EXPECT_EQ(decode_with(p), DepthDecodeError::counts);

  // The reason names exist for every value (counters are reported by name).
  for (int i = 0; i < kDepthDecodeErrorCount; ++i) {
    EXPECT_NE(to_string(static_cast<DepthDecodeError>(i)), "unknown");
  }
}

TEST(DepthPacket, RejectLeavesOutputUntouched) {
  DepthPacket out = sample_packet();
  DepthPacketBytes bytes = kGolden;
  bytes[0] = 0;
  ASSERT_NE(decode(bytes, out), DepthDecodeError::none);
  expect_same(out, sample_packet());
}

// Every truncation is a size reject; every single-bit flip is a reject or a packet that encodes
// back to exactly the flipped bytes (the layout has no unchecked slack). Runs under ASan/UBSan.
TEST(DepthPacket, TruncationsAndBitFlipsAreDefined) {
  DepthPacket out;
  for (std::size_t n = 0; n < kDepthPacketSize; ++n) {
    EXPECT_EQ(decode(std::span<const std::uint8_t>(kGolden.data(), n), out), DepthDecodeError::size)
        << n;
  }
  int accepted = 0;
  int rejected = 0;
  for (std::size_t byte = 0; byte < kDepthPacketSize; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      DepthPacketBytes flipped = kGolden;
      flipped[byte] = static_cast<std::uint8_t>(flipped[byte] ^ (1u << bit));
      const DepthDecodeError e = decode(flipped, out);
      if (e == DepthDecodeError::none) {
        ++accepted;
        DepthPacketBytes again{};
        encode(out, again);
        EXPECT_EQ(again, flipped) << "byte " << byte << " bit " << bit;
      } else {
        ++rejected;
      }
    }
  }
  EXPECT_EQ(accepted + rejected, static_cast<int>(kDepthPacketSize) * 8);
  EXPECT_GT(accepted, 0);  // e.g. a flipped sequence bit is a valid packet
  EXPECT_GT(rejected, 0);
  // Random bytes of random length: any result, never UB.
  sim::Rng rng(7);
  std::vector<std::uint8_t> junk(kDepthPacketSize + 8);
  for (int n = 0; n < 20000; ++n) {
    for (auto& b : junk) {
      b = static_cast<std::uint8_t>(rng.next_u64());
    }
    if (n % 2 == 0) {  // half with a valid header, so the field checks run too
      std::copy(kGolden.begin(), kGolden.begin() + 8, junk.begin());
      junk[86] = junk[87] = 0;
    }
    const std::size_t len = n % 3 == 0 ? rng.next_u64() % junk.size() : kDepthPacketSize;
    (void)decode(std::span<const std::uint8_t>(junk.data(), len), out);
  }
}

}  // namespace
}  // namespace orbit::hal
