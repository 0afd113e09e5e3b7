// Mailbox: the latest-value channel from the non-RT operator-input thread (one writer) to the RT
// control thread (one reader) (DESIGN §1). The RT thread wants the newest complete command each
// cycle, never a queue of old ones, and must never block or see a half-written command.
//
// Why a triple buffer and not a seqlock. Both sides are wait-free here: publish() and read() each
// do a bounded amount of work (one copy of T and at most one atomic exchange) whatever the other
// thread does. A seqlock reader retries while the writer is mid-copy, so its worst case depends on
// the writer's scheduling; with a retry bound it can also fail to return the newest value. A
// seqlock's payload copy is moreover a data race in the C++ memory model unless every word is
// copied through atomics, which ThreadSanitizer rightly reports. The price of the triple buffer is
// three copies of T of storage, which for an operator command (a few dozen bytes) is nothing.
//
// How it works. Three slots. The writer owns one ("back"), the reader owns one ("front"), and the
// third is parked in middle_, together with a "fresh" bit saying it holds a value the reader has
// not taken yet. Ownership only changes through atomic exchanges of middle_, so at any instant
// each slot belongs to exactly one of: writer, reader, middle.
//  * publish(): write value and version into back; then back = middle_.exchange(back | fresh).
//  * read(): if middle_ has the fresh bit, front = middle_.exchange(front) (fresh bit cleared);
//    then copy out front, which only the reader touches.
// Memory ordering: both exchanges are acq_rel. Release on the writer's exchange publishes its
// slot writes; acquire on the reader's exchange makes them visible before the reader copies the
// slot. Release on the reader's exchange orders its earlier reads of the slot it hands back before
// the writer's acquire of that slot, so the writer never overwrites a slot still being read.
// The reader's first check of the fresh bit is relaxed: it only decides whether to exchange, and
// a stale "not fresh" just returns the previous value, which was the newest an instant earlier.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "orbit/fw/spsc_ring.hpp"  // kCacheLineBytes

namespace orbit::fw {

template <typename T>
class Mailbox {
  // T owns nothing (no heap, no handles): copying it on the RT path is a plain member-wise copy
  // that cannot allocate. Trivial destructibility is the check, since Eigen's fixed-size types
  // are trivially destructible but not trivially copyable (their copy operators are
  // user-provided, and do no more than copy the coefficients).
  static_assert(std::is_trivially_destructible_v<T> && std::is_copy_assignable_v<T>,
                "Mailbox copies values on the RT path: T must own nothing (trivially "
                "destructible) and be copy-assignable");
  static_assert(std::is_default_constructible_v<T>, "Mailbox stores T in fixed slots");

 public:
  Mailbox() noexcept = default;
  Mailbox(const Mailbox&) = delete;
  Mailbox& operator=(const Mailbox&) = delete;

  // Writer thread only. Makes value the newest; the previous unread value, if any, is discarded.
  // Wait-free: one copy of T and one atomic exchange.
  void publish(const T& value) noexcept {
    Slot& slot = slots_[back_];
    slot.value = value;
    slot.version = ++published_;
    const std::uint32_t old = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    back_ = old & kIndexMask;
  }

  // Reader thread only. Copies the newest complete value into out and returns true; returns false
  // (out untouched) if nothing was ever published. Calling it again without a new publish()
  // returns the same value with the same version(). Wait-free: at most one atomic exchange and
  // one copy of T.
  bool read(T& out) noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) != 0) {
      const std::uint32_t old = middle_.exchange(front_, std::memory_order_acq_rel);
      front_ = old & kIndexMask;
    }
    const Slot& slot = slots_[front_];
    if (slot.version == 0) {
      return false;
    }
    out = slot.value;
    version_ = slot.version;
    return true;
  }

  // Reader thread only. Version of the value the last successful read() returned: 0 before the
  // first one, then the number of publish() calls up to and including that value (1, 2, ...).
  // Unchanged between two reads means "same value": the RT thread uses it to detect a stale
  // command.
  std::uint64_t version() const noexcept { return version_; }

 private:
  static constexpr std::uint32_t kFresh = 0x4;      // middle_ holds an unread value
  static constexpr std::uint32_t kIndexMask = 0x3;  // slot index 0..2

  struct alignas(
      kCacheLineBytes) Slot {  // own cache lines: writer and reader touch different slots
    T value{};
    std::uint64_t version = 0;  // 0 = never written
  };

  Slot slots_[3];

  // Writer's cache line.
  alignas(kCacheLineBytes) std::uint32_t back_ = 0;
  std::uint64_t published_ = 0;

  // The shared exchange point, on its own line.
  alignas(kCacheLineBytes) std::atomic<std::uint32_t> middle_{1};

  // Reader's cache line.
  alignas(kCacheLineBytes) std::uint32_t front_ = 2;
  std::uint64_t version_ = 0;
};

}  // namespace orbit::fw
