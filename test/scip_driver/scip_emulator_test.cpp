// ScipEmulator alone: replies byte for byte against examples written down from C-42-03320B.
// The expected strings were encoded by hand (checksum = low 6 bits of the byte sum + 0x30; values
// in 6-bit groups + 0x30), not with the codec under test: e.g. "00" -> 0x60 & 0x3F + 0x30 = 'P',
// 1000 mm = 15 * 64 + 40 -> "0?X", 1234 ms = 19 * 64 + 18 -> "00CB".
#include <cstdint>
#include <string>

#include <gtest/gtest.h>

#include "orbit/sim/scip_emulator.hpp"

namespace {

using namespace orbit;

constexpr std::int64_t kMs = 1'000'000;

class EmulatorReplies : public ::testing::Test {
 protected:
  sim::FunctionScanSource source{[](std::uint32_t step, std::int64_t) -> std::uint32_t {
    switch (step) {
      case 44:
        return 1000;
      case 45:
        return 20;
      case 46:
        return 5600;
      default:
        return 0;
    }
  }};
  sim::ScipEmulator emu{sim::ScipEmulatorConfig{}, &source, 0};

  std::string send(const std::string& bytes, std::int64_t now_ns = 0) {
    emu.on_bytes(std::span<const char>(bytes.data(), bytes.size()), now_ns);
    return take(now_ns);
  }
  std::string take(std::int64_t now_ns) {
    const auto out = emu.pending();
    std::string s(out.data(), out.size());
    emu.consume(out.size(), now_ns);
    return s;
  }
};

TEST_F(EmulatorReplies, QtIsEchoStatusOkEmptyLine) {
  EXPECT_EQ(send("QT\n"), "QT\n00P\n\n");
}

TEST_F(EmulatorReplies, PpMatchesTheSpecExample) {
  EXPECT_EQ(send("PP\n"),
            "PP\n00P\n"
            "MODL:URG-04LX(Hokuyo Automatic Co.,Ltd.);N\n"
            "DMIN:20;4\n"  // the spec's own example line
            "DMAX:5600;_\n"
            "ARES:1024;\\\n"
            "AMIN:44;7\n"
            "AMAX:725;o\n"
            "AFRT:384;6\n"
            "SCAN:600;e\n"
            "\n");
}

TEST_F(EmulatorReplies, BmTwiceSaysAlreadyOnThe2ndTime) {
  EXPECT_EQ(send("BM\n"), "BM\n00P\n\n");
  EXPECT_EQ(send("BM\n"), "BM\n02R\n\n");
  EXPECT_TRUE(emu.laser_on());
  EXPECT_EQ(send("QT\n"), "QT\n00P\n\n");
  EXPECT_FALSE(emu.laser_on());
}

TEST_F(EmulatorReplies, GdThreeStepsEncodedByHand) {
  send("BM\n");
  EXPECT_EQ(send("GD0044004601\n", 1234 * kMs), "GD0044004601\n00P\n00CBU\n0?X00D1GPc\n\n");
}

TEST_F(EmulatorReplies, GdWithLaserOffIsStatus10) {
  EXPECT_EQ(send("GD0044004601\n"), "GD0044004601\n10Q\n\n");
}

TEST_F(EmulatorReplies, BadParametersGetTheirStatus) {
  send("BM\n");
  EXPECT_EQ(send("GD0044072"), "");                            // nothing before the end of the line
  EXPECT_EQ(send("X01\n"), "GD0044072X01\n02R\n\n");           // end step not a number
  EXPECT_EQ(send("GD0044080001\n"), "GD0044080001\n04T\n\n");  // end step beyond AMAX
  EXPECT_EQ(send("GD004400\n"), "GD004400\n0Cc\n\n");          // parameters missing
}

TEST_F(EmulatorReplies, UnknownCommandIs0E) {
  EXPECT_EQ(send("XY\n"), "XY\n0Ee\n\n");
  EXPECT_EQ(emu.counters().unknown_commands, 1u);
}

TEST_F(EmulatorReplies, AnyChunkingGivesTheSameBytes) {
  const std::string whole = send("BM\nGD0044004601\nVV\n", 1234 * kMs);
  sim::ScipEmulator other{sim::ScipEmulatorConfig{}, &source, 0};
  const std::string in = "BM\r\nGD0044004601\rVV\n";  // CR, CR LF and LF all end a command
  std::string out;
  for (char c : in) {
    other.on_bytes(std::span<const char>(&c, 1), 1234 * kMs);
  }
  const auto p = other.pending();
  out.assign(p.data(), p.size());
  EXPECT_EQ(out, whole);
}

TEST_F(EmulatorReplies, MdAcksThenStreamsEveryPeriod) {
  EXPECT_EQ(send("MD0044004601000\n", 0), "MD0044004601000\n00P\n\n");
  EXPECT_TRUE(emu.laser_on());  // MD switches the laser on
  EXPECT_EQ(emu.next_event_ns(), 100 * kMs);
  emu.on_time(99 * kMs);
  EXPECT_EQ(take(99 * kMs), "");
  emu.on_time(100 * kMs);
  // Time stamp 100 ms = 1 * 64 + 36 -> "001T" (36 + 0x30 = 0x54), sum 0x30 * 2 + 0x31 + 0x54 =
  // 0xE5 -> 0x25 + 0x30 = 'U'.
  EXPECT_EQ(take(100 * kMs), "MD0044004601000\n99b\n001TU\n0?X00D1GPc\n\n");
  emu.on_time(200 * kMs);
  take(200 * kMs);
  EXPECT_EQ(emu.counters().scans_sent, 2u);
  EXPECT_EQ(send("QT\n", 250 * kMs), "QT\n00P\n\n");
  emu.on_time(1000 * kMs);
  EXPECT_EQ(emu.counters().scans_sent, 2u);  // stopped by QT
}

TEST_F(EmulatorReplies, MdWithScanCountCountsDownAndStops) {
  send("MD0044004601002\n", 0);
  emu.on_time(100 * kMs);
  const std::string first = take(100 * kMs);
  EXPECT_EQ(first.substr(0, 16), "MD0044004601001\n");
  emu.on_time(200 * kMs);
  const std::string second = take(200 * kMs);
  EXPECT_EQ(second.substr(0, 16), "MD0044004601000\n");
  emu.on_time(300 * kMs);
  EXPECT_EQ(take(300 * kMs), "");
  EXPECT_FALSE(emu.streaming());
}

}  // namespace
