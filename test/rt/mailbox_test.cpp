// Mailbox: single-thread semantics and a writer/reader stress test (DESIGN §1).
#include "orbit/fw/mailbox.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <thread>

#include "stress_config.hpp"

namespace {

using orbit::fw::Mailbox;
using orbit::test::kStressMessages;
using orbit::test::spin_pause;

// A command of 16 words (two cache lines), every word derived from one counter, so a value
// stitched together from two publishes is detectable.
struct Command {
  std::array<std::uint64_t, 16> words;
};

constexpr std::uint64_t word_of(std::uint64_t counter, std::size_t k) noexcept {
  return k == 0 ? counter : (counter * 0x9E3779B97F4A7C15ULL) ^ (0xA5A5A5A5ULL * k);
}

Command make_command(std::uint64_t counter) noexcept {
  Command c{};
  for (std::size_t k = 0; k < c.words.size(); ++k) {
    c.words[k] = word_of(counter, k);
  }
  return c;
}

bool is_intact(const Command& c) noexcept {
  for (std::size_t k = 0; k < c.words.size(); ++k) {
    if (c.words[k] != word_of(c.words[0], k)) {
      return false;
    }
  }
  return true;
}

// ---- single-thread semantics ----------------------------------------------------------------

TEST(Mailbox, ReadBeforeAnyPublishReturnsFalse) {
  Mailbox<Command> box;
  Command out = make_command(77);
  EXPECT_FALSE(box.read(out));
  EXPECT_EQ(out.words[0], 77U) << "a failed read leaves its argument untouched";
  EXPECT_EQ(box.version(), 0U);
}

TEST(Mailbox, ReadReturnsTheNewestOfSeveralPublishes) {
  Mailbox<Command> box;
  box.publish(make_command(10));
  box.publish(make_command(11));
  box.publish(make_command(12));
  Command out{};
  ASSERT_TRUE(box.read(out));
  EXPECT_EQ(out.words[0], 12U);
  EXPECT_TRUE(is_intact(out));
  EXPECT_EQ(box.version(), 3U) << "version counts publishes";
}

TEST(Mailbox, RereadWithoutPublishGivesSameValueAndVersion) {
  Mailbox<int> box;
  box.publish(5);
  int out = 0;
  ASSERT_TRUE(box.read(out));
  EXPECT_EQ(out, 5);
  const std::uint64_t v = box.version();
  for (int i = 0; i < 3; ++i) {
    out = 0;
    ASSERT_TRUE(box.read(out));
    EXPECT_EQ(out, 5);
    EXPECT_EQ(box.version(), v) << "an unchanged version means an unchanged value";
  }
}

TEST(Mailbox, AlternatingPublishAndReadSeesEveryValue) {
  // Walks the three slots through every rotation many times.
  Mailbox<int> box;
  for (int i = 1; i <= 1000; ++i) {
    box.publish(i);
    if (i % 3 == 0) {
      box.publish(-i);  // overwritten before it is read
      box.publish(i);
    }
    int out = 0;
    ASSERT_TRUE(box.read(out));
    EXPECT_EQ(out, i);
    ASSERT_TRUE(box.read(out));
    EXPECT_EQ(out, i);
  }
}

TEST(Mailbox, VersionAdvancesOnlyOnPublish) {
  Mailbox<int> box;
  int out = 0;
  std::uint64_t expected = 0;
  for (int i = 0; i < 50; ++i) {
    const int publishes = i % 4;  // 0..3 publishes between reads
    for (int p = 0; p < publishes; ++p) {
      box.publish(i * 10 + p);
      ++expected;
    }
    const bool got = box.read(out);
    EXPECT_EQ(got, expected > 0);
    EXPECT_EQ(box.version(), expected);
  }
}

// ---- concurrent stress ----------------------------------------------------------------------

TEST(MailboxStress, ReaderNeverSeesATornOrOlderValue) {
  auto box = std::make_unique<Mailbox<Command>>();
  const std::uint64_t versions = kStressMessages;

  std::uint64_t reads = 0;
  std::uint64_t distinct = 0;
  std::uint64_t torn = 0;
  std::uint64_t backwards = 0;
  std::uint64_t version_mismatch = 0;
  std::uint64_t last = 0;
  std::atomic<bool> writer_done{false};
  std::thread reader([&] {
    Command c{};
    // Polls without yielding, as the RT thread reads once per cycle regardless: the writer never
    // waits for the reader, so it progresses even if both share a core, and the reads overlap as
    // many publishes as possible. Once the writer is done (every publish happened before), one
    // more read must return the last version; if it does not, stop instead of hanging.
    bool final_read = false;
    while (last < versions && !final_read) {
      final_read = writer_done.load(std::memory_order_acquire);
      if (!box->read(c)) {
        continue;
      }
      ++reads;
      const std::uint64_t v = box->version();
      if (!is_intact(c)) {
        ++torn;
      }
      if (c.words[0] != v) {
        ++version_mismatch;  // the writer stamps publish number n on the value it made from n
      }
      if (v < last) {
        ++backwards;
      } else if (v > last) {
        ++distinct;
        last = v;
      }
    }
  });

  const auto start = std::chrono::steady_clock::now();
  for (std::uint64_t n = 1; n <= versions; ++n) {
    box->publish(make_command(n));
  }
  writer_done.store(true, std::memory_order_release);
  reader.join();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "[   rt     ] mailbox, 128 B: %llu publishes in %.3f s (%.3g publish/s); reader: %llu reads, "
      "%llu distinct versions\n",
      static_cast<unsigned long long>(versions), seconds, static_cast<double>(versions) / seconds,
      static_cast<unsigned long long>(reads), static_cast<unsigned long long>(distinct));

  EXPECT_EQ(torn, 0U) << "a value was read while being written";
  EXPECT_EQ(version_mismatch, 0U) << "version() belongs to the value read";
  EXPECT_EQ(backwards, 0U) << "versions never go backwards";
  EXPECT_EQ(last, versions) << "the reader finally sees the last publish";
  EXPECT_GE(reads, distinct);
}

TEST(MailboxStress, ReaderThatKeepsUpSeesEveryVersion) {
  // Handshake: the writer publishes n only after the reader has seen n - 1, so a lost "fresh"
  // flag or a value parked in the wrong slot shows as a missed version (or a hang -> timeout).
  auto box = std::make_unique<Mailbox<Command>>();
  const std::uint64_t versions = kStressMessages / 100;
  std::atomic<std::uint64_t> seen{0};
  std::uint64_t skipped = 0;
  std::uint64_t torn = 0;
  std::thread reader([&] {
    Command c{};
    std::uint64_t last = 0;
    while (last < versions) {
      if (box->read(c) && box->version() != last) {
        if (box->version() != last + 1) {
          ++skipped;
        }
        if (!is_intact(c) || c.words[0] != box->version()) {
          ++torn;
        }
        last = box->version();
        seen.store(last, std::memory_order_release);
      } else {
        spin_pause();
      }
    }
  });
  for (std::uint64_t n = 1; n <= versions; ++n) {
    while (seen.load(std::memory_order_acquire) != n - 1) {
      spin_pause();
    }
    box->publish(make_command(n));
  }
  reader.join();
  EXPECT_EQ(skipped, 0U);
  EXPECT_EQ(torn, 0U);
  EXPECT_EQ(seen.load(), versions);
}

}  // namespace
