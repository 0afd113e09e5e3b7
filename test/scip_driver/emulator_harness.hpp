// Test helper: a ScipEmulator on a pty served by its own thread, with a symlink at a unique path.
// The test thread only touches the emulator through its atomic fault setters and the server's
// request_unplug() while the thread runs; counters are read after stop().
#pragma once

#include <sys/eventfd.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <ctime>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "orbit/sim/scip_emulator.hpp"
#include "orbit/sim/scip_pty_server.hpp"

namespace orbit::test {

inline std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

inline constexpr std::int64_t kMs = 1'000'000;
inline constexpr std::int64_t kSec = 1'000'000'000;

// The scan every test expects: a function of step and the scan's time (ms since the emulator's
// start, which is also the scan's SCIP time stamp), with no-returns (0), a value below DMIN and
// one above DMAX mixed in.
inline std::uint32_t test_range_mm(std::uint32_t step, std::uint32_t t_ms) {
  if (step % 37 == 0) {
    return 0;
  }
  if (step == 100) {
    return 15;  // below DMIN (20): an error code on the URG-04LX
  }
  if (step == 700) {
    return 6000;  // beyond DMAX (5600)
  }
  return 100 + step * 5 + t_ms % 1000;
}

class EmulatorHarness {
 public:
  explicit EmulatorHarness(sim::ScipEmulatorConfig config = {})
      : start_ns_(mono_ns()),
        source_([this](std::uint32_t step, std::int64_t t_ns) {
          return test_range_mm(step, static_cast<std::uint32_t>((t_ns - start_ns_) / kMs));
        }),
        emu_(config, &source_, start_ns_),
        server_(emu_, unique_link()) {}

  ~EmulatorHarness() { stop(); }

  void start() {
    std::string error;
    ASSERT_TRUE(server_.start(&error)) << error;
    stop_fd_ = eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
    ASSERT_GE(stop_fd_, 0);
    thread_ = std::thread([this] { server_.run(stop_fd_, sim::ScipEmulator::kNever); });
  }

  void stop() {
    if (thread_.joinable()) {
      const std::uint64_t one = 1;
      [[maybe_unused]] const ssize_t w = ::write(stop_fd_, &one, sizeof(one));
      thread_.join();
    }
    if (stop_fd_ >= 0) {
      ::close(stop_fd_);
      stop_fd_ = -1;
    }
  }

  const char* path() const { return server_.link_path().c_str(); }
  sim::ScipEmulator& emu() { return emu_; }
  sim::ScipPtyServer& server() { return server_; }
  std::int64_t start_ns() const { return start_ns_; }

 private:
  static std::string unique_link() {
    static std::atomic<int> n{0};
    return "/tmp/orbit-scip-test-" + std::to_string(::getpid()) + "-" + std::to_string(n++);
  }

  std::int64_t start_ns_;
  sim::FunctionScanSource source_;
  sim::ScipEmulator emu_;
  sim::ScipPtyServer server_;
  int stop_fd_ = -1;
  std::thread thread_;
};

}  // namespace orbit::test
