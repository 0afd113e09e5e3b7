// The exchange: one request outstanding per module, pipelining across modules, deadlines, stale
// replies after a timeout, and every rejection of a frame that does not answer what was asked.
#include <gtest/gtest.h>

#include <algorithm>

#include "fake_drive_bus.hpp"
#include "orbit/hal/can/tmcl_exchange.hpp"

namespace orbit::hal::tmcl {
namespace {

using test::FakeDriveBus;
using test::FramePipe;

constexpr std::int64_t kMs = 1'000'000;

const ModuleIds kModules[3] = {{5, 261, 5}, {6, 262, 6}, {7, 263, 7}};

Request gap(std::uint8_t type) {
  return {0, 6, type, 0, 0};
}

// Replies with value = 1000 * module + type, so a test can tell which request a reply answers.
FakeDriveBus::Answer echo(const Request& r) {
  return {{FakeDriveBus::ok_reply(r, static_cast<std::int32_t>(1000 * r.can_id + r.type))}};
}

TEST(TmclExchange, AnswersEveryRequestInSubmitOrderPerModule) {
  FramePipe pipe;
  CanTransport transport(pipe.fds[0], false);
  Exchange x(transport, kModules, 3);
  FakeDriveBus bus(pipe.fds[1], echo);
  int slots[6];
  for (int k = 0; k < 6; ++k) {
    slots[k] = x.submit(k % 3, gap(static_cast<std::uint8_t>(k)));
    ASSERT_GE(slots[k], 0);
  }
  x.pump_until(monotonic_now_ns() + 500 * kMs);
  for (int k = 0; k < 6; ++k) {
    const Exchange::Slot& s = x.slot(slots[k]);
    ASSERT_EQ(s.result, SlotResult::ok) << k;
    EXPECT_EQ(s.reply.value, 1000 * (5 + k % 3) + k) << k;
  }
  EXPECT_EQ(x.counters().requests_sent, 6u);
  EXPECT_EQ(x.counters().replies_ok, 6u);
  EXPECT_EQ(x.counters().rejected(), 0u);
  EXPECT_TRUE(x.idle());
}

TEST(TmclExchange, NeverTwoRequestsOutstandingOnAModuleButModulesOverlap) {
  FramePipe pipe;
  CanTransport transport(pipe.fds[0], false);
  Exchange x(transport, kModules, 2);
  // Module 5 answers slowly; module 6 at once.
  FakeDriveBus bus(pipe.fds[1], [](const Request& r) {
    FakeDriveBus::Answer a = echo(r);
    if (r.can_id == 5) {
      a.delay = std::chrono::milliseconds(20);
    }
    return a;
  });
  x.submit(0, gap(1));
  x.submit(0, gap(2));
  x.submit(1, gap(1));
  x.submit(1, gap(2));
  x.pump_until(monotonic_now_ns() + 1000 * kMs);
  ASSERT_TRUE(x.idle());
  const std::vector<std::string> log = bus.log();
  auto at = [&](const std::string& e) {
    return std::find(log.begin(), log.end(), e) - log.begin();
  };
  EXPECT_LT(at("rep 5 1"), at("req 5 2")) << "module 5's second request waited for its reply";
  EXPECT_LT(at("rep 6 1"), at("req 6 2"));
  EXPECT_LT(at("rep 6 2"), at("rep 5 1")) << "module 6 went on while module 5 was busy";
  EXPECT_EQ(x.counters().replies_ok, 4u);
}

TEST(TmclExchange, UnansweredRequestEndsNoReplyAndItsLateReplyIsStale) {
  FramePipe pipe;
  CanTransport transport(pipe.fds[0], false);
  Exchange x(transport, kModules, 2);
  FakeDriveBus bus(pipe.fds[1], [](const Request& r) {
    FakeDriveBus::Answer a = echo(r);
    if (r.can_id == 5 && r.type == 1) {
      a.delay = std::chrono::milliseconds(30);  // later than the deadline below
    }
    return a;
  });
  const int slow = x.submit(0, gap(1));
  const int fast = x.submit(1, gap(1));
  x.pump_until(monotonic_now_ns() + 10 * kMs);
  EXPECT_EQ(x.slot(slow).result, SlotResult::no_reply);
  EXPECT_EQ(x.slot(fast).result, SlotResult::ok);
  EXPECT_EQ(x.counters().no_reply, 1u);
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  // The next batch: the late reply is queued now and must not answer the new request.
  x.collect();
  EXPECT_EQ(x.counters().stale, 1u);
  x.clear_finished(0);
  const int again = x.submit(0, gap(3));
  x.pump_until(monotonic_now_ns() + 500 * kMs);
  ASSERT_EQ(x.slot(again).result, SlotResult::ok);
  EXPECT_EQ(x.slot(again).reply.value, 5003);
}

TEST(TmclExchange, RejectsEveryFrameThatDoesNotAnswerWhatWasAsked) {
  FramePipe pipe;
  CanTransport transport(pipe.fds[0], false);
  Exchange x(transport, kModules, 2);
  FakeDriveBus bus(pipe.fds[1], [](const Request& r) {
    const can_frame good = FakeDriveBus::ok_reply(r, 42);
    can_frame short_frame = good;
    short_frame.len = 6;
    can_frame bad_status = good;
    bad_status.data[1] = 55;
    can_frame unknown_id = good;
    unknown_id.can_id = 300;
    can_frame wrong_address = good;
    wrong_address.data[0] = 9;
    can_frame unsolicited = good;  // module 6 (index 1) was asked nothing
    unsolicited.can_id = 262;
    unsolicited.data[0] = 6;
    can_frame wrong_command = good;
    wrong_command.data[2] = 5;
    can_frame extended = good;
    extended.can_id |= CAN_EFF_FLAG;
    can_frame remote = good;
    remote.can_id |= CAN_RTR_FLAG;
    return FakeDriveBus::Answer{{short_frame, bad_status, unknown_id, wrong_address, unsolicited,
                                 wrong_command, extended, remote, good}};
  });
  const int s = x.submit(0, gap(1));
  x.pump_until(monotonic_now_ns() + 500 * kMs);
  ASSERT_EQ(x.slot(s).result, SlotResult::ok);
  EXPECT_EQ(x.slot(s).reply.value, 42);
  const ExchangeCounters& c = x.counters();
  EXPECT_EQ(c.wrong_length, 1u);
  EXPECT_EQ(c.unknown_status, 1u);
  EXPECT_EQ(c.unknown_id, 1u);
  EXPECT_EQ(c.address_mismatch, 1u);
  EXPECT_EQ(c.unsolicited, 1u);
  EXPECT_EQ(c.command_mismatch, 1u);
  EXPECT_EQ(c.extended_id, 1u);
  EXPECT_EQ(c.not_data_frame, 1u);
  EXPECT_EQ(c.rejected(), 8u);
}

TEST(TmclExchange, ErrorStatusIsAnAnswerWithItsCode) {
  FramePipe pipe;
  CanTransport transport(pipe.fds[0], false);
  Exchange x(transport, kModules, 1);
  FakeDriveBus bus(pipe.fds[1], [](const Request& r) {
    return FakeDriveBus::Answer{{FakeDriveBus::ok_reply(r, 0, 3)}};  // 3: wrong type
  });
  const int s = x.submit(0, gap(200));
  x.pump_until(monotonic_now_ns() + 500 * kMs);
  EXPECT_EQ(x.slot(s).result, SlotResult::error_status);
  EXPECT_EQ(x.slot(s).reply.status, 3);
  EXPECT_EQ(x.counters().error_status, 1u);
}

TEST(TmclExchange, OwnersClearOnlyTheirOwnSlots) {
  FramePipe pipe;
  CanTransport transport(pipe.fds[0], false);
  Exchange x(transport, kModules, 2);
  FakeDriveBus bus(pipe.fds[1], echo);
  const int a = x.submit(0, gap(1), 1);
  const int b = x.submit(1, gap(1), 2);
  x.pump_until(monotonic_now_ns() + 500 * kMs);
  x.clear_finished(1);
  EXPECT_EQ(x.slot(a).result, SlotResult::empty);
  EXPECT_EQ(x.slot(b).result, SlotResult::ok) << "owner 2's result survives owner 1's clear";
}

// Two owners on one bus (the arm's and the base's drive groups on a shared bus), each clearing its
// own finished slots once per cycle while the other's stay live: the holes are reused, so the
// table never runs out, and each module's requests still go out in submit order (the replies
// carry the GAP parameter, i.e. the submit index, back).
TEST(TmclExchange, HolesLeftByOneOwnerAreReusedInSubmitOrder) {
  FramePipe pipe;
  CanTransport transport(pipe.fds[0], false);
  Exchange x(transport, kModules, 2);
  FakeDriveBus bus(pipe.fds[1], echo);
  for (int cycle = 0; cycle < 50; ++cycle) {
    for (int owner = 1; owner <= 2; ++owner) {
      x.clear_finished(owner);
      int slots[10];
      for (int k = 0; k < 10; ++k) {
        slots[k] = x.submit(owner - 1, gap(static_cast<std::uint8_t>(k)), owner);
        ASSERT_GE(slots[k], 0) << "cycle " << cycle << " owner " << owner << " request " << k;
      }
      x.pump_until(monotonic_now_ns() + 500 * kMs);
      for (int k = 0; k < 10; ++k) {
        ASSERT_EQ(x.slot(slots[k]).result, SlotResult::ok);
        ASSERT_EQ(x.slot(slots[k]).reply.value, 1000 * (5 + owner - 1) + k) << "order";
      }
    }
  }
  EXPECT_EQ(x.counters().replies_ok, 1000u);
}

TEST(TmclExchange, SubmitRefusesBadModulesAndAFullTable) {
  FramePipe pipe;
  CanTransport transport(pipe.fds[0], false);
  Exchange x(transport, kModules, 1);
  EXPECT_EQ(x.submit(1, gap(1)), -1);
  EXPECT_EQ(x.submit(-1, gap(1)), -1);
  for (int i = 0; i < Exchange::kMaxSlots; ++i) {
    ASSERT_EQ(x.submit(0, gap(1)), i);
  }
  EXPECT_EQ(x.submit(0, gap(1)), -1);
}

TEST(TmclExchange, ClosedPeerFailsTheBatchWithinTheDeadline) {
  FramePipe pipe;
  CanTransport transport(pipe.fds[0], false);
  Exchange x(transport, kModules, 1);
  ::close(pipe.fds[1]);
  pipe.fds[1] = -1;
  const int s = x.submit(0, gap(1));
  x.pump_until(monotonic_now_ns() + 100 * kMs);
  EXPECT_TRUE(x.slot(s).result == SlotResult::send_failed ||
              x.slot(s).result == SlotResult::no_reply);
  EXPECT_TRUE(x.idle());
}

}  // namespace
}  // namespace orbit::hal::tmcl
