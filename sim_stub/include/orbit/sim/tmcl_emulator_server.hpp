// The I/O around a TmclEmulator: one fd per port carrying struct can_frame (a CAN_RAW socket or a
// socketpair end), a poll loop on CLOCK_MONOTONIC. The emulator's clock is the monotonic clock:
// construct it with start_ns = monotonic_now_ns().
//
// Latency: a frame is handled as soon as poll returns and its reply (unless delayed) is written
// before the next read; the loop never sleeps while frames are pending. Delayed replies and timed
// faults wake the loop at their due time: the poll timeout is the time to the emulator's next
// event (ns resolution, ppoll). Every wake-up advances all motors to the present.
//
// Participants (EmulatorParticipant) run in the same loop, on the same thread: emulated sensors
// that read the motors' state, so they never race with the TMCL handling. Each wake-up advances
// the motors to the present before any participant is called.
#pragma once

#include <array>
#include <cstdint>

#include "orbit/sim/tmcl_emulator.hpp"

namespace orbit::sim {

std::int64_t monotonic_now_ns() noexcept;

// Something else served by the emulator's poll loop. All calls come from run()'s thread.
class EmulatorParticipant {
 public:
  static constexpr std::int64_t kNever = INT64_MAX;
  virtual ~EmulatorParticipant() = default;
  // The fd to poll (-1: none at the moment, e.g. an unplugged device); asked every wake-up.
  virtual int fd() const noexcept { return -1; }
  // Poll fd() for POLLOUT too.
  virtual bool wants_write() const noexcept { return false; }
  // fd() is readable (or reported a hangup or an error).
  virtual void on_readable(std::int64_t /*now_ns*/) {}
  // fd() is writable.
  virtual void on_writable(std::int64_t /*now_ns*/) {}
  // When on_time next has something to do (kNever: nothing).
  virtual std::int64_t next_event_ns() const noexcept { return kNever; }
  // Called on every wake-up at or after next_event_ns().
  virtual void on_time(std::int64_t /*now_ns*/) {}
};

struct EmulatorServerCounters {
  std::uint64_t rx_frames = 0;
  std::uint64_t rx_bad_size = 0;  // reads that were not one can_frame
  std::uint64_t tx_frames = 0;
  std::uint64_t tx_dropped = 0;  // the fd's send queue was full (EAGAIN) or failed
  std::uint64_t wakeups = 0;
};

class EmulatorServer {
 public:
  static constexpr int kMaxFramesPerWakeup = 64;  // per port, so one port cannot starve the other
  static constexpr int kMaxParticipants = 8;

  // fds[p]: the fd of port p or -1. The fds are set non-blocking; they stay the caller's.
  EmulatorServer(TmclEmulator& emulator, std::array<int, kEmulatorPortCount> fds) noexcept;

  // Adds p to the loop (it must outlive run()). False when kMaxParticipants are already there.
  bool add_participant(EmulatorParticipant* p) noexcept;

  // Serves until stop_fd (-1: none) becomes readable, the monotonic time reaches end_ns
  // (TmclEmulator::kNever: no end), or every port's peer has hung up. Returns 0, or 1 when poll
  // fails (the message is in error()).
  int run(int stop_fd, std::int64_t end_ns) noexcept;

  const EmulatorServerCounters& counters() const noexcept { return counters_; }
  const char* error() const noexcept { return error_; }

 private:
  void flush(std::int64_t now_ns) noexcept;
  // Reads up to kMaxFramesPerWakeup frames from port p; false when its peer hung up.
  bool read_port(int p) noexcept;

  TmclEmulator& emu_;
  std::array<int, kEmulatorPortCount> fds_;
  std::array<EmulatorParticipant*, kMaxParticipants> participants_{};
  int participant_count_ = 0;
  EmulatorServerCounters counters_{};
  const char* error_ = "";
};

}  // namespace orbit::sim
