// ScipPtyServer: a ScipEmulator on a pseudo-terminal, so the real driver (hal::scip::ScipDevice)
// talks to it through a tty exactly as to /dev/ttyACM0. openpty, raw mode on both ends, and a
// symlink at a fixed path pointing to the slave (tests and orbitd open that path).
//
// The server keeps its own slave fd open: without it, the master would see a hangup every time
// the driver closes and reopens the device. Unplug closes both (the driver's read then fails with
// EIO and its poll reports POLLHUP, as with a pulled USB-ACM cable) and removes the symlink
// (a vanished /dev/ttyACM0); with recreate, a new pty and symlink appear after the given time and
// the emulator is power-cycled (laser off, no stream).
//
// Embeddable in another poll loop: poll fd() for POLLIN (and POLLOUT when wants_write()), call
// on_readable(now) when it is readable or writable, on_time(now) at next_event_ns(). run() is that
// loop on its own, on CLOCK_MONOTONIC (the emulator's clock: construct it with a CLOCK_MONOTONIC
// start time).
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "orbit/sim/scip_emulator.hpp"

namespace orbit::sim {

struct ScipPtyCounters {
  std::uint64_t bytes_in = 0;
  std::uint64_t bytes_out = 0;
  std::uint64_t write_blocked = 0;  // the tty queue was full (nobody reading)
  std::uint64_t unplugs = 0;
  std::uint64_t replugs = 0;
};

class ScipPtyServer {
 public:
  static constexpr std::int64_t kNever = ScipEmulator::kNever;

  // link_path: where the symlink to the slave goes ("" for none). Nothing is opened yet.
  ScipPtyServer(ScipEmulator& emulator, std::string link_path);
  ~ScipPtyServer();
  ScipPtyServer(const ScipPtyServer&) = delete;
  ScipPtyServer& operator=(const ScipPtyServer&) = delete;

  // Creates the pty and the symlink. False with *error set on failure.
  bool start(std::string* error);

  int fd() const noexcept { return master_; }  // -1 while unplugged
  const std::string& slave_path() const noexcept { return slave_path_; }
  const std::string& link_path() const noexcept { return link_path_; }
  bool wants_write() const noexcept { return !emu_.pending().empty(); }

  void on_readable(std::int64_t now_ns);
  std::int64_t next_event_ns() const noexcept;
  void on_time(std::int64_t now_ns);

  // Thread-safe requests, acted on at the next wake-up (run() wakes at least every 10 ms):
  // unplug now; recreate_after_ns >= 0: plug back in after that long (< 0: stay unplugged).
  void request_unplug(std::int64_t recreate_after_ns) noexcept;

  // Serves until stop_fd (-1: none) is readable or CLOCK_MONOTONIC reaches end_ns. 0, or 1 when
  // ppoll fails.
  int run(int stop_fd, std::int64_t end_ns);

  const ScipPtyCounters& counters() const noexcept { return counters_; }

 private:
  bool open_pty(std::string* error);
  void close_pty();
  void flush(std::int64_t now_ns);

  ScipEmulator& emu_;
  std::string link_path_;
  std::string slave_path_;
  int master_ = -1;
  int slave_ = -1;
  std::int64_t replug_at_ns_ = kNever;
  ScipPtyCounters counters_{};
  std::atomic<bool> unplug_requested_{false};
  std::atomic<std::int64_t> unplug_recreate_ns_{-1};
};

}  // namespace orbit::sim
