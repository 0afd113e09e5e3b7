#include "orbit/hal/can/tmcl_exchange.hpp"

#include <ctime>

namespace orbit::hal::tmcl {

std::int64_t monotonic_now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

Exchange::Exchange(CanTransport& transport, const ModuleIds* modules, int module_count) noexcept
    : transport_(transport) {
  module_count_ = module_count < 0 ? 0 : (module_count > kMaxModules ? kMaxModules : module_count);
  for (int m = 0; m < module_count_; ++m) {
    modules_[static_cast<std::size_t>(m)] = modules[m];
  }
  outstanding_.fill(-1);
}

int Exchange::find_module(canid_t send_id) const noexcept {
  for (int m = 0; m < module_count_; ++m) {
    if (modules_[static_cast<std::size_t>(m)].send_id == send_id) {
      return m;
    }
  }
  return -1;
}

int Exchange::next_queued(int module) const noexcept {
  int oldest = -1;
  for (int i = 0; i < kMaxSlots; ++i) {
    const Slot& s = slots_[static_cast<std::size_t>(i)];
    if (s.module == module && s.result == SlotResult::queued &&
        (oldest < 0 || s.order < slots_[static_cast<std::size_t>(oldest)].order)) {
      oldest = i;
    }
  }
  return oldest;
}

void Exchange::collect() noexcept {
  can_frame frame{};
  for (int i = 0; i < CanTransport::kMaxFramesPerReceive; ++i) {
    if (transport_.receive(frame, 0) != CanIo::ok) {
      break;
    }
    const int m = find_module(frame.can_id & CAN_SFF_MASK);
    if (m >= 0 && resync_[static_cast<std::size_t>(m)] &&
        outstanding_[static_cast<std::size_t>(m)] < 0) {
      ++counters_.stale;
      continue;
    }
    accept(frame);
  }
  resync_.fill(false);
}

void Exchange::clear_finished(int owner) noexcept {
  for (Slot& s : slots_) {
    if (s.result != SlotResult::empty && s.owner == owner && s.result != SlotResult::sent &&
        s.result != SlotResult::queued) {
      s = Slot{};
    }
  }
}

int Exchange::submit(int module, const Request& request, int owner) noexcept {
  if (module < 0 || module >= module_count_) {
    return -1;
  }
  // Any empty slot: the submit order is kept in Slot::order. (Taking only slots after the last
  // used one, as this once did, stranded the holes one owner's clear_finished() leaves below
  // another owner's live slots: on a shared bus every third cycle ran out of slots.)
  int index = -1;
  for (int i = 0; i < kMaxSlots && index < 0; ++i) {
    if (slots_[static_cast<std::size_t>(i)].result == SlotResult::empty) {
      index = i;
    }
  }
  if (index < 0) {
    return -1;
  }
  Slot& s = slots_[static_cast<std::size_t>(index)];
  s.order = ++submitted_;
  s.module = module;
  s.owner = owner;
  s.request = request;
  s.request.can_id = modules_[static_cast<std::size_t>(module)].receive_id;
  s.result = SlotResult::queued;
  s.reply = Reply{};
  return index;
}

void Exchange::send_ready() noexcept {
  for (int m = 0; m < module_count_; ++m) {
    const auto ms = static_cast<std::size_t>(m);
    if (outstanding_[ms] >= 0) {
      continue;
    }
    const int i = next_queued(m);
    if (i < 0) {
      continue;
    }
    Slot& s = slots_[static_cast<std::size_t>(i)];
    const CanIo r = transport_.send(encode_request(s.request));
    if (r == CanIo::ok) {
      s.result = SlotResult::sent;
      outstanding_[ms] = i;
      ++counters_.requests_sent;
    } else if (r == CanIo::error) {
      s.result = SlotResult::send_failed;
      ++counters_.send_failed;
    }
    // queue_full: stays queued; the next pump round tries again.
  }
}

void Exchange::accept(const can_frame& frame) noexcept {
  Reply reply{};
  switch (decode_reply(frame, reply)) {
    case DecodeError::none:
      break;
    case DecodeError::not_data_frame:
      ++counters_.not_data_frame;
      return;
    case DecodeError::extended_id:
      ++counters_.extended_id;
      return;
    case DecodeError::wrong_length:
      ++counters_.wrong_length;
      return;
    case DecodeError::unknown_status:
      ++counters_.unknown_status;
      return;
  }
  const int m = find_module(reply.can_id);
  if (m < 0) {
    ++counters_.unknown_id;
    return;
  }
  const auto ms = static_cast<std::size_t>(m);
  if (reply.module_address != modules_[ms].address) {
    ++counters_.address_mismatch;
    return;
  }
  const int i = outstanding_[ms];
  if (i < 0) {
    ++counters_.unsolicited;
    return;
  }
  Slot& s = slots_[static_cast<std::size_t>(i)];
  if (reply.command != s.request.command) {
    ++counters_.command_mismatch;
    return;
  }
  s.reply = reply;
  if (status_success(reply.status)) {
    s.result = SlotResult::ok;
    ++counters_.replies_ok;
  } else {
    s.result = SlotResult::error_status;
    ++counters_.error_status;
  }
  outstanding_[ms] = -1;
}

bool Exchange::idle() const noexcept {
  for (const Slot& s : slots_) {
    if (s.result == SlotResult::queued || s.result == SlotResult::sent) {
      return false;
    }
  }
  return true;
}

void Exchange::expire() noexcept {
  for (int i = 0; i < kMaxSlots; ++i) {
    Slot& s = slots_[static_cast<std::size_t>(i)];
    if (s.result == SlotResult::sent) {
      s.result = SlotResult::no_reply;
      ++counters_.no_reply;
      outstanding_[static_cast<std::size_t>(s.module)] = -1;
      resync_[static_cast<std::size_t>(s.module)] = true;
    } else if (s.result == SlotResult::queued) {
      s.result = SlotResult::send_failed;
      ++counters_.send_failed;
    }
  }
}

void Exchange::pump_until(std::int64_t deadline_ns) noexcept {
  // Each round sends what it can, then receives one frame or times out at the deadline, so the
  // rounds are bounded by the frames that arrive before it; the cap bounds a flooded bus.
  constexpr int kMaxRounds = 4 * kMaxSlots + CanTransport::kMaxFramesPerReceive;
  can_frame frame{};
  for (int round = 0; round < kMaxRounds; ++round) {
    send_ready();
    if (idle()) {
      return;
    }
    const std::int64_t now = monotonic_now_ns();
    if (now >= deadline_ns) {
      break;
    }
    const CanIo r = transport_.receive(frame, deadline_ns - now);
    if (r == CanIo::error) {
      break;  // the fd failed: the slots expire below
    }
    if (r == CanIo::ok) {
      accept(frame);
    }
    // timeout: the deadline is checked at the top (a receive that read only error frames returns
    // early)
  }
  expire();
}

}  // namespace orbit::hal::tmcl
