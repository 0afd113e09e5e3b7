// orbitd: parse the command line, load and validate the configuration, run what was asked.
// Exit status: 0 success, 1 configuration or run-time error, 2 bad arguments, 3 a real-clock run
// that ended in FAULT.
#include <cstdint>
#include <cstdio>
#include <exception>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "orbit/fw/can_drives.hpp"
#include "orbit/fw/cli.hpp"
#include "orbit/fw/config.hpp"
#include "orbit/fw/demo.hpp"
#include "orbit/fw/gamepad/gamepad_mapping.hpp"
#include "orbit/fw/joystick_input.hpp"
#include "orbit/fw/link/key_file.hpp"
#include "orbit/fw/range_sensor_setup.hpp"
#include "orbit/fw/realtime_run.hpp"
#include "orbit/fw/scenario.hpp"
#include "orbit/fw/scenario_run.hpp"
#include "orbit/fw/sim_setup.hpp"
#include "orbit/fw/supervisor.hpp"
#include "orbit/fw/udp_operator_link.hpp"

namespace {

constexpr int kExitError = 1;
constexpr int kExitUsage = 2;
constexpr int kExitFault = 3;  // the supervisor latched a FAULT: an operator must look first

void print_summary(const orbit::fw::OrbitdConfig& cfg, const orbit::control::RobotModel& model) {
  std::printf("config %s: valid\n", cfg.source.c_str());
  std::printf("robot  %s: 5 arm joints, footprint %.3f x %.3f m, base_link %.4f m above floor\n",
              cfg.robot.urdf.c_str(), model.footprint.length, model.footprint.width,
              model.base_link_height);
  std::printf("loop   period %.6g s, SCHED_FIFO %d on CPU %d\n", cfg.loop.period,
              cfg.loop.rt_priority, cfg.loop.cpu);
}

void print_can_budget(const orbit::fw::OrbitdConfig& cfg, double period_s) {
  for (const orbit::fw::CanBusBudget& b : orbit::fw::can_bus_budgets(cfg.can, period_s)) {
    std::printf(
        "can    %s (%s%s%s): %d TMCL frames per %.3g ms cycle, %.3f ms of bus time worst "
        "case at %d bit/s: %.1f %% load (limit %.0f %%)\n",
        b.interface.c_str(), b.carries_arm ? "arm" : "",
        b.carries_arm && b.carries_base ? " + " : "", b.carries_base ? "base" : "",
        b.load.frames_per_cycle, period_s * 1e3, b.load.bus_time_s * 1e3, cfg.can.bitrate,
        b.load.load * 100.0, cfg.can.max_bus_load * 100.0);
  }
}

std::string fault_causes_text(std::uint32_t causes) {
  std::string text;
  if ((causes & orbit::fw::kCauseDrive) != 0) {
    text += " a drive reported a fault;";
  }
  if ((causes & orbit::fw::kCauseFeedbackLost) != 0) {
    text += " drive feedback lost;";
  }
  if ((causes & orbit::fw::kCauseOverruns) != 0) {
    text += " loop overruns;";
  }
  if ((causes & orbit::fw::kCauseConfiguration) != 0) {
    text += " measured state unusable;";
  }
  return text + " (the log's fault_causes and drive_faults columns have the bits)";
}

// The operator of a real-clock run (--input); null: the scenario's profiles. The key and the
// mapping are loaded now, so their errors come before anything moves.
orbit::fw::InputFactory make_input_factory(const orbit::fw::CliOptions& opt,
                                           const orbit::fw::OrbitdConfig& cfg) {
  const orbit::fw::OperatorConfig speeds = cfg.operator_input;
  if (opt.input.rfind("udp:", 0) == 0) {
    const orbit::fw::UdpEndpoint endpoint = orbit::fw::parse_udp_endpoint(opt.input);
    const orbit::fw::link::Key key = orbit::fw::link::load_key_file(opt.key);
    return [endpoint, key, speeds](const orbit::fw::InputContext& context) {
      auto link = std::make_unique<orbit::fw::UdpOperatorLink>(endpoint, key, speeds, context);
      std::printf("operator link    udp:%d, nonce %016llx\n", link->port(),
                  static_cast<unsigned long long>(link->receiver_nonce()));
      std::fflush(stdout);
      return std::unique_ptr<orbit::fw::InputThread>(std::move(link));
    };
  }
  if (opt.input.rfind("joystick:", 0) == 0) {
    const std::string device = opt.input.substr(std::string("joystick:").size());
    const orbit::fw::gamepad::GamepadMapping mapping =
        opt.mapping.empty() ? orbit::fw::gamepad::default_xbox_mapping()
                            : orbit::fw::gamepad::load_gamepad_mapping(opt.mapping);
    return [device, mapping, speeds](const orbit::fw::InputContext& context) {
      return std::unique_ptr<orbit::fw::InputThread>(
          std::make_unique<orbit::fw::JoystickInput>(device, mapping, speeds, context));
    };
  }
  return {};
}

// The --hal can devices: over --can-fds when given, else the configured interfaces.
std::unique_ptr<orbit::fw::CanDrives> make_can_drives(const orbit::fw::CliOptions& opt,
                                                      const orbit::fw::OrbitdConfig& cfg,
                                                      const orbit::control::RobotModel& model,
                                                      double period_s,
                                                      const orbit::control::BasePose& origin) {
  if (opt.can_arm_fd >= 0) {
    return std::make_unique<orbit::fw::CanDrives>(cfg, model, period_s, origin, opt.can_arm_fd,
                                                  opt.can_base_fd);
  }
  return std::make_unique<orbit::fw::CanDrives>(cfg, model, period_s, origin);
}

int calibrate_arm(const orbit::fw::CliOptions& opt, const orbit::fw::OrbitdConfig& cfg,
                  const orbit::control::RobotModel& model) {
  const auto can = make_can_drives(opt, cfg, model, cfg.loop.period, {});
  orbit::fw::CanDrives& drives = *can;
  std::printf("calibrating the arm on %s: every joint moves into its end stop\n",
              cfg.can.arm_interface.c_str());
  std::fflush(stdout);
  constexpr double kJointTimeoutS = 90.0;  // J1's full travel at 1 joint rpm is ~56 s
  const auto r = drives.arm().calibrate(kJointTimeoutS, [](const std::string& line) {
    std::printf("  %s\n", line.c_str());
    std::fflush(stdout);
  });
  std::printf("%s\n", r.message.c_str());
  return r.ok ? 0 : kExitError;
}

int run_real_clock(const orbit::fw::CliOptions& opt, const orbit::fw::OrbitdConfig& cfg,
                   const orbit::control::RobotModel& model, const std::string& command_line) {
  const orbit::fw::Scenario sc = orbit::fw::load_scenario(opt.scenario);
  orbit::fw::RealtimeRunOptions ro;
  ro.make_input = make_input_factory(opt, cfg);
  std::unique_ptr<orbit::fw::CanDrives> can;
  if (opt.hal == orbit::fw::HalKind::can) {
    can = make_can_drives(opt, cfg, model, sc.period, sc.base);
    ro.arm = &can->arm();
    ro.base = &can->base();
  }
  const orbit::fw::RealRangeSensors sensors = orbit::fw::make_range_sensors(opt, cfg);
  ro.scanner = sensors.scanner.get();
  ro.wrist = sensors.wrist.get();
  ro.realtime = !opt.no_rt;
  ro.duration_s = opt.timing_run;
  ro.log_path = opt.log;
  ro.command_line = command_line;
  if (!opt.report.empty()) {
    // Opened before the run, so a bad path fails now and not after an hour of measuring.
    std::ofstream probe(opt.report);
    if (!probe) {
      throw orbit::fw::ConfigError(opt.report + ": cannot write the report");
    }
  }
  const orbit::fw::RealtimeRunResult r = orbit::fw::run_realtime_sim(cfg, model, sc, ro);
  std::fputs(orbit::fw::timing_summary(r.setup, *r.stats).c_str(), stdout);
  std::printf(
      "supervisor       %s at the end%s; telemetry: %lld rows, %llu dropped%s%s\n",
      orbit::fw::to_string(r.final_state), r.stopped_by_signal ? " (stopped by a signal)" : "",
      static_cast<long long>(r.log_rows), static_cast<unsigned long long>(r.telemetry_dropped),
      opt.log.empty() ? "" : ", log ", opt.log.c_str());
  if (!opt.report.empty()) {
    std::ofstream report(opt.report);
    orbit::fw::write_timing_report_json(report, r.setup, *r.stats);
    if (!report) {
      throw orbit::fw::ConfigError(opt.report + ": writing the report failed");
    }
    std::printf("report           %s\n", opt.report.c_str());
  }
  if (can) {
    std::fputs(can->counters_summary().c_str(), stdout);
  }
  if (!r.input_summary.empty()) {
    std::printf("%s\n", r.input_summary.c_str());
  }
  std::fputs(sensors.summary().c_str(), stdout);
  if (r.final_state == orbit::fw::SupervisorState::fault) {
    std::fprintf(stderr, "orbitd: the run ended in FAULT:%s\n",
                 fault_causes_text(r.fault_causes).c_str());
    return kExitFault;
  }
  return 0;
}

int run(const std::vector<std::string>& args, const std::string& command_line) {
  const orbit::fw::CliParse parsed = orbit::fw::parse_cli(args);
  if (!parsed.error.empty()) {
    std::fprintf(stderr, "orbitd: %s\n", parsed.error.c_str());
    return kExitUsage;
  }
  const orbit::fw::CliOptions& opt = parsed.options;
  if (opt.help) {
    std::fputs(orbit::fw::usage_text().c_str(), stdout);
    return 0;
  }
  const std::string config_path =
      opt.config.empty() ? orbit::fw::default_config_path() : opt.config;
  const orbit::fw::OrbitdConfig cfg = orbit::fw::load_config(config_path);
  const orbit::control::RobotModel model = orbit::fw::robot_model_from_config(cfg);

  if (opt.check_config) {
    print_summary(cfg, model);
    if (opt.hal == orbit::fw::HalKind::can) {
      print_can_budget(cfg, cfg.loop.period);
      const auto drives = make_can_drives(opt, cfg, model, cfg.loop.period, {});
      std::printf("can    every drive answered; drive watchdog (GP 90) %.0f ms\n",
                  cfg.can.drive_timeout * 1e3);
      auto print_versions = [](const char* device, const orbit::hal::tmcl::DriveGroup& g) {
        std::printf("can    %s drives:", device);
        for (int d = 0; d < g.setup().drive_count; ++d) {
          const std::int32_t v = g.firmware_version(d);
          std::printf(" %d: TMCM-%d V%d.%02d%s", static_cast<int>(g.setup().drives[d].receive_id),
                      v >> 16, (v >> 8) & 0xFF, v & 0xFF,
                      g.status().faults != 0 ? " (faults latched)" : "");
        }
        std::printf("\n");
      };
      print_versions("arm", drives->arm().drives());
      print_versions("base", drives->base().drives());
    }
    return 0;
  }
  if (opt.calibrate_arm) {
    return calibrate_arm(opt, cfg, model);
  }
  if (opt.real_clock()) {
    return run_real_clock(opt, cfg, model, command_line);
  }
  if (!opt.scenario.empty()) {
    const orbit::fw::Scenario sc = orbit::fw::load_scenario(opt.scenario);
    const orbit::fw::ScenarioSummary s = orbit::fw::run_scenario(cfg, model, sc, opt.log);
    std::printf(
        "scenario %s: %lld cycles, %.6g s simulated in %.3f s, QP not optimal in %lld cycles, "
        "nearest obstacle %.3f m, lowest camera %.3f m%s%s\n",
        opt.scenario.c_str(), static_cast<long long>(s.cycles), s.simulated_s, s.wall_s,
        static_cast<long long>(s.non_optimal), s.min_true_obstacle_distance, s.min_camera_altitude,
        opt.log.empty() ? "" : ", log ", opt.log.c_str());
    return 0;
  }
  const orbit::fw::DemoSummary s = orbit::fw::run_demo(cfg, model, opt.duration, opt.log);
  std::printf(
      "demo: %lld cycles, %.6g s simulated, max joint speed %.4f rad/s, max tracking error "
      "%.3g rad%s%s\n",
      static_cast<long long>(s.cycles), s.duration, s.max_joint_speed, s.max_tracking_error,
      opt.log.empty() ? "" : ", log ", opt.log.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(std::vector<std::string>(argv + 1, argv + argc),
               orbit::fw::join_command_line(argc, argv));
  } catch (const orbit::fw::ConfigError& e) {
    std::fprintf(stderr, "orbitd: configuration error: %s\n", e.what());
  } catch (const orbit::fw::RealtimeError& e) {
    std::fprintf(stderr, "orbitd: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orbitd: %s\n", e.what());
  }
  return kExitError;
}
