// orbit-drive-emu: the youBot's TMCL drive modules on CAN interfaces or inherited fds, for HAL
// tests (tmcl_emulator.hpp: behaviour, tmcl_emulator_cli.hpp: options). Exit: 0 after --duration,
// SIGINT/SIGTERM or when every peer hung up; 1 on a runtime error (socket, poll, pty); 2 on a usage
// error (including a bad --config / --scenario). With --scip-link / --depth-socket the emulated
// robot's laser and wrist depth run in the same loop (emulated_sensors.hpp).
#include <fcntl.h>
#include <signal.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <vector>

#include "emulated_sensors.hpp"

#include "orbit/hal/can/can_transport.hpp"
#include "orbit/hal/can/youbot_bus_layout.hpp"
#include "orbit/sim/tmcl_emulator.hpp"
#include "orbit/sim/tmcl_emulator_cli.hpp"
#include "orbit/sim/tmcl_emulator_server.hpp"

namespace {

using namespace orbit;

constexpr const char* kProgram = "orbit-drive-emu";

#ifndef ORBIT_DEFAULT_CONFIG
#error "ORBIT_DEFAULT_CONFIG must be defined by the build (orbitd's default configuration)"
#endif

// As orbitd: $ORBITD_CONFIG, else the build's default.
std::string default_config() {
  const char* env = std::getenv("ORBITD_CONFIG");
  return env != nullptr && *env != '\0' ? env : ORBIT_DEFAULT_CONFIG;
}

int usage_error(const std::string& what) {
  std::fprintf(stderr, "%s: %s (see %s --help)\n", kProgram, what.c_str(), kProgram);
  return 2;
}

void print_stats(const sim::TmclEmulator& emu, const sim::EmulatorServer& server) {
  std::printf("%s: stats\n", kProgram);
  std::printf(
      "module port requests replies errors no_reply late garbage bus_off_ignored "
      "watchdog_trips\n");
  for (int id = hal::youbot::kMinModuleId; id <= hal::youbot::kMaxModuleId; ++id) {
    const auto m = static_cast<std::uint8_t>(id);
    if (!emu.emulated(m)) {
      continue;
    }
    const sim::ModuleCounters& c = emu.counters(m);
    std::printf("%6d %4d %8llu %7llu %6llu %8llu %4llu %7llu %15llu %14llu\n", id, emu.port_of(m),
                static_cast<unsigned long long>(c.requests),
                static_cast<unsigned long long>(c.replies),
                static_cast<unsigned long long>(c.error_replies),
                static_cast<unsigned long long>(c.no_reply),
                static_cast<unsigned long long>(c.late), static_cast<unsigned long long>(c.garbage),
                static_cast<unsigned long long>(c.bus_off_ignored),
                static_cast<unsigned long long>(c.watchdog_trips));
  }
  const sim::EmulatorCounters& g = emu.counters();
  const sim::EmulatorServerCounters& s = server.counters();
  std::printf(
      "undecodable %llu foreign %llu queue_full %llu bus_off_dropped %llu rx %llu "
      "rx_bad_size %llu tx %llu tx_dropped %llu\n",
      static_cast<unsigned long long>(g.undecodable), static_cast<unsigned long long>(g.foreign),
      static_cast<unsigned long long>(g.queue_full),
      static_cast<unsigned long long>(g.bus_off_dropped),
      static_cast<unsigned long long>(s.rx_frames), static_cast<unsigned long long>(s.rx_bad_size),
      static_cast<unsigned long long>(s.tx_frames), static_cast<unsigned long long>(s.tx_dropped));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const sim::EmulatorCliResult cli = sim::parse_emulator_args(argc, argv);
  if (!cli.ok) {
    return usage_error(cli.error);
  }
  const sim::EmulatorOptions& o = cli.options;
  if (o.help) {
    std::fputs(sim::emulator_usage(), stdout);
    return 0;
  }
  const char* const names[2] = {o.single_bus ? "--bus-fd" : "--arm-fd", "--base-fd"};
  for (int p = 0; p < sim::kEmulatorPortCount; ++p) {
    if (o.ports[p].fd >= 0 && fcntl(o.ports[p].fd, F_GETFD) < 0) {
      return usage_error(std::string(names[p]) + " " + std::to_string(o.ports[p].fd) +
                         ": not an open file descriptor");
    }
  }

  // Signals are taken through a signalfd polled with the ports: no handler, no race.
  sigset_t mask;
  sigemptyset(&mask);
  sigaddset(&mask, SIGINT);
  sigaddset(&mask, SIGTERM);
  sigprocmask(SIG_BLOCK, &mask, nullptr);
  signal(SIGPIPE, SIG_IGN);
  const int sfd = signalfd(-1, &mask, SFD_CLOEXEC | SFD_NONBLOCK);
  if (sfd < 0) {
    std::perror("orbit-drive-emu: signalfd");
    return 1;
  }

  std::array<int, sim::kEmulatorPortCount> fds{{-1, -1}};
  std::vector<int> opened;
  try {
    for (int p = 0; p < sim::kEmulatorPortCount; ++p) {
      if (!o.ports[p].interface.empty()) {
        hal::CanSocketOptions so;
        so.interface = o.ports[p].interface;
        for (int id = hal::youbot::kMinModuleId; id <= hal::youbot::kMaxModuleId; ++id) {
          if (o.config.module_port[id] == p) {
            so.receive_ids.push_back(hal::youbot::request_id(static_cast<std::uint8_t>(id)));
          }
        }
        so.receive_error_frames = false;
        fds[p] = hal::open_can_socket(so);
        opened.push_back(fds[p]);
      } else {
        fds[p] = o.ports[p].fd;
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", kProgram, e.what());
    return 1;
  }

  const std::int64_t start = sim::monotonic_now_ns();
  sim::TmclEmulator* emu_ptr = nullptr;
  try {
    static sim::TmclEmulator emu(o.config, start);  // ~50 kB: not on the stack
    emu_ptr = &emu;
    for (const sim::EmulatorFault& f : o.faults) {
      emu.add_fault(f);
    }
  } catch (const std::exception& e) {
    return usage_error(e.what());
  }
  sim::TmclEmulator& emu = *emu_ptr;
  sim::EmulatorServer server(emu, fds);
  std::unique_ptr<emu::EmulatedSensors> sensors;
  if (o.sensors.any()) {
    try {
      sensors = std::make_unique<emu::EmulatedSensors>(emu, o.sensors, default_config(), start);
    } catch (const std::exception& e) {
      return usage_error(e.what());
    }
    std::string error;
    if (!sensors->start(&error)) {
      std::fprintf(stderr, "%s: %s\n", kProgram, error.c_str());
      return 1;
    }
    if (!sensors->add_to(server)) {
      std::fprintf(stderr, "%s: too many loop participants\n", kProgram);
      return 1;
    }
    std::printf("%s: sensors: %s\n", kProgram, sensors->describe().c_str());
  }
  const std::int64_t end =
      o.duration_s > 0.0 ? start + std::llround(o.duration_s * 1e9) : sim::TmclEmulator::kNever;

  std::printf("%s: ready\n", kProgram);
  std::fflush(stdout);
  const int rc = server.run(sfd, end);
  if (rc != 0) {
    std::fprintf(stderr, "%s: %s\n", kProgram, server.error());
  }
  if (o.stats) {
    print_stats(emu, server);
    if (sensors) {
      sensors->print_stats(stdout);
    }
  }
  for (const int fd : opened) {
    close(fd);
  }
  close(sfd);
  return rc;
}
