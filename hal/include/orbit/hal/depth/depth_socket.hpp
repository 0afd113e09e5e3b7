// The wrist depth measurements' transport: orbit-depthd (a separate process, so a hung camera
// driver cannot stall the RT loop) sends one DepthPacket per frame to a Unix datagram socket that
// orbitd binds. Datagrams keep their boundaries and never block the sender.
//
// DepthSocketReceiver: construction (init time) may throw DepthSocketError; read() is real-time
// path: noexcept, no heap, at most kDepthMaxDrainPerRead recvmsg() calls, each non-blocking.
// DepthSocketSender: used by orbit-depthd and by the simulator stand-in; a missing receiver is
// counted, never fatal (orbitd may start later or restart).
#pragma once

#include <sys/types.h>
#include <sys/un.h>

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "orbit/hal/depth/depth_packet.hpp"
#include "orbit/hal/object_point_sensor.hpp"

namespace orbit::hal {

// Bound of one read(): a camera gives 30 frames/s, the cycle reads at 250 Hz, so more than a
// handful queued means a backlog; 64 drains it within a few cycles without an unbounded loop.
inline constexpr int kDepthMaxDrainPerRead = 64;

class DepthSocketError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DepthReceiverOptions {
  // Accept datagrams only from this user (kernel-checked SCM_CREDENTIALS); nullopt: orbitd's own
  // effective uid. accept_any_uid = true disables the check (the socket's mode 0660 still limits
  // who can send).
  std::optional<uid_t> sender_uid;
  bool accept_any_uid = false;
  // Datagrams one read() takes at most, clamped to [1, kDepthMaxDrainPerRead]. (The kernel queues
  // at most net.unix.max_dgram_qlen + 1 datagrams per unconnected sender, 11 by default: beyond
  // that the sender gets EAGAIN and counts queue_full.) Smaller values serve tests of the bound.
  int max_drain = kDepthMaxDrainPerRead;
};

struct DepthReceiverCounters {
  std::uint64_t datagrams = 0;   // received, whatever their content
  std::uint64_t accepted = 0;    // valid and newer than the previous accepted one
  std::uint64_t superseded = 0;  // accepted, then replaced by a newer one in the same read()
  // Rejections: decode reasons (index = DepthDecodeError), then the receiver's own.
  std::array<std::uint64_t, kDepthDecodeErrorCount> decode_rejects{};
  std::uint64_t old_sequence = 0;     // sequence not newer than the last accepted (same session)
  std::uint64_t foreign_uid = 0;      // credentials of another user, or none
  std::uint64_t session_changes = 0;  // a packet of a new session was accepted (depthd restarted)
  std::uint64_t recv_errors = 0;      // recvmsg() failed other than "nothing queued"
  std::uint64_t full_drains = 0;      // read() calls that hit kDepthMaxDrainPerRead
  std::uint64_t rejected() const noexcept;
};

class DepthSocketReceiver final : public ObjectPointSensor {
 public:
  // Binds a SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC Unix socket at path, mode 0660. A stale
  // socket file at path (nobody bound to it) is removed first; a socket in use, or any other
  // file there, is refused (never deleted).
  explicit DepthSocketReceiver(const std::string& path, const DepthReceiverOptions& options = {});
  ~DepthSocketReceiver() override;
  DepthSocketReceiver(const DepthSocketReceiver&) = delete;
  DepthSocketReceiver& operator=(const DepthSocketReceiver&) = delete;

  // Drains up to kDepthMaxDrainPerRead datagrams and keeps the newest valid one. ok: out holds
  // it; stale: nothing new (out unchanged); comm_error: recvmsg() failed and nothing new came.
  IoResult read(ObjectPointReading& out) noexcept override;
  // enabled: bound. missed_replies: consecutive read() calls without a new measurement. faults:
  // kFaultCommTimeout when the newest packet says the camera is not delivering frames.
  DeviceStatus status() const noexcept override { return status_; }

  const DepthReceiverCounters& counters() const noexcept { return counters_; }
  // The newest accepted packet's source fields (session, frames_dropped, device_ok).
  const DepthPacket& last_packet() const noexcept { return last_; }
  const std::string& path() const noexcept { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  ino_t inode_ = 0;  // of the socket file we bound: the destructor unlinks only that one
  dev_t device_ = 0;
  bool check_uid_ = true;
  uid_t uid_ = 0;
  int max_drain_ = kDepthMaxDrainPerRead;
  bool has_last_ = false;
  DepthPacket last_{};
  DepthReceiverCounters counters_{};
  DeviceStatus status_{};
  // recvmsg() buffers: one byte more than a packet so an oversized datagram is seen as such.
  std::array<std::uint8_t, kDepthPacketSize + 1> buffer_{};
  alignas(8) std::array<std::uint8_t, 64> control_{};
};

enum class DepthSendResult : std::uint8_t {
  sent,
  no_receiver,  // ENOENT / ECONNREFUSED: nobody bound at the path (yet)
  queue_full,   // EAGAIN: the receiver does not keep up; this packet is dropped
  error,        // anything else (errno in last_errno())
};

struct DepthSenderCounters {
  std::uint64_t sent = 0;
  std::uint64_t no_receiver = 0;
  std::uint64_t queue_full = 0;
  std::uint64_t errors = 0;
};

class DepthSocketSender {
 public:
  // Throws DepthSocketError if the path does not fit a sockaddr_un or no socket can be made.
  explicit DepthSocketSender(const std::string& path);
  ~DepthSocketSender();
  DepthSocketSender(const DepthSocketSender&) = delete;
  DepthSocketSender& operator=(const DepthSocketSender&) = delete;

  // One non-blocking sendto() of the encoded packet.
  DepthSendResult send(const DepthPacket& packet) noexcept;
  // Any bytes (tests: garbage, truncated datagrams).
  DepthSendResult send_bytes(const std::uint8_t* data, std::size_t size) noexcept;

  const DepthSenderCounters& counters() const noexcept { return counters_; }
  int last_errno() const noexcept { return last_errno_; }

 private:
  int fd_ = -1;
  sockaddr_un address_{};
  socklen_t address_len_ = 0;
  DepthSenderCounters counters_{};
  int last_errno_ = 0;
  DepthPacketBytes bytes_{};
};

}  // namespace orbit::hal
