// hal::scip::ScipDevice against sim::ScipEmulator on a real pty: start-up, the stream ray by
// ray, every injected fault, no allocation in poll(), and the emulator-write -> poll() latency.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "emulator_harness.hpp"
#include "orbit/hal/scip/scip_device.hpp"
#include "orbit/hal/scip/scip_serial.hpp"
#include "orbit/test/allocation_counter.hpp"

namespace {

using namespace orbit;
using hal::scip::ErrorKind;
using hal::scip::PollResult;
using hal::scip::ScipDevice;
using test::EmulatorHarness;
using test::kMs;
using test::kSec;
using test::mono_ns;

std::uint64_t parser_errors(const ScipDevice& d, ErrorKind k) {
  return d.counters().parser_errors[static_cast<std::size_t>(k)];
}

// Polls until `scans` scans arrived or `timeout` passed; returns the scans received.
int collect(ScipDevice& device, int scans, std::int64_t timeout_ns,
            const std::function<void(const hal::RangeReading&, std::uint32_t)>& each = {}) {
  const std::int64_t end = mono_ns() + timeout_ns;
  int got = 0;
  while (got < scans && mono_ns() < end) {
    const PollResult r = device.poll(std::min(end, mono_ns() + 200 * kMs));
    if (r == PollResult::kScan) {
      ++got;
      if (each) {
        each(device.reading(), device.last_sensor_timestamp_ms());
      }
    } else if (r == PollResult::kUnplugged || r == PollResult::kNotOpen) {
      break;
    }
  }
  return got;
}

// Every ray equals what the emulator's source gave for that step at the scan's time stamp.
void expect_scan_matches(const hal::RangeReading& reading, std::uint32_t t_ms) {
  const auto& p = hal::scip::kUrg04lx;
  ASSERT_EQ(reading.count, static_cast<int>(p.amax - p.amin + 1));
  EXPECT_DOUBLE_EQ(reading.min_range, 0.020);
  EXPECT_DOUBLE_EQ(reading.max_range, 5.600);
  for (int i = 0; i < reading.count; ++i) {
    const std::uint32_t step = p.amin + static_cast<std::uint32_t>(i);
    const std::uint32_t mm = test::test_range_mm(step, t_ms);
    const bool valid = mm >= p.dmin_mm && mm <= p.dmax_mm;
    const hal::RangeRay& ray = reading.rays[static_cast<std::size_t>(i)];
    const double bearing = (static_cast<double>(step) - 384.0) * 2.0 * std::numbers::pi / 1024.0;
    ASSERT_NEAR(ray.azimuth, bearing, 1e-12) << "step " << step;
    ASSERT_EQ(ray.elevation, 0.0);
    ASSERT_EQ(ray.valid, valid) << "step " << step << " mm " << mm;
    if (valid) {
      ASSERT_DOUBLE_EQ(ray.range, mm / 1000.0) << "step " << step;
    }
  }
}

hal::scip::ScipDeviceConfig fast_config() {
  hal::scip::ScipDeviceConfig c;
  c.step_timeout_ns = 2 * kSec;  // generous: sanitizer builds on a shared machine
  c.stall_timeout_ns = 500 * kMs;
  return c;
}

TEST(ScipDevice, StartUpDecodesVersionAndParameters) {
  sim::ScipEmulatorConfig ec;
  ec.serial = "H0699999";
  EmulatorHarness emu(ec);
  emu.start();
  ScipDevice device(fast_config());
  const auto r = device.open(emu.path());
  ASSERT_TRUE(r.ok) << r.message.data();
  EXPECT_STREQ(device.version().vendor.data(), "Hokuyo Automatic Co.,Ltd.");
  EXPECT_STREQ(device.version().product.data(), "SOKUIKI Sensor URG-04LX");
  EXPECT_STREQ(device.version().firmware.data(), "3.3.00,06/10/04(Sokuiki)");
  EXPECT_STREQ(device.version().protocol.data(), "SCIP 2.0");
  EXPECT_STREQ(device.version().serial.data(), "H0699999");
  const auto& p = device.parameters();
  EXPECT_EQ(p.dmin_mm, 20u);
  EXPECT_EQ(p.dmax_mm, 5600u);
  EXPECT_EQ(p.ares, 1024u);
  EXPECT_EQ(p.amin, 44u);
  EXPECT_EQ(p.amax, 725u);
  EXPECT_EQ(p.afrt, 384u);
  EXPECT_EQ(p.scan_rpm, 600u);
  EXPECT_EQ(device.counters().opens, 1u);
}

TEST(ScipDevice, StreamCarriesExactlyTheEmulatorsRanges) {
  EmulatorHarness emu;
  emu.start();
  ScipDevice device(fast_config());
  ASSERT_TRUE(device.open(emu.path()).ok);
  std::vector<std::uint32_t> stamps;
  const int got = collect(device, 5, 10 * kSec, [&](const hal::RangeReading& r, std::uint32_t t) {
    expect_scan_matches(r, t);
    stamps.push_back(t);
  });
  EXPECT_EQ(got, 5);
  for (std::size_t i = 1; i < stamps.size(); ++i) {
    EXPECT_GT(stamps[i], stamps[i - 1]);  // distinct scans, in order
  }
  std::uint64_t errors = 0;
  for (std::uint64_t e : device.counters().parser_errors) {
    errors += e;
  }
  EXPECT_EQ(errors, 0u);
  EXPECT_EQ(device.counters().restarts, 0u);
}

// A previous process died with the stream running: the scanner keeps sending into the tty. The
// next open() must stop it with QT, skip the stale bytes and start cleanly.
TEST(ScipDevice, OpenStopsAStreamLeftRunning) {
  sim::ScipEmulatorConfig ec;
  ec.scan_period_ns = 20 * kMs;  // a busy stream: many blocks queued while nobody reads
  EmulatorHarness emu(ec);
  emu.start();
  {
    // The dead process: it started MD and vanished without QT.
    const auto serial = hal::scip::open_serial(emu.path());
    ASSERT_TRUE(serial.ok()) << serial.message.data();
    ASSERT_EQ(::write(serial.fd, "MD0044072501000\n", 16), 16);
    usleep(100'000);
    ::close(serial.fd);
  }
  usleep(200'000);
  ScipDevice device(fast_config());
  const auto r = device.open(emu.path());
  ASSERT_TRUE(r.ok) << r.message.data();
  EXPECT_EQ(collect(device, 5, 10 * kSec, expect_scan_matches), 5);
  EXPECT_EQ(device.counters().restarts, 0u);
  emu.stop();
  // The orphaned stream really ran (~15 scans at 20 ms while nobody read).
  EXPECT_GE(emu.emu().counters().scans_sent, device.counters().scans + 5);
}

TEST(ScipDevice, RefusesNonsenseParameters) {
  sim::ScipEmulatorConfig ec;
  ec.params.afrt = 900;  // front axis outside the scan
  EmulatorHarness emu(ec);
  emu.start();
  ScipDevice device(fast_config());
  const auto r = device.open(emu.path());
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.failed_step, hal::scip::OpenStep::kPP);
  EXPECT_NE(std::string(r.message.data()).find("AFRT"), std::string::npos) << r.message.data();
  EXPECT_FALSE(device.is_open());
}

TEST(ScipDevice, MissingDeviceFailsAtSerialOpen) {
  ScipDevice device(fast_config());
  const auto r = device.open("/tmp/orbit-scip-test-no-such-link");
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.device_missing);
  EXPECT_EQ(r.failed_step, hal::scip::OpenStep::kSerial);
  EXPECT_EQ(device.poll(mono_ns()), PollResult::kNotOpen);
}

TEST(ScipDevice, ChecksumErrorsAreRejectedAndCountedGoodScansStillArrive) {
  EmulatorHarness emu;
  emu.emu().set_checksum_every(80);  // 32 data lines a scan: about every 2nd-3rd scan is hit
  emu.start();
  ScipDevice device(fast_config());
  ASSERT_TRUE(device.open(emu.path()).ok);
  const int got = collect(device, 8, 20 * kSec, expect_scan_matches);
  EXPECT_EQ(got, 8);
  const std::uint64_t seen = parser_errors(device, ErrorKind::kBadChecksum);
  emu.stop();
  const std::uint64_t sent = emu.emu().counters().checksum_faults;
  EXPECT_GE(seen, 3u);
  EXPECT_LE(seen, sent);      // each rejection is an injected fault...
  EXPECT_GE(seen + 1, sent);  // ...and every fault but one possibly in flight was caught
  EXPECT_EQ(device.counters().restarts, 0u);
}

TEST(ScipDevice, TruncatedScansAreRejectedAndTheParserRecovers) {
  EmulatorHarness emu;
  emu.emu().set_truncate_every(2);  // every 2nd scan damaged, alternating cut line / early end
  emu.start();
  ScipDevice device(fast_config());
  ASSERT_TRUE(device.open(emu.path()).ok);
  const int got = collect(device, 5, 20 * kSec, expect_scan_matches);
  EXPECT_EQ(got, 5);
  const std::uint64_t seen = parser_errors(device, ErrorKind::kTruncatedBlock);
  emu.stop();
  const std::uint64_t sent = emu.emu().counters().truncations;
  EXPECT_GE(seen, 4u);
  EXPECT_LE(seen, sent);
  EXPECT_GE(seen + 1, sent);
  EXPECT_EQ(device.counters().scans, 5u);
}

TEST(ScipDevice, StallIsDetectedRestartedAndScansResume) {
  EmulatorHarness emu;
  emu.start();
  auto config = fast_config();
  config.stall_timeout_ns = 300 * kMs;
  ScipDevice device(config);
  ASSERT_TRUE(device.open(emu.path()).ok);
  ASSERT_EQ(collect(device, 2, 10 * kSec), 2);
  EXPECT_EQ(device.counters().stalls, 0u);  // no false alarm while scans flow
  const std::uint32_t last_before = device.last_sensor_timestamp_ms();
  constexpr std::int64_t kStall = 1000 * kMs;
  emu.emu().stall_for(kStall);
  // Through the stall and back: scans resume by themselves.
  std::vector<std::uint32_t> after;
  const std::uint64_t scans_before = device.counters().scans;
  ASSERT_GE(collect(device, 5, 15 * kSec,
                    [&](const hal::RangeReading& r, std::uint32_t t) {
                      expect_scan_matches(r, t);
                      after.push_back(t);
                    }),
            5);
  const auto& c = device.counters();
  EXPECT_GE(c.stalls, 1u);
  // One restart per stall_timeout at most: a 1 s stall (+ up to one period before it and the
  // restart's own period after it) gives at most 1000 / 300 + 2 of them.
  EXPECT_LE(c.stalls, static_cast<std::uint64_t>(kStall / config.stall_timeout_ns + 2));
  EXPECT_EQ(c.restarts, c.stalls);
  EXPECT_EQ(c.scans, scans_before + after.size());
  // The gap in the sensor's time stamps spans the stall (emulator time, not wall-clock).
  EXPECT_GE(after.front() - last_before, static_cast<std::uint32_t>(kStall / kMs));
}

TEST(ScipDevice, ErrorStatusInTheStreamIsCountedAndRestarts) {
  EmulatorHarness emu;
  emu.start();
  ScipDevice device(fast_config());
  ASSERT_TRUE(device.open(emu.path()).ok);
  ASSERT_EQ(collect(device, 1, 10 * kSec), 1);
  emu.emu().stream_status_once(50);
  ASSERT_EQ(collect(device, 3, 10 * kSec, expect_scan_matches), 3);
  EXPECT_EQ(device.counters().bad_status, 1u);
  EXPECT_EQ(device.counters().restarts, 1u);
  EXPECT_EQ(device.counters().stalls, 0u);
}

TEST(ScipDevice, UnplugIsDetectedAndTheReplugStreamsAgain) {
  EmulatorHarness emu;
  emu.start();
  ScipDevice device(fast_config());
  ASSERT_TRUE(device.open(emu.path()).ok);
  ASSERT_EQ(collect(device, 2, 10 * kSec), 2);
  emu.server().request_unplug(-1);  // pulled, stays out
  const std::int64_t end = mono_ns() + 10 * kSec;
  PollResult r = PollResult::kTimeout;
  while (mono_ns() < end && r != PollResult::kUnplugged) {
    r = device.poll(mono_ns() + 100 * kMs);
  }
  ASSERT_EQ(r, PollResult::kUnplugged);
  EXPECT_FALSE(device.is_open());
  EXPECT_EQ(device.counters().unplugs, 1u);
  const auto missing = device.open(emu.path());
  EXPECT_FALSE(missing.ok);
  EXPECT_TRUE(missing.device_missing) << missing.message.data();
  emu.server().request_unplug(0);  // plugged back in: a new pty at the same path
  bool reopened = false;
  for (int i = 0; i < 100 && !reopened; ++i) {
    reopened = device.open(emu.path()).ok;
    if (!reopened) {
      usleep(50'000);
    }
  }
  ASSERT_TRUE(reopened);
  EXPECT_EQ(collect(device, 3, 10 * kSec, expect_scan_matches), 3);
  EXPECT_EQ(device.counters().opens, 2u);
}

TEST(ScipDevice, PollAllocatesNothingAfterOpen) {
  ASSERT_STRNE(test::allocation_counting_mechanism(), "none");
  EmulatorHarness emu;
  emu.emu().set_truncate_every(3);  // the error paths too
  emu.start();
  ScipDevice device(fast_config());
  ASSERT_TRUE(device.open(emu.path()).ok);
  int got = 0;
  long allocations = -1;
  {
    test::AllocationCounter counter;
    const std::int64_t end = mono_ns() + 10 * kSec;
    while (got < 6 && mono_ns() < end) {
      if (device.poll(mono_ns() + 200 * kMs) == PollResult::kScan) {
        ++got;
      }
    }
    allocations = counter.allocations();
  }
  EXPECT_EQ(got, 6);
  EXPECT_EQ(allocations, 0);
  EXPECT_GE(parser_errors(device, ErrorKind::kTruncatedBlock), 1u);
}

// Emulator write (the server's write() carrying a scan's last byte began) -> poll() returned it.
// Measured, printed and recorded, not asserted (wall-clock): ~200 scans at a 10 ms period.
TEST(ScipDevice, LatencyFromEmulatorWriteToPoll) {
  sim::ScipEmulatorConfig ec;
  ec.scan_period_ns = 10 * kMs;
  EmulatorHarness emu(ec);
  emu.start();
  ScipDevice device(fast_config());
  ASSERT_TRUE(device.open(emu.path()).ok);
  struct Got {
    std::uint32_t t_ms;
    std::int64_t returned_ns;
  };
  std::vector<Got> got;
  got.reserve(256);
  const std::int64_t end = mono_ns() + 15 * kSec;
  while (got.size() < 200 && mono_ns() < end) {
    if (device.poll(mono_ns() + 200 * kMs) == PollResult::kScan) {
      got.push_back({device.last_sensor_timestamp_ms(), mono_ns()});
    }
  }
  emu.stop();
  ASSERT_EQ(got.size(), 200u);
  const auto& log = emu.emu().scan_log();
  const std::uint64_t logged = std::min<std::uint64_t>(emu.emu().scan_log_count(), log.size());
  std::vector<double> latency_us;
  for (const Got& g : got) {
    for (std::uint64_t k = 0; k < logged; ++k) {
      if (log[k].timestamp_ms == g.t_ms && log[k].written_ns >= 0) {
        latency_us.push_back(static_cast<double>(g.returned_ns - log[k].written_ns) * 1e-3);
        break;
      }
    }
  }
  ASSERT_GE(latency_us.size(), 190u);
  std::sort(latency_us.begin(), latency_us.end());
  const double p50 = latency_us[latency_us.size() / 2];
  const double p99 = latency_us[latency_us.size() * 99 / 100];
  const double max = latency_us.back();
  const auto bytes = emu.emu().counters().last_scan_bytes;
  std::printf(
      "scip latency write->poll over %zu scans: p50 %.1f us, p99 %.1f us, max %.1f us; "
      "%llu bytes per scan; superseded %llu\n",
      latency_us.size(), p50, p99, max, static_cast<unsigned long long>(bytes),
      static_cast<unsigned long long>(device.counters().superseded));
  RecordProperty("latency_p50_us", std::to_string(p50));
  RecordProperty("latency_p99_us", std::to_string(p99));
  RecordProperty("bytes_per_scan", std::to_string(bytes));
  // 682 values (steps 44..725) x 3 characters in 64-character lines (32 lines, each + checksum
  // + LF), echo 15 + LF, status 3 + LF, time stamp 5 + LF, the empty line.
  EXPECT_EQ(bytes, 682u * 3 + 32u * 2 + 16 + 4 + 6 + 1);
}

}  // namespace
