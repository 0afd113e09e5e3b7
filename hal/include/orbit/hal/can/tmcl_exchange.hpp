// One CAN bus's TMCL request/reply traffic, pipelined per module: each module has at most one
// request outstanding (TMCL answers in order, one reply per request), its next queued request goes
// out as soon as its reply is in, and different modules' requests overlap on the bus.
//
// A cycle submits requests, then pumps until they are all answered or a deadline passes. Requests
// still unanswered at the deadline end as no_reply; their module is then "resynchronising": replies
// still queued from it at the start of the next batch are discarded as stale (counted), because
// TMCL replies carry no sequence number and a late reply would otherwise answer the wrong request.
// A reply later than that (one whole period) is indistinguishable from a fresh one if its command
// byte matches: the residual risk, bounded by the drive's own watchdog (GP 90).
//
// Every received frame is checked: its id must be a module's send id, it must decode (7-byte
// standard data frame, known status), its address byte must be that module's, the module must
// have a request outstanding and the command byte must echo it. Anything else is counted and
// dropped. Real-time path: fixed arrays, noexcept, bounded loops.
#pragma once

#include <array>
#include <cstdint>

#include "orbit/hal/can/can_transport.hpp"
#include "orbit/hal/can/tmcl.hpp"

namespace orbit::hal::tmcl {

// A module's CAN ids (receive id = where requests go, send id = where its replies come from).
struct ModuleIds {
  canid_t receive_id = 0;
  canid_t send_id = 0;
  std::uint8_t address = 0;  // byte 0 of its replies
};

enum class SlotResult : std::uint8_t {
  empty,         // slot unused
  queued,        // not sent yet
  sent,          // waiting for the reply
  ok,            // reply with a success status
  error_status,  // reply with a TMCL error status (reply.status says which)
  no_reply,      // no reply by the deadline
  send_failed,   // the transport refused the frame (queue full until the deadline, fd error)
};

struct ExchangeCounters {
  std::uint64_t requests_sent = 0;
  std::uint64_t replies_ok = 0;
  std::uint64_t error_status = 0;
  std::uint64_t no_reply = 0;
  std::uint64_t send_failed = 0;
  // Rejected frames, by reason.
  std::uint64_t not_data_frame = 0;
  std::uint64_t extended_id = 0;
  std::uint64_t wrong_length = 0;
  std::uint64_t unknown_status = 0;
  std::uint64_t unknown_id = 0;        // not a module's send id
  std::uint64_t address_mismatch = 0;  // byte 0 is not the module's address
  std::uint64_t unsolicited = 0;       // the module had nothing outstanding
  std::uint64_t command_mismatch = 0;  // command byte does not echo the outstanding request
  std::uint64_t stale = 0;             // discarded at a batch start from a resynchronising module

  std::uint64_t rejected() const noexcept {
    return not_data_frame + extended_id + wrong_length + unknown_status + unknown_id +
           address_mismatch + unsolicited + command_mismatch;
  }
};

class Exchange {
 public:
  static constexpr int kMaxModules = 12;  // nine drives and the gripper on one bus, and spare
  static constexpr int kMaxSlots = 32;

  struct Slot {
    int module = -1;
    int owner = 0;
    Request request{};
    SlotResult result = SlotResult::empty;
    Reply reply{};
    std::uint64_t order = 0;  // submit order: a module's requests go out oldest first
  };

  // modules: the bus's modules (at most kMaxModules; extras are ignored - checked at init by the
  // driver). The transport must outlive the exchange.
  Exchange(CanTransport& transport, const ModuleIds* modules, int module_count) noexcept;

  int module_count() const noexcept { return module_count_; }
  const ModuleIds& module(int m) const noexcept { return modules_[static_cast<std::size_t>(m)]; }

  // Reads the frames already queued, without waiting, and matches them: replies to requests still
  // outstanding (e.g. the previous cycle's setpoint acks) are accepted, frames from a module being
  // resynchronised are stale. Ends every module's resynchronisation.
  void collect() noexcept;
  // Forgets `owner`'s finished slots (their indices become free); queued and sent ones stay. Two
  // devices sharing a bus each clear only their own, so neither loses the other's results.
  void clear_finished(int owner) noexcept;
  // Queues a request for `owner`; returns its slot index, or -1 when the slots are full or module
  // is invalid.
  int submit(int module, const Request& request, int owner = 0) noexcept;
  // Sends what can go out now (each idle module's next request) without waiting.
  void send_ready() noexcept;
  // Sends and receives until every slot is finished or the transport clock reaches deadline_ns
  // (CLOCK_MONOTONIC); then marks what is left no_reply (sent) or send_failed (queued).
  void pump_until(std::int64_t deadline_ns) noexcept;
  // True when no slot is queued or sent.
  bool idle() const noexcept;

  const Slot& slot(int index) const noexcept { return slots_[static_cast<std::size_t>(index)]; }
  const ExchangeCounters& counters() const noexcept { return counters_; }
  CanTransport& transport() noexcept { return transport_; }
  const CanTransport& transport() const noexcept { return transport_; }

  // Handles one received frame (public for the fuzz target and tests).
  void accept(const can_frame& frame) noexcept;

 private:
  int find_module(canid_t send_id) const noexcept;
  int next_queued(int module) const noexcept;
  void expire() noexcept;

  CanTransport& transport_;
  std::array<ModuleIds, kMaxModules> modules_{};
  int module_count_ = 0;
  std::array<Slot, kMaxSlots> slots_{};
  std::uint64_t submitted_ = 0;
  std::array<int, kMaxModules> outstanding_{};  // slot index per module, -1 = none
  std::array<bool, kMaxModules> resync_{};
  ExchangeCounters counters_{};
};

// CLOCK_MONOTONIC now, ns (the exchange's deadlines are on it, whatever clock the loop uses).
std::int64_t monotonic_now_ns() noexcept;

}  // namespace orbit::hal::tmcl
