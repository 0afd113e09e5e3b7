// The wrist depth datagrams' Unix socket: init-time bind/permissions, the bounded non-blocking
// drain of the real-time read(), and the connect-less sender.
#include "orbit/hal/depth/depth_socket.hpp"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <span>

#include "orbit/hal/unique_fd.hpp"

namespace orbit::hal {

namespace {

std::string errno_text(int e) {
  return std::string(std::strerror(e));
}

sockaddr_un make_address(const std::string& path, socklen_t& len) {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (path.empty()) {
    throw DepthSocketError("depth socket path is empty: configure it (e.g. /run/orbit/depth.sock)");
  }
  if (path.size() >= sizeof(a.sun_path)) {
    throw DepthSocketError("depth socket path '" + path + "' is longer than " +
                           std::to_string(sizeof(a.sun_path) - 1) + " bytes");
  }
  std::memcpy(a.sun_path, path.data(), path.size());
  len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + path.size() + 1);
  return a;
}

// Wrap-safe "a is after b": the signed distance, so 0 follows 0xFFFFFFFF.
bool sequence_after(std::uint32_t a, std::uint32_t b) noexcept {
  return static_cast<std::int32_t>(a - b) > 0;
}

}  // namespace

std::uint64_t DepthReceiverCounters::rejected() const noexcept {
  std::uint64_t n = old_sequence + foreign_uid;
  for (const std::uint64_t c : decode_rejects) {
    n += c;
  }
  return n;
}

DepthSocketReceiver::DepthSocketReceiver(const std::string& path,
                                         const DepthReceiverOptions& options)
    : path_(path),
      check_uid_(!options.accept_any_uid),
      uid_(options.sender_uid.value_or(::geteuid())),
      max_drain_(options.max_drain < 1                       ? 1
                 : options.max_drain > kDepthMaxDrainPerRead ? kDepthMaxDrainPerRead
                                                             : options.max_drain) {
  socklen_t len = 0;
  const sockaddr_un addr = make_address(path, len);

  // A socket file left by a previous orbitd (killed before it could unlink) is ours to replace;
  // anything else at that path is a configuration mistake we must not destroy.
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) {
    if (!S_ISSOCK(st.st_mode)) {
      throw DepthSocketError("depth socket path '" + path +
                             "' exists and is not a socket: refusing to replace it");
    }
    // Stale only if nobody is bound to it: a running orbitd's socket must not be taken over.
    UniqueFd probe(::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0));
    if (probe.get() >= 0 &&
        ::connect(probe.get(), reinterpret_cast<const sockaddr*>(&addr), len) == 0) {
      throw DepthSocketError("depth socket path '" + path +
                             "' is in use by a running process (another orbitd?)");
    }
    if (::unlink(path.c_str()) != 0) {
      throw DepthSocketError("depth socket path '" + path +
                             "': cannot remove the stale socket: " + errno_text(errno));
    }
  } else if (errno != ENOENT) {
    throw DepthSocketError("depth socket path '" + path + "': " + errno_text(errno));
  }

  UniqueFd fd(::socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (fd.get() < 0) {
    throw DepthSocketError("depth socket: socket(AF_UNIX, SOCK_DGRAM): " + errno_text(errno));
  }
  if (check_uid_) {
    const int on = 1;
    if (::setsockopt(fd.get(), SOL_SOCKET, SO_PASSCRED, &on, sizeof(on)) != 0) {
      throw DepthSocketError("depth socket: SO_PASSCRED: " + errno_text(errno));
    }
  }
  // Bind with a umask that already leaves group read/write only, so no other user can send in
  // the window before the chmod (which then sets exactly 0660 whatever the umask was).
  const mode_t old_mask = ::umask(0117);
  const int rc = ::bind(fd.get(), reinterpret_cast<const sockaddr*>(&addr), len);
  const int bind_errno = errno;
  ::umask(old_mask);
  if (rc != 0) {
    throw DepthSocketError("depth socket: bind '" + path + "': " + errno_text(bind_errno));
  }
  if (::chmod(path.c_str(), 0660) != 0 || ::lstat(path.c_str(), &st) != 0) {
    const int e = errno;
    ::unlink(path.c_str());
    throw DepthSocketError("depth socket '" + path + "': chmod 0660: " + errno_text(e));
  }
  inode_ = st.st_ino;
  device_ = st.st_dev;
  fd_ = fd.release();
  status_.enabled = true;
}

DepthSocketReceiver::~DepthSocketReceiver() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
  // Remove the socket file only if it is still the one we bound (another orbitd may have
  // replaced it since).
  struct stat st {};
  if (::lstat(path_.c_str(), &st) == 0 && S_ISSOCK(st.st_mode) && st.st_ino == inode_ &&
      st.st_dev == device_) {
    ::unlink(path_.c_str());
  }
}

IoResult DepthSocketReceiver::read(ObjectPointReading& out) noexcept {
  bool fresh = false;
  bool failed = false;
  DepthPacket packet{};
  int drained = 0;
  for (; drained < max_drain_; ++drained) {
    iovec iov{buffer_.data(), buffer_.size()};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    if (check_uid_) {
      msg.msg_control = control_.data();
      msg.msg_controllen = control_.size();
    }
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT | MSG_TRUNC | MSG_CMSG_CLOEXEC);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) {
        break;
      }
      if (errno == EINTR) {
        continue;  // counts against the bound like a datagram
      }
      ++counters_.recv_errors;
      failed = true;
      break;
    }
    ++counters_.datagrams;
    if (check_uid_) {
      bool from_uid = false;
      for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_CREDENTIALS &&
            c->cmsg_len >= CMSG_LEN(sizeof(ucred))) {
          ucred cred{};
          std::memcpy(&cred, CMSG_DATA(c), sizeof(cred));
          from_uid = cred.uid == uid_;
        } else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_RIGHTS) {
          // Nobody has a reason to pass us descriptors: close them rather than leak them.
          const std::size_t n = (c->cmsg_len - CMSG_LEN(0)) / sizeof(int);
          for (std::size_t i = 0; i < n; ++i) {
            int fd = -1;
            std::memcpy(&fd, CMSG_DATA(c) + i * sizeof(int), sizeof(int));
            ::close(fd);
          }
        }
      }
      if (!from_uid) {
        ++counters_.foreign_uid;
        continue;
      }
    }
    // MSG_TRUNC: n is the datagram's real length, so an oversized one fails the size check.
    const std::size_t size = static_cast<std::size_t>(n);
    const std::span<const std::uint8_t> bytes(buffer_.data(),
                                              size < buffer_.size() ? size : buffer_.size());
    const DepthDecodeError e =
        size > kDepthPacketSize ? DepthDecodeError::size : decode(bytes, packet);
    if (e != DepthDecodeError::none) {
      ++counters_.decode_rejects[static_cast<std::size_t>(e)];
      continue;
    }
    if (has_last_ && packet.session == last_.session &&
        !sequence_after(packet.sequence, last_.sequence)) {
      ++counters_.old_sequence;
      continue;
    }
    if (has_last_ && packet.session != last_.session) {
      ++counters_.session_changes;
    }
    if (fresh) {
      ++counters_.superseded;
    }
    ++counters_.accepted;
    last_ = packet;
    has_last_ = true;
    fresh = true;
  }
  if (drained == max_drain_) {
    ++counters_.full_drains;
  }

  if (fresh) {
    out.stamp_ns = last_.stamp_ns;
    out.sequence = last_.sequence;
    out.measurement = last_.measurement;
    status_.faults = last_.device_ok ? kFaultNone : kFaultCommTimeout;
    status_.missed_replies = 0;
    return IoResult::ok;
  }
  ++status_.missed_replies;
  ++status_.total_missed_replies;
  return failed ? IoResult::comm_error : IoResult::stale;
}

DepthSocketSender::DepthSocketSender(const std::string& path) {
  // In the body, not the initialiser list: address_len_'s default initialiser would run after.
  address_ = make_address(path, address_len_);
  fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    throw DepthSocketError("depth socket: socket(AF_UNIX, SOCK_DGRAM): " + errno_text(errno));
  }
}

DepthSocketSender::~DepthSocketSender() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
}

DepthSendResult DepthSocketSender::send(const DepthPacket& packet) noexcept {
  encode(packet, bytes_);
  return send_bytes(bytes_.data(), bytes_.size());
}

DepthSendResult DepthSocketSender::send_bytes(const std::uint8_t* data, std::size_t size) noexcept {
  const ssize_t n = ::sendto(fd_, data, size, MSG_DONTWAIT | MSG_NOSIGNAL,
                             reinterpret_cast<const sockaddr*>(&address_), address_len_);
  if (n >= 0) {
    ++counters_.sent;
    return DepthSendResult::sent;
  }
  last_errno_ = errno;
  switch (last_errno_) {
    case ENOENT:
    case ECONNREFUSED:
      ++counters_.no_receiver;
      return DepthSendResult::no_receiver;
    case EAGAIN:
      ++counters_.queue_full;
      return DepthSendResult::queue_full;
    default:
      ++counters_.errors;
      return DepthSendResult::error;
  }
}

}  // namespace orbit::hal
