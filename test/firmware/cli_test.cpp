// orbitd's argument parsing: every accepted form and every refusal with its message.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "orbit/fw/cli.hpp"

namespace orbit::fw {
namespace {

CliParse parse(std::vector<std::string> args) {
  return parse_cli(args);
}

TEST(OrbitdCli, DemoWithAllOptions) {
  const CliParse r = parse(
      {"--config", "a.yaml", "--hal", "sim", "--demo", "--duration", "2.5", "--log", "x.csv"});
  ASSERT_EQ(r.error, "");
  EXPECT_EQ(r.options.config, "a.yaml");
  EXPECT_EQ(r.options.hal, HalKind::sim);
  EXPECT_TRUE(r.options.demo);
  EXPECT_FALSE(r.options.check_config);
  EXPECT_EQ(r.options.duration, 2.5);
  EXPECT_EQ(r.options.log, "x.csv");
}

TEST(OrbitdCli, EqualsFormAndDefaults) {
  const CliParse r = parse({"--demo", "--duration=4", "--log=y.csv"});
  ASSERT_EQ(r.error, "");
  EXPECT_EQ(r.options.duration, 4.0);
  EXPECT_EQ(r.options.log, "y.csv");
  EXPECT_EQ(r.options.config, "");  // main falls back to default_config_path()
  EXPECT_EQ(parse({"--demo"}).options.duration, 10.0);
}

TEST(OrbitdCli, HelpWinsOverMissingMode) {
  EXPECT_TRUE(parse({"--help"}).options.help);
  EXPECT_EQ(parse({"-h"}).error, "");
  EXPECT_NE(usage_text().find("--hal sim"), std::string::npos);
}

TEST(OrbitdCli, ScenarioLockstepWithLog) {
  const CliParse r = parse({"--hal", "sim", "--scenario", "config/scenarios/paper_case1.yaml",
                            "--lockstep", "--log", "case1.csv"});
  ASSERT_EQ(r.error, "");
  EXPECT_EQ(r.options.scenario, "config/scenarios/paper_case1.yaml");
  EXPECT_TRUE(r.options.lockstep);
  EXPECT_EQ(r.options.log, "case1.csv");
  EXPECT_FALSE(r.options.demo);
}

TEST(OrbitdCli, RealClockRuns) {
  const CliParse scenario = parse({"--scenario", "s.yaml", "--log", "rt.csv", "--no-rt"});
  ASSERT_EQ(scenario.error, "");
  EXPECT_TRUE(scenario.options.real_clock());
  EXPECT_TRUE(scenario.options.no_rt);
  EXPECT_EQ(scenario.options.timing_run, 0.0);

  const CliParse timing = parse({"--timing-run=60", "--report", "r.json"});
  ASSERT_EQ(timing.error, "");
  EXPECT_TRUE(timing.options.real_clock());
  EXPECT_EQ(timing.options.timing_run, 60.0);
  EXPECT_EQ(timing.options.report, "r.json");
  EXPECT_EQ(timing.options.scenario, default_scenario_path());  // paper case 1 unless given
  EXPECT_FALSE(timing.options.no_rt);

  const CliParse named = parse({"--timing-run", "2", "--scenario", "s.yaml"});
  ASSERT_EQ(named.error, "");
  EXPECT_EQ(named.options.scenario, "s.yaml");

  EXPECT_FALSE(parse({"--scenario", "s.yaml", "--lockstep"}).options.real_clock());
}

TEST(OrbitdCli, CanHal) {
  const CliParse r = parse({"--hal", "can", "--timing-run", "3", "--can-fds", "3,4"});
  ASSERT_EQ(r.error, "");
  EXPECT_EQ(r.options.hal, HalKind::can);
  EXPECT_EQ(r.options.can_arm_fd, 3);
  EXPECT_EQ(r.options.can_base_fd, 4);
  const CliParse shared = parse({"--hal=can", "--scenario", "s.yaml", "--can-fds=7"});
  ASSERT_EQ(shared.error, "");
  EXPECT_EQ(shared.options.can_arm_fd, 7);
  EXPECT_EQ(shared.options.can_base_fd, -1) << "one fd: arm and base share the bus";
  const CliParse calibrate = parse({"--hal", "can", "--calibrate-arm"});
  ASSERT_EQ(calibrate.error, "");
  EXPECT_TRUE(calibrate.options.calibrate_arm);
  EXPECT_EQ(parse({"--hal", "can", "--check-config"}).error, "");
}

TEST(OrbitdCli, OperatorInputs) {
  const CliParse udp = parse({"--timing-run", "5", "--input", "udp:7400", "--key", "k.key"});
  ASSERT_EQ(udp.error, "");
  EXPECT_EQ(udp.options.input, "udp:7400");
  EXPECT_EQ(udp.options.key, "k.key");
  const CliParse pad =
      parse({"--scenario", "s.yaml", "--input=joystick:/dev/input/js0", "--mapping", "m.yaml"});
  ASSERT_EQ(pad.error, "");
  EXPECT_EQ(pad.options.input, "joystick:/dev/input/js0");
  EXPECT_EQ(pad.options.mapping, "m.yaml");
  EXPECT_EQ(parse({"--timing-run", "1", "--input", "scenario"}).options.input, "")
      << "scenario: the default";
}

TEST(OrbitdCli, RangeSensors) {
  const CliParse r = parse({"--hal", "can", "--scenario", "s.yaml", "--scanner",
                            "scip:/dev/ttyACM0", "--wrist=depthd:/run/orbit/depth.sock"});
  ASSERT_EQ(r.error, "");
  EXPECT_EQ(r.options.scanner, "/dev/ttyACM0");
  EXPECT_EQ(r.options.wrist, "/run/orbit/depth.sock");
  const CliParse sim = parse({"--timing-run", "1", "--scanner", "sim", "--wrist", "sim"});
  ASSERT_EQ(sim.error, "");
  EXPECT_EQ(sim.options.scanner, "") << "sim: the simulator's, the default";
  EXPECT_EQ(sim.options.wrist, "");
}

TEST(OrbitdCli, CheckConfigMode) {
  const CliParse r = parse({"--check-config", "--config", "c.yaml"});
  ASSERT_EQ(r.error, "");
  EXPECT_TRUE(r.options.check_config);
}

struct Refusal {
  std::vector<std::string> args;
  std::string message;
};

TEST(OrbitdCli, RefusalsNameTheProblem) {
  const std::vector<Refusal> cases = {
      {{"--hal", "can", "--demo"},
       "--hal can runs on the real clock only: --scenario FILE (without --lockstep), "
       "--timing-run S or --check-config"},
      {{"--hal", "can", "--scenario", "s.yaml", "--lockstep"},
       "--hal can runs on the real clock only: --scenario FILE (without --lockstep), "
       "--timing-run S or --check-config"},
      {{"--hal", "ethercat", "--demo"}, "--hal: unknown HAL 'ethercat' (available: sim, can)"},
      {{"--calibrate-arm"},
       "--calibrate-arm needs --hal can (the simulator has nothing to calibrate)"},
      {{"--hal", "can", "--calibrate-arm", "--check-config"},
       "--demo, --scenario, --timing-run, --check-config and --calibrate-arm exclude each other"},
      {{"--timing-run", "2", "--can-fds", "3,4"}, "--can-fds applies to --hal can only"},
      {{"--timing-run", "2", "--input", "tcp:7400"},
       "--input: expected udp:[ADDR:]PORT, joystick:DEVICE or scenario, got 'tcp:7400'"},
      {{"--scenario", "s.yaml", "--lockstep", "--input", "udp:7400", "--key", "k"},
       "--input applies to real-clock runs only (--scenario without --lockstep, --timing-run)"},
      {{"--timing-run", "2", "--input", "udp:7400"},
       "--input udp: needs --key FILE (the operator link's pre-shared key)"},
      {{"--timing-run", "2", "--key", "k"}, "--key applies to --input udp: only"},
      {{"--timing-run", "2", "--input", "udp:7400", "--key", "k", "--mapping", "m.yaml"},
       "--mapping applies to --input joystick: only"},
      {{"--hal", "can", "--timing-run", "2", "--can-fds", "2"},
       "--can-fds: expected ARM_FD or ARM_FD,BASE_FD (open fds >= 3), got '2'"},
      {{"--hal", "can", "--timing-run", "2", "--can-fds", "4,4"},
       "--can-fds: expected ARM_FD or ARM_FD,BASE_FD (open fds >= 3), got '4,4'"},
      {{"--hal", "can", "--timing-run", "2", "--can-fds", "4,x"},
       "--can-fds: expected ARM_FD or ARM_FD,BASE_FD (open fds >= 3), got '4,x'"},
      {{"--timing-run", "2", "--scanner", "/dev/ttyACM0"},
       "--scanner: expected scip:DEVICE or sim, got '/dev/ttyACM0'"},
      {{"--timing-run", "2", "--scanner", "scip:"}, "--scanner scip: needs a device path"},
      {{"--timing-run", "2", "--wrist", "openni"},
       "--wrist: expected depthd:SOCKET or sim, got 'openni'"},
      {{"--timing-run", "2", "--wrist", "depthd:"}, "--wrist depthd: needs a socket path"},
      {{"--scenario", "s.yaml", "--lockstep", "--wrist", "depthd:/tmp/d"},
       "--scanner and --wrist apply to real-clock runs only (--scenario without --lockstep, "
       "--timing-run)"},
      {{"--demo", "--frobnicate"}, "unknown option '--frobnicate' (see --help)"},
      {{"--demo", "extra"}, "unexpected argument 'extra' (see --help)"},
      {{"--demo", "--config"}, "--config needs a value"},
      {{"--demo", "--config="}, "--config needs a non-empty value"},
      {{"--demo", "--duration", "abc"}, "--duration: expected seconds in (0, 3600], got 'abc'"},
      {{"--demo", "--duration", "-1"}, "--duration: expected seconds in (0, 3600], got '-1'"},
      {{"--demo", "--duration", "0"}, "--duration: expected seconds in (0, 3600], got '0'"},
      {{"--demo", "--duration", "nan"}, "--duration: expected seconds in (0, 3600], got 'nan'"},
      {{"--demo", "--duration", "4000"}, "--duration: expected seconds in (0, 3600], got '4000'"},
      {{"--demo", "--duration", "2s"}, "--duration: expected seconds in (0, 3600], got '2s'"},
      {{"--demo", "--demo"}, "--demo given twice"},
      {{"--demo=yes"}, "--demo takes no value"},
      {{"--demo", "--check-config"},
       "--demo, --scenario, --timing-run, --check-config and --calibrate-arm exclude each other"},
      {{"--demo", "--scenario", "s.yaml", "--lockstep"},
       "--demo, --scenario, --timing-run, --check-config and --calibrate-arm exclude each other"},
      {{"--demo", "--timing-run", "5"},
       "--demo, --scenario, --timing-run, --check-config and --calibrate-arm exclude each other"},
      {{"--log", "x.csv"}, "--log applies to --scenario, --timing-run or --demo only"},
      {{"--scenario", "s.yaml", "--duration", "3"}, "--duration applies to --demo only"},
      {{"--demo", "--lockstep"},
       "--lockstep applies to --scenario only (a timing run is on the real clock)"},
      {{"--timing-run", "5", "--lockstep"},
       "--lockstep applies to --scenario only (a timing run is on the real clock)"},
      {{"--scenario", "s.yaml", "--lockstep", "--no-rt"},
       "--no-rt applies to real-clock runs only (--timing-run, --scenario without --lockstep)"},
      {{"--scenario", "s.yaml", "--lockstep", "--report", "r.json"},
       "--report applies to real-clock runs only (--timing-run, --scenario without --lockstep)"},
      {{"--timing-run", "0"}, "--timing-run: expected seconds in (0, 86400], got '0'"},
      {{"--timing-run", "1e6"}, "--timing-run: expected seconds in (0, 86400], got '1e6'"},
      {{"--timing-run", "x"}, "--timing-run: expected seconds in (0, 86400], got 'x'"},
      {{"--scenario="}, "--scenario needs a non-empty value"},
      {{},
       "nothing to run: give --scenario FILE [--lockstep], --timing-run S, --demo, "
       "--check-config or --calibrate-arm"},
  };
  for (const Refusal& c : cases) {
    std::string joined;
    for (const auto& a : c.args) joined += a + " ";
    EXPECT_EQ(parse(c.args).error, c.message) << "args: " << joined;
  }
}

}  // namespace
}  // namespace orbit::fw
