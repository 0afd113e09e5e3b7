// orbit-scip-emu: an emulated Hokuyo URG-04LX (SCIP 2.0) on a pseudo-terminal, for running the
// scanner driver or orbitd without the hardware. The laser stands at --laser in a static scene:
// a rectangular room (--room) plus vertical cylinders (--cylinder). Faults: see --help.
// Exit: 0 after --duration or SIGINT/SIGTERM; 1 on a runtime error; 2 on a usage error.
#include <signal.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "orbit/fw/config_error.hpp"
#include "orbit/fw/scenario.hpp"
#include "orbit/hal/monotonic_clock.hpp"
#include "orbit/sim/scene.hpp"
#include "orbit/sim/scene_scan_source.hpp"
#include "orbit/sim/scip_emulator.hpp"
#include "orbit/sim/scip_pty_server.hpp"

namespace {

using namespace orbit;

constexpr const char* kProgram = "orbit-scip-emu";
constexpr const char* kUsage =
    "usage: orbit-scip-emu [options]\n"
    "  --link PATH            symlink to the pty slave (default /tmp/orbit-scip0)\n"
    "  --room W,H             walls of a W x H m room centred on the laser (default 4,3; 0,0: "
    "none)\n"
    "  --cylinder X,Y,R       a vertical cylinder (m, world), repeatable\n"
    "  --laser X,Y,YAW        the laser's pose on the floor plane (default 0,0,0)\n"
    "  --laser-z Z            height of the scan plane above the floor (default 0.1 m)\n"
    "  --scenario PATH        take the scene (cube, points, cylinders) from a scenario file and\n"
    "                         put the laser at its initial base pose + (0.3, 0) in base_link\n"
    "                         (youbot-facts: Hokuyo at (0.3, 0, -0.03)); --room defaults to 0,0\n"
    "  --period-ms N          scan period (default 100)\n"
    "  --checksum-every N     every N-th scan data line gets a wrong checksum\n"
    "  --truncate-every N     every N-th scan is cut short\n"
    "  --stall-at S --stall-for T      no scans for T s from S s after start\n"
    "  --unplug-at S --unplug-for T    close the pty at S s; re-create after T s (T < 0: never)\n"
    "  --duration S           stop after S s (default: until SIGINT)\n";

bool parse_doubles(const char* text, std::vector<double>* out, std::size_t n) {
  out->clear();
  std::string s = text;
  std::size_t pos = 0;
  while (out->size() < n) {
    const std::size_t comma = s.find(',', pos);
    const std::string part =
        s.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    char* end = nullptr;
    const double v = std::strtod(part.c_str(), &end);
    if (part.empty() || end == nullptr || *end != '\0') {
      return false;
    }
    out->push_back(v);
    if (comma == std::string::npos) {
      break;
    }
    pos = comma + 1;
  }
  return out->size() == n;
}

int usage_error(const std::string& what) {
  std::fprintf(stderr, "%s: %s\n%s", kProgram, what.c_str(), kUsage);
  return 2;
}

constexpr std::int64_t kS = 1'000'000'000;

}  // namespace

int main(int argc, char** argv) {
  std::string link = "/tmp/orbit-scip0";
  double room_w = 4.0;
  double room_h = 3.0;
  std::vector<std::vector<double>> cylinders;
  std::vector<double> laser = {0.0, 0.0, 0.0};
  double laser_z = 0.1;
  std::string scenario_path;
  bool room_given = false;
  double period_ms = 100.0;
  unsigned checksum_every = 0;
  unsigned truncate_every = 0;
  double stall_at = -1.0;
  double stall_for = 0.0;
  double unplug_at = -1.0;
  double unplug_for = -1.0;
  double duration = -1.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (i + 1 >= argc) {
      return usage_error("missing value after " + a);
    }
    const char* v = argv[++i];
    std::vector<double> d;
    if (a == "--link") {
      link = v;
    } else if (a == "--room") {
      if (!parse_doubles(v, &d, 2) || d[0] < 0 || d[1] < 0) {
        return usage_error("--room wants W,H");
      }
      room_w = d[0];
      room_h = d[1];
      room_given = true;
    } else if (a == "--cylinder") {
      if (!parse_doubles(v, &d, 3) || d[2] <= 0) {
        return usage_error("--cylinder wants X,Y,R with R > 0");
      }
      cylinders.push_back(d);
    } else if (a == "--laser") {
      if (!parse_doubles(v, &laser, 3)) {
        return usage_error("--laser wants X,Y,YAW");
      }
    } else if (a == "--laser-z") {
      laser_z = std::atof(v);
    } else if (a == "--scenario") {
      scenario_path = v;
    } else if (a == "--period-ms") {
      period_ms = std::atof(v);
    } else if (a == "--checksum-every") {
      checksum_every = static_cast<unsigned>(std::atoi(v));
    } else if (a == "--truncate-every") {
      truncate_every = static_cast<unsigned>(std::atoi(v));
    } else if (a == "--stall-at") {
      stall_at = std::atof(v);
    } else if (a == "--stall-for") {
      stall_for = std::atof(v);
    } else if (a == "--unplug-at") {
      unplug_at = std::atof(v);
    } else if (a == "--unplug-for") {
      unplug_for = std::atof(v);
    } else if (a == "--duration") {
      duration = std::atof(v);
    } else {
      return usage_error("unknown option " + a);
    }
  }
  if (period_ms <= 0) {
    return usage_error("--period-ms must be > 0");
  }

  sim::Scene scene;
  if (!scenario_path.empty()) {
    try {
      const fw::Scenario sc = fw::load_scenario(scenario_path);
      constexpr double kLaserX = 0.3;  // base_link -> Hokuyo (youbot-facts.md)
      laser = {sc.base.x + kLaserX * std::cos(sc.base.theta),
               sc.base.y + kLaserX * std::sin(sc.base.theta), sc.base.theta};
      if (sc.cube_edge > 0 &&
          scene.set_cube({sc.cube_center, sc.cube_edge, sc.cube_yaw}) != sim::SceneResult::ok) {
        return usage_error("scenario cube refused by the scene");
      }
      for (const auto& p : sc.points) {
        if (scene.add_point_obstacle({p.x, p.y}) != sim::SceneResult::ok) {
          return usage_error("too many point obstacles");
        }
      }
      for (const auto& c : sc.cylinders) {
        if (scene.add_cylinder({c.x, c.y, c.radius, c.height}) != sim::SceneResult::ok) {
          return usage_error("too many cylinders");
        }
      }
    } catch (const fw::ConfigError& e) {
      std::fprintf(stderr, "%s: %s\n", kProgram, e.what());
      return 2;
    }
    if (!room_given) {
      room_w = room_h = 0.0;
    }
  }
  // A wall is a cylinder of 1 km radius: over a few metres its surface is flat to a few mm
  // (sagitta y^2 / 2R: 2 mm at 2 m), and Scene has no plane primitive.
  constexpr double kWallRadius = 1000.0;
  if (room_w > 0 && room_h > 0) {
    const double cx = laser[0];
    const double cy = laser[1];
    const sim::Cylinder walls[4] = {
        {cx + room_w / 2 + kWallRadius, cy, kWallRadius, sim::kInfiniteHeight},
        {cx - room_w / 2 - kWallRadius, cy, kWallRadius, sim::kInfiniteHeight},
        {cx, cy + room_h / 2 + kWallRadius, kWallRadius, sim::kInfiniteHeight},
        {cx, cy - room_h / 2 - kWallRadius, kWallRadius, sim::kInfiniteHeight},
    };
    for (const auto& w : walls) {
      if (scene.add_cylinder(w) != sim::SceneResult::ok) {
        return usage_error("scene full");
      }
    }
  }
  for (const auto& c : cylinders) {
    if (scene.add_cylinder({c[0], c[1], c[2], sim::kInfiniteHeight}) != sim::SceneResult::ok) {
      return usage_error("too many cylinders");
    }
  }
  scene.set_floor_enabled(false);  // a level scan plane never meets the floor

  Eigen::Isometry3d T_w_l = Eigen::Isometry3d::Identity();
  T_w_l.translation() = Eigen::Vector3d(laser[0], laser[1], laser_z);
  T_w_l.linear() = Eigen::AngleAxisd(laser[2], Eigen::Vector3d::UnitZ()).toRotationMatrix();

  sim::ScipEmulatorConfig config;
  config.scan_period_ns = static_cast<std::int64_t>(period_ms * 1e6);
  sim::SceneScanSource source(scene, config.params, [T_w_l](std::int64_t) { return T_w_l; });
  const std::int64_t start = hal::monotonic_now_ns();
  sim::ScipEmulator emu(config, &source, start);
  emu.set_checksum_every(checksum_every);
  emu.set_truncate_every(truncate_every);
  sim::ScipPtyServer server(emu, link);
  std::string error;
  if (!server.start(&error)) {
    std::fprintf(stderr, "%s: %s\n", kProgram, error.c_str());
    return 1;
  }
  std::printf("%s: slave %s, link %s\n", kProgram, server.slave_path().c_str(), link.c_str());
  std::fflush(stdout);

  sigset_t mask;
  sigemptyset(&mask);
  sigaddset(&mask, SIGINT);
  sigaddset(&mask, SIGTERM);
  sigprocmask(SIG_BLOCK, &mask, nullptr);
  const int sfd = signalfd(-1, &mask, SFD_CLOEXEC);

  // Run in segments between the scheduled faults.
  struct Action {
    double at;
    int kind;  // 0 stall, 1 unplug
  };
  std::vector<Action> actions;
  if (stall_at >= 0) {
    actions.push_back({stall_at, 0});
  }
  if (unplug_at >= 0) {
    actions.push_back({unplug_at, 1});
  }
  std::sort(actions.begin(), actions.end(),
            [](const Action& a, const Action& b) { return a.at < b.at; });
  const std::int64_t end =
      duration >= 0 ? start + static_cast<std::int64_t>(duration * kS) : sim::ScipEmulator::kNever;
  int rc = 0;
  std::size_t next = 0;
  for (;;) {
    std::int64_t until = end;
    if (next < actions.size()) {
      until = std::min(until, start + static_cast<std::int64_t>(actions[next].at * kS));
    }
    rc = server.run(sfd, until);
    if (rc != 0 || hal::monotonic_now_ns() < until || until == end) {
      break;  // a signal, an error or the end
    }
    if (actions[next].kind == 0) {
      emu.stall_for(static_cast<std::int64_t>(stall_for * kS));
      std::printf("%s: stall for %.3f s\n", kProgram, stall_for);
    } else {
      server.request_unplug(unplug_for >= 0 ? static_cast<std::int64_t>(unplug_for * kS) : -1);
      std::printf("%s: unplug (re-create after %.3f s)\n", kProgram, unplug_for);
    }
    std::fflush(stdout);
    ++next;
  }
  const sim::ScipEmulatorCounters& c = emu.counters();
  std::printf("%s: %s\n", kProgram,
              sim::counters_line(c, server.counters().unplugs, server.counters().replugs).c_str());
  return rc;
}
