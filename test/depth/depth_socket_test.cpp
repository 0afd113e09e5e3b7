// The depth datagram socket: newest-only, stale, rejections counted by reason, the bounded drain,
// stale socket files, refused paths, permissions, credentials, and no allocation in read().
#include "orbit/hal/depth/depth_socket.hpp"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "orbit/test/allocation_counter.hpp"

namespace orbit::hal {
namespace {

class DepthSocket : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/orbit_depth_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    path_ = dir_ + "/depth.sock";
  }
  void TearDown() override {
    ::unlink(path_.c_str());
    ::unlink((dir_ + "/file").c_str());
    ::rmdir(dir_.c_str());
  }
  std::string dir_;
  std::string path_;
};

DepthPacket packet(std::uint32_t sequence, std::uint32_t session = 9) {
  DepthPacket p;
  p.session = session;
  p.sequence = sequence;
  p.stamp_ns = 1'000'000 + static_cast<std::int64_t>(sequence) * 33'333'333;
  p.measurement.confident = true;
  p.measurement.p_e = Eigen::Vector3d(0.5 + 0.001 * (sequence % 1000), 0.01, -0.02);
  p.measurement.median_range = 0.5;
  p.measurement.roi_rays = 100;
  p.measurement.valid_rays = 90;
  p.measurement.inliers = 80;
  p.measurement.inlier_fraction = 0.8;
  return p;
}

TEST_F(DepthSocket, NewestOnlyThenStale) {
  DepthSocketReceiver rx(path_);
  DepthSocketSender tx(path_);
  ObjectPointReading r;
  EXPECT_EQ(rx.read(r), IoResult::stale);  // nothing yet, the first read included
  for (std::uint32_t s = 0; s < 5; ++s) {
    ASSERT_EQ(tx.send(packet(s)), DepthSendResult::sent);
  }
  ASSERT_EQ(rx.read(r), IoResult::ok);
  EXPECT_EQ(r.sequence, 4u);
  EXPECT_EQ(r.stamp_ns, packet(4).stamp_ns);
  EXPECT_EQ(r.measurement.p_e.x(), packet(4).measurement.p_e.x());
  EXPECT_EQ(r.measurement.inliers, 80);
  EXPECT_TRUE(r.measurement.confident);
  EXPECT_EQ(rx.counters().datagrams, 5u);
  EXPECT_EQ(rx.counters().accepted, 5u);
  EXPECT_EQ(rx.counters().superseded, 4u);
  EXPECT_EQ(rx.status().missed_replies, 0u);

  // Nothing new: stale, out unchanged, the miss counted.
  ObjectPointReading again = r;
  EXPECT_EQ(rx.read(again), IoResult::stale);
  EXPECT_EQ(again.sequence, 4u);
  EXPECT_EQ(again.stamp_ns, r.stamp_ns);
  EXPECT_EQ(rx.status().missed_replies, 1u);
  EXPECT_EQ(rx.status().total_missed_replies, 2u);
  EXPECT_TRUE(rx.status().enabled);
  EXPECT_EQ(tx.counters().sent, 5u);
}

TEST_F(DepthSocket, RejectionsCountedByReason) {
  DepthSocketReceiver rx(path_);
  DepthSocketSender tx(path_);
  ObjectPointReading r;
  ASSERT_EQ(tx.send(packet(10)), DepthSendResult::sent);
  ASSERT_EQ(rx.read(r), IoResult::ok);

  const std::uint8_t garbage[] = "this is not a depth packet, not at all, but a line of text ..";
  ASSERT_EQ(tx.send_bytes(garbage, sizeof(garbage)), DepthSendResult::sent);  // 62 bytes: size
  DepthPacketBytes bytes{};
  encode(packet(11), bytes);
  bytes[1] = 'X';
  ASSERT_EQ(tx.send_bytes(bytes.data(), bytes.size()), DepthSendResult::sent);  // magic
  encode(packet(11), bytes);
  bytes[4] = 9;
  ASSERT_EQ(tx.send_bytes(bytes.data(), bytes.size()), DepthSendResult::sent);  // version
  std::uint8_t big[kDepthPacketSize + 40] = {};
  encode(packet(11), bytes);
  std::memcpy(big, bytes.data(), bytes.size());
  ASSERT_EQ(tx.send_bytes(big, sizeof(big)), DepthSendResult::sent);  // oversized: size
  ASSERT_EQ(tx.send_bytes(bytes.data(), 40), DepthSendResult::sent);  // truncated: size
  ASSERT_EQ(tx.send(packet(9)), DepthSendResult::sent);               // older: old_sequence
  ASSERT_EQ(tx.send(packet(10)), DepthSendResult::sent);              // duplicate
  DepthPacket bad = packet(12);
  bad.measurement.inlier_fraction = 2.0;
  ASSERT_EQ(tx.send(bad), DepthSendResult::sent);  // absurd

  ObjectPointReading out = r;
  EXPECT_EQ(rx.read(out), IoResult::stale);
  EXPECT_EQ(out.sequence, 10u);
  const DepthReceiverCounters& c = rx.counters();
  EXPECT_EQ(c.decode_rejects[static_cast<int>(DepthDecodeError::size)], 3u);
  EXPECT_EQ(c.decode_rejects[static_cast<int>(DepthDecodeError::magic)], 1u);
  EXPECT_EQ(c.decode_rejects[static_cast<int>(DepthDecodeError::version)], 1u);
  EXPECT_EQ(c.decode_rejects[static_cast<int>(DepthDecodeError::absurd)], 1u);
  EXPECT_EQ(c.old_sequence, 2u);
  EXPECT_EQ(c.rejected(), 8u);
  EXPECT_EQ(c.accepted, 1u);

  // A valid newer one after all that still comes through.
  ASSERT_EQ(tx.send(packet(11)), DepthSendResult::sent);
  EXPECT_EQ(rx.read(out), IoResult::ok);
  EXPECT_EQ(out.sequence, 11u);
}

TEST_F(DepthSocket, SequenceWrapsAndSessionRestarts) {
  DepthSocketReceiver rx(path_);
  DepthSocketSender tx(path_);
  ObjectPointReading r;
  ASSERT_EQ(tx.send(packet(0xFFFFFFFEu)), DepthSendResult::sent);
  ASSERT_EQ(tx.send(packet(0xFFFFFFFFu)), DepthSendResult::sent);
  ASSERT_EQ(tx.send(packet(0u)), DepthSendResult::sent);  // after 0xFFFFFFFF
  ASSERT_EQ(tx.send(packet(1u)), DepthSendResult::sent);
  ASSERT_EQ(rx.read(r), IoResult::ok);
  EXPECT_EQ(r.sequence, 1u);
  EXPECT_EQ(rx.counters().old_sequence, 0u);
  ASSERT_EQ(tx.send(packet(0xFFFFFFF0u)), DepthSendResult::sent);  // before 1 across the wrap
  EXPECT_EQ(rx.read(r), IoResult::stale);
  EXPECT_EQ(rx.counters().old_sequence, 1u);

  // depthd restarted: a new session counts from 0 again and is accepted at once.
  ASSERT_EQ(tx.send(packet(0u, 77)), DepthSendResult::sent);
  ASSERT_EQ(rx.read(r), IoResult::ok);
  EXPECT_EQ(r.sequence, 0u);
  EXPECT_EQ(rx.last_packet().session, 77u);
  EXPECT_EQ(rx.counters().session_changes, 1u);
}

// Fills the socket's queue (the kernel refuses beyond its limit: queue_full, never blocking),
// then drains it: every read() takes at most max_drain datagrams and keeps the newest.
void fill_and_drain(const std::string& path, int max_drain) {
  DepthReceiverOptions opt;
  opt.max_drain = max_drain;
  DepthSocketReceiver rx(path, opt);
  DepthSocketSender tx(path);
  std::uint32_t sent = 0;
  for (std::uint32_t s = 0; s < 5000; ++s) {
    const DepthSendResult res = tx.send(packet(s));
    if (res == DepthSendResult::queue_full) {
      break;
    }
    ASSERT_EQ(res, DepthSendResult::sent);
    ++sent;
  }
  ASSERT_EQ(tx.counters().queue_full, 1u) << "the queue never filled";
  ASSERT_GT(sent, 4u);
  ObjectPointReading r;
  int reads = 0;
  std::uint64_t before = 0;
  while (rx.read(r) == IoResult::ok) {
    ++reads;
    const std::uint64_t taken = rx.counters().datagrams - before;
    before = rx.counters().datagrams;
    EXPECT_LE(taken, static_cast<std::uint64_t>(max_drain));
    EXPECT_EQ(r.sequence, std::min<std::uint32_t>(sent, before) - 1);
    ASSERT_LT(reads, 10000);
  }
  EXPECT_EQ(rx.counters().datagrams, sent);
  EXPECT_EQ(r.sequence, sent - 1);
  EXPECT_EQ(reads, static_cast<int>((sent + max_drain - 1) / max_drain));
  EXPECT_EQ(rx.counters().old_sequence, 0u);
  // The queue has room again.
  EXPECT_EQ(tx.send(packet(sent)), DepthSendResult::sent);
}

TEST_F(DepthSocket, QueuedBacklogDrainedOverSeveralReadsWithoutBlocking) {
  fill_and_drain(path_, 4);
}

TEST_F(DepthSocket, QueuedBacklogWithTheDefaultBound) {
  fill_and_drain(path_, kDepthMaxDrainPerRead);
}

TEST_F(DepthSocket, StaleSocketFileReplaced) {
  // A socket file left behind by a killed orbitd: bound, then closed without unlink.
  {
    const int fd = ::socket(AF_UNIX, SOCK_DGRAM, 0);
    ASSERT_GE(fd, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strncpy(a.sun_path, path_.c_str(), sizeof(a.sun_path) - 1);
    ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof(a)), 0);
    ::close(fd);
  }
  DepthSocketSender tx(path_);
  // Nobody bound there: refused, counted, not fatal.
  EXPECT_EQ(tx.send(packet(1)), DepthSendResult::no_receiver);
  DepthSocketReceiver rx(path_);
  ASSERT_EQ(tx.send(packet(2)), DepthSendResult::sent);
  ObjectPointReading r;
  ASSERT_EQ(rx.read(r), IoResult::ok);
  EXPECT_EQ(r.sequence, 2u);
  EXPECT_EQ(tx.counters().no_receiver, 1u);
}

TEST_F(DepthSocket, LiveSocketNotTakenOver) {
  DepthSocketReceiver first(path_);
  EXPECT_THROW(DepthSocketReceiver second(path_), DepthSocketError);
  // The first one still works.
  DepthSocketSender tx(path_);
  ASSERT_EQ(tx.send(packet(1)), DepthSendResult::sent);
  ObjectPointReading r;
  EXPECT_EQ(first.read(r), IoResult::ok);
}

TEST_F(DepthSocket, SocketModeAndRemovalOnDestruction) {
  {
    DepthSocketReceiver rx(path_);
    struct stat st {};
    ASSERT_EQ(::lstat(path_.c_str(), &st), 0);
    EXPECT_TRUE(S_ISSOCK(st.st_mode));
    EXPECT_EQ(st.st_mode & 07777, 0660u);
  }
  struct stat st {};
  EXPECT_NE(::lstat(path_.c_str(), &st), 0);  // removed
  DepthSocketSender tx(path_);
  EXPECT_EQ(tx.send(packet(1)), DepthSendResult::no_receiver);  // ENOENT
}

TEST_F(DepthSocket, NonSocketPathRefused) {
  const std::string file = dir_ + "/file";
  {
    std::ofstream f(file);
    f << "keep me\n";
  }
  EXPECT_THROW(DepthSocketReceiver rx(file), DepthSocketError);
  std::ifstream f(file);
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line, "keep me");                                    // never deleted
  EXPECT_THROW(DepthSocketReceiver rx(dir_), DepthSocketError);  // a directory
  EXPECT_THROW(DepthSocketReceiver rx(""), DepthSocketError);
  EXPECT_THROW(DepthSocketReceiver rx("/tmp/" + std::string(200, 'x')), DepthSocketError);
  EXPECT_THROW(DepthSocketSender tx("/tmp/" + std::string(200, 'x')), DepthSocketError);
  EXPECT_THROW(DepthSocketReceiver rx(dir_ + "/no/such/dir/depth.sock"), DepthSocketError);
}

TEST_F(DepthSocket, OnlyTheConfiguredUserIsAccepted) {
  DepthReceiverOptions opt;
  opt.sender_uid = ::geteuid() + 1;  // somebody else
  DepthSocketReceiver rx(path_, opt);
  DepthSocketSender tx(path_);
  ASSERT_EQ(tx.send(packet(1)), DepthSendResult::sent);
  ObjectPointReading r;
  EXPECT_EQ(rx.read(r), IoResult::stale);
  EXPECT_EQ(rx.counters().foreign_uid, 1u);
  EXPECT_EQ(rx.counters().accepted, 0u);
}

TEST_F(DepthSocket, AnyUserWhenConfigured) {
  DepthReceiverOptions opt;
  opt.sender_uid = ::geteuid() + 1;
  opt.accept_any_uid = true;
  DepthSocketReceiver rx(path_, opt);
  DepthSocketSender tx(path_);
  ASSERT_EQ(tx.send(packet(1)), DepthSendResult::sent);
  ObjectPointReading r;
  EXPECT_EQ(rx.read(r), IoResult::ok);
}

int open_fds() {
  int n = 0;
  for (int fd = 0; fd < 1024; ++fd) {
    n += ::fcntl(fd, F_GETFD) != -1 ? 1 : 0;
  }
  return n;
}

TEST_F(DepthSocket, PassedDescriptorsAreClosedNotLeaked) {
  DepthSocketReceiver rx(path_);
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::strncpy(a.sun_path, path_.c_str(), sizeof(a.sun_path) - 1);
  DepthPacketBytes bytes{};
  encode(packet(3), bytes);
  iovec iov{bytes.data(), bytes.size()};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(int))] = {};
  msghdr msg{};
  msg.msg_name = &a;
  msg.msg_namelen = sizeof(a);
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof(control);
  cmsghdr* c = CMSG_FIRSTHDR(&msg);
  c->cmsg_level = SOL_SOCKET;
  c->cmsg_type = SCM_RIGHTS;
  c->cmsg_len = CMSG_LEN(sizeof(int));
  std::memcpy(CMSG_DATA(c), &pipe_fds[0], sizeof(int));
  ASSERT_EQ(::sendmsg(fd, &msg, 0), static_cast<ssize_t>(bytes.size()));
  const int before = open_fds();
  ObjectPointReading r;
  EXPECT_EQ(rx.read(r), IoResult::ok);
  EXPECT_EQ(r.sequence, 3u);
  EXPECT_EQ(open_fds(), before);
  ::close(fd);
  ::close(pipe_fds[0]);
  ::close(pipe_fds[1]);
}

TEST_F(DepthSocket, DeviceNotOkIsAFault) {
  DepthSocketReceiver rx(path_);
  DepthSocketSender tx(path_);
  DepthPacket p = packet(1);
  p.device_ok = false;
  p.frames_dropped = 12;
  ASSERT_EQ(tx.send(p), DepthSendResult::sent);
  ObjectPointReading r;
  ASSERT_EQ(rx.read(r), IoResult::ok);
  EXPECT_EQ(rx.status().faults, kFaultCommTimeout);
  EXPECT_EQ(rx.last_packet().frames_dropped, 12u);
  ASSERT_EQ(tx.send(packet(2)), DepthSendResult::sent);
  ASSERT_EQ(rx.read(r), IoResult::ok);
  EXPECT_EQ(rx.status().faults, kFaultNone);
}

TEST_F(DepthSocket, NoAllocationInReadOrSend) {
  DepthSocketReceiver rx(path_);
  DepthSocketSender tx(path_);
  ObjectPointReading r;
  std::uint8_t junk[10] = {};
  long allocations = 0;
  {
    test::AllocationCounter counter;
    for (std::uint32_t s = 0; s < 200; ++s) {
      (void)tx.send(packet(s));
      (void)tx.send(packet(s / 2));  // old ones too: the reject path
      (void)tx.send_bytes(junk, sizeof(junk));
      (void)rx.read(r);
      (void)rx.read(r);  // stale
    }
    allocations = counter.allocations();
  }
  EXPECT_EQ(allocations, 0) << test::allocation_counting_mechanism();
  EXPECT_EQ(r.sequence, 199u);
  EXPECT_GT(rx.counters().old_sequence, 0u);
  EXPECT_NE(std::string(test::allocation_counting_mechanism()), "none");
}

}  // namespace
}  // namespace orbit::hal
