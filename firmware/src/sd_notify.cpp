#include "orbit/fw/sd_notify.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstddef>
#include <cstdlib>
#include <cstring>

namespace orbit::fw {

SystemdNotifier::SystemdNotifier() {
  const char* socket_path = std::getenv("NOTIFY_SOCKET");
  if (socket_path == nullptr || socket_path[0] == '\0' ||
      std::strlen(socket_path) >= sizeof(sockaddr_un::sun_path)) {
    return;
  }
  if (socket_path[0] != '/' && socket_path[0] != '@') {
    return;  // neither a path nor an abstract name: not a socket we can reach
  }
  fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    return;
  }
  address_ = socket_path;
  const char* usec = std::getenv("WATCHDOG_USEC");
  const char* pid = std::getenv("WATCHDOG_PID");
  const bool for_us = pid == nullptr || std::strtol(pid, nullptr, 10) == getpid();
  if (usec != nullptr && for_us) {
    const long long us = std::strtoll(usec, nullptr, 10);
    watchdog_interval_ns_ = us > 0 ? us * 1000 / 2 : 0;
  }
}

SystemdNotifier::~SystemdNotifier() {
  if (fd_ >= 0) {
    close(fd_);
  }
}

bool SystemdNotifier::notify(const std::string& message) const noexcept {
  if (fd_ < 0) {
    return true;
  }
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, address_.data(), address_.size());
  socklen_t len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + address_.size());
  if (address_[0] == '@') {
    addr.sun_path[0] = '\0';  // abstract namespace: no terminating NUL counted
  } else {
    len += 1;
  }
  // MSG_DONTWAIT: a notify socket whose reader lags (its queue is full) must never block orbitd
  // (this thread handles the stop signals); the message is dropped and false returned.
  const ssize_t sent = sendto(fd_, message.data(), message.size(), MSG_NOSIGNAL | MSG_DONTWAIT,
                              reinterpret_cast<const sockaddr*>(&addr), len);
  return sent == static_cast<ssize_t>(message.size());
}

}  // namespace orbit::fw
