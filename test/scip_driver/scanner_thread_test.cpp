// fw::ScannerThread: newest reading / stale semantics on the RT side, unplug -> stale, replug ->
// ok again (the thread reopens the device by itself).
#include <unistd.h>

#include <cstdint>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "emulator_harness.hpp"
#include "orbit/fw/scanner_thread.hpp"

namespace {

using namespace orbit;
using test::EmulatorHarness;
using test::kMs;
using test::kSec;
using test::mono_ns;

bool wait_for(const std::function<bool()>& condition, std::int64_t timeout_ns) {
  const std::int64_t end = mono_ns() + timeout_ns;
  while (mono_ns() < end) {
    if (condition()) {
      return true;
    }
    usleep(10'000);
  }
  return condition();
}

fw::ScannerThreadConfig config_for(const EmulatorHarness& emu) {
  fw::ScannerThreadConfig c;
  c.device_path = emu.path();
  c.device.step_timeout_ns = 2 * kSec;
  c.device.stall_timeout_ns = 500 * kMs;
  c.retry_period_ns = 200 * kMs;
  return c;
}

TEST(ScannerThread, ReadGivesTheNewestOnceThenStale) {
  EmulatorHarness emu;
  emu.start();
  fw::ScannerThread scanner(config_for(emu));
  hal::RangeReading out;
  EXPECT_EQ(scanner.read(out), hal::IoResult::stale);  // nothing published yet
  ASSERT_TRUE(wait_for([&] { return scanner.published() >= 3; }, 10 * kSec));
  // Freeze the stream (far longer than the test), let in-flight scans land.
  emu.emu().stall_for(60 * kSec);
  const std::uint64_t frozen = scanner.published();
  usleep(300'000);
  ASSERT_LE(scanner.published(), frozen + 2);
  const std::uint64_t last = scanner.published();
  ASSERT_EQ(scanner.read(out), hal::IoResult::ok);
  const std::int64_t stamp = out.stamp_ns;
  EXPECT_EQ(out.count, 682);
  EXPECT_GT(stamp, 0);
  EXPECT_EQ(scanner.status().missed_replies, 0u);
  hal::RangeReading again;
  EXPECT_EQ(scanner.read(again), hal::IoResult::stale);
  EXPECT_EQ(again.stamp_ns, stamp);  // the previous reading, with its original stamp
  EXPECT_EQ(again.count, out.count);
  EXPECT_EQ(scanner.read(again), hal::IoResult::stale);
  EXPECT_EQ(scanner.status().missed_replies, 2u);
  EXPECT_EQ(scanner.status().total_missed_replies, 3u);  // with the first, empty read
  EXPECT_EQ(scanner.published(), last);  // really no scan in between: the stale was earned
  EXPECT_TRUE(scanner.status().enabled);
}

TEST(ScannerThread, UnplugGoesStaleReplugComesBack) {
  EmulatorHarness emu;
  emu.start();
  fw::ScannerThread scanner(config_for(emu));
  ASSERT_TRUE(wait_for([&] { return scanner.published() >= 2; }, 10 * kSec));
  emu.server().request_unplug(800 * kMs);  // pulled; back after 0.8 s at the same path
  ASSERT_TRUE(wait_for([&] { return !scanner.streaming(); }, 5 * kSec));
  hal::RangeReading out;
  scanner.read(out);  // takes whatever arrived before the unplug
  EXPECT_EQ(scanner.read(out), hal::IoResult::stale);
  EXPECT_FALSE(scanner.status().enabled);
  const std::uint64_t before = scanner.published();
  ASSERT_TRUE(
      wait_for([&] { return scanner.streaming() && scanner.published() > before; }, 10 * kSec));
  EXPECT_EQ(scanner.read(out), hal::IoResult::ok);
  EXPECT_EQ(scanner.status().missed_replies, 0u);
  EXPECT_TRUE(scanner.status().enabled);
  scanner.stop();
  const auto c = scanner.counters();
  EXPECT_EQ(c.unplugs, 1u);
  EXPECT_EQ(c.opens, 2u);
  EXPECT_GE(c.open_failures, 1u);  // the retries while the device was missing
  const std::string s = scanner.summary();
  EXPECT_NE(s.find("unplugs 1"), std::string::npos) << s;
  EXPECT_NE(s.find("opens 2"), std::string::npos) << s;
}

TEST(ScannerThread, StopsPromptlyWhileTheDeviceIsMissing) {
  fw::ScannerThreadConfig c;
  c.device_path = "/tmp/orbit-scip-test-never-there";
  c.retry_period_ns = 60 * kSec;  // only the eventfd can end this wait
  fw::ScannerThread scanner(c);
  ASSERT_TRUE(wait_for([&] { return !scanner.last_error().empty(); }, 5 * kSec));
  scanner.stop();  // returns (the test would hang otherwise)
  hal::RangeReading out;
  EXPECT_EQ(scanner.read(out), hal::IoResult::stale);
  EXPECT_NE(scanner.summary().find("no such device"), std::string::npos) << scanner.summary();
}

}  // namespace
