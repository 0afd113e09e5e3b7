// orbitd: parse the command line, load and validate the configuration, run what was asked.
// Exit status: 0 success, 1 configuration or run-time error, 2 bad arguments.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "orbit/fw/cli.hpp"
#include "orbit/fw/config.hpp"
#include "orbit/fw/demo.hpp"
#include "orbit/fw/scenario.hpp"
#include "orbit/fw/scenario_run.hpp"
#include "orbit/fw/sim_setup.hpp"

namespace {

constexpr int kExitError = 1;
constexpr int kExitUsage = 2;

void print_summary(const orbit::fw::OrbitdConfig& cfg, const orbit::control::RobotModel& model) {
  std::printf("config %s: valid\n", cfg.source.c_str());
  std::printf("robot  %s: 5 arm joints, footprint %.3f x %.3f m, base_link %.4f m above floor\n",
              cfg.robot.urdf.c_str(), model.footprint.length, model.footprint.width,
              model.base_link_height);
  std::printf("loop   period %.6g s, SCHED_FIFO %d on CPU %d\n", cfg.loop.period,
              cfg.loop.rt_priority, cfg.loop.cpu);
}

int run(const std::vector<std::string>& args) {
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
    return 0;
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
    return run(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const orbit::fw::ConfigError& e) {
    std::fprintf(stderr, "orbitd: configuration error: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orbitd: %s\n", e.what());
  }
  return kExitError;
}
