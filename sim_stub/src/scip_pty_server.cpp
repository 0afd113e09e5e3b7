// The SCIP emulator on a pseudo-terminal (see scip_pty_server.hpp).
#include "orbit/sim/scip_pty_server.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

#include "orbit/hal/monotonic_clock.hpp"

namespace orbit::sim {

namespace {

void make_raw(int fd) {
  termios tio{};
  if (tcgetattr(fd, &tio) == 0) {
    cfmakeraw(&tio);
    tio.c_cc[VMIN] = 0;
    tio.c_cc[VTIME] = 0;
    tcsetattr(fd, TCSANOW, &tio);
  }
}

void set_flags(int fd) {
  const int fl = fcntl(fd, F_GETFL);
  if (fl >= 0) {
    fcntl(fd, F_SETFL, fl | O_NONBLOCK);
  }
  fcntl(fd, F_SETFD, FD_CLOEXEC);
}

}  // namespace

ScipPtyServer::ScipPtyServer(ScipEmulator& emulator, std::string link_path)
    : emu_(emulator), link_path_(std::move(link_path)) {}

ScipPtyServer::~ScipPtyServer() {
  close_pty();
}

bool ScipPtyServer::start(std::string* error) {
  return open_pty(error);
}

bool ScipPtyServer::open_pty(std::string* error) {
  std::array<char, 128> name{};
  if (openpty(&master_, &slave_, name.data(), nullptr, nullptr) != 0) {
    if (error != nullptr) {
      *error = std::string("openpty: ") + std::strerror(errno);
    }
    master_ = slave_ = -1;
    return false;
  }
  make_raw(master_);
  make_raw(slave_);
  set_flags(master_);
  set_flags(slave_);
  slave_path_ = name.data();
  if (!link_path_.empty()) {
    // Atomic replacement: a reader never sees the link missing while we re-point it.
    const std::string tmp = link_path_ + ".tmp";
    ::unlink(tmp.c_str());
    if (::symlink(slave_path_.c_str(), tmp.c_str()) != 0 ||
        ::rename(tmp.c_str(), link_path_.c_str()) != 0) {
      if (error != nullptr) {
        *error = "symlink " + link_path_ + " -> " + slave_path_ + ": " + std::strerror(errno);
      }
      close_pty();
      return false;
    }
  }
  return true;
}

void ScipPtyServer::close_pty() {
  if (!link_path_.empty() && master_ >= 0) {
    ::unlink(link_path_.c_str());
  }
  if (master_ >= 0) {
    ::close(master_);
    master_ = -1;
  }
  if (slave_ >= 0) {
    ::close(slave_);
    slave_ = -1;
  }
}

void ScipPtyServer::request_unplug(std::int64_t recreate_after_ns) noexcept {
  unplug_recreate_ns_.store(recreate_after_ns);
  unplug_requested_.store(true);
}

void ScipPtyServer::flush(std::int64_t now_ns) {
  // Bounded: each pass writes something or stops.
  for (int n = 0; n < 64 && master_ >= 0; ++n) {
    const std::span<const char> out = emu_.pending();
    if (out.empty()) {
      return;
    }
    // Stamped before the call: the bytes may reach the reader before write() returns to us.
    const std::int64_t t_write = hal::monotonic_now_ns();
    const ssize_t w = ::write(master_, out.data(), out.size());
    if (w > 0) {
      counters_.bytes_out += static_cast<std::uint64_t>(w);
      emu_.consume(static_cast<std::size_t>(w), t_write);
      continue;
    }
    if (w < 0 && errno == EINTR) {
      continue;
    }
    ++counters_.write_blocked;  // EAGAIN: the slave's queue is full; retry on POLLOUT
    (void)now_ns;
    return;
  }
}

void ScipPtyServer::on_readable(std::int64_t now_ns) {
  if (master_ < 0) {
    return;
  }
  std::array<char, 512> buf{};
  for (int n = 0; n < 16; ++n) {
    const ssize_t r = ::read(master_, buf.data(), buf.size());
    if (r <= 0) {
      break;  // EAGAIN; EIO would only come without a slave open, and we hold one
    }
    counters_.bytes_in += static_cast<std::uint64_t>(r);
    emu_.on_bytes(std::span<const char>(buf.data(), static_cast<std::size_t>(r)), now_ns);
  }
  flush(now_ns);
}

std::int64_t ScipPtyServer::next_event_ns() const noexcept {
  const std::int64_t e = master_ >= 0 ? emu_.next_event_ns() : kNever;
  return e < replug_at_ns_ ? e : replug_at_ns_;
}

void ScipPtyServer::on_time(std::int64_t now_ns) {
  if (unplug_requested_.exchange(false)) {
    const std::int64_t after = unplug_recreate_ns_.load();
    if (master_ >= 0) {
      close_pty();
      ++counters_.unplugs;
    }
    emu_.reset();
    replug_at_ns_ = after >= 0 ? now_ns + after : kNever;
  }
  if (master_ < 0 && now_ns >= replug_at_ns_) {
    replug_at_ns_ = kNever;
    emu_.reset();
    if (open_pty(nullptr)) {
      ++counters_.replugs;
    }
  }
  if (master_ >= 0) {
    emu_.on_time(now_ns);
    flush(now_ns);
  }
}

int ScipPtyServer::run(int stop_fd, std::int64_t end_ns) {
  constexpr std::int64_t kMaxSleepNs = 10'000'000;  // picks up request_unplug and fault setters
  for (;;) {
    std::int64_t now = hal::monotonic_now_ns();
    if (now >= end_ns) {
      return 0;
    }
    on_time(now);
    std::int64_t wake = next_event_ns();
    wake = wake < now + kMaxSleepNs ? wake : now + kMaxSleepNs;
    wake = wake < end_ns ? wake : end_ns;
    pollfd pfds[2] = {{stop_fd, POLLIN, 0}, {master_, POLLIN, 0}};
    if (wants_write()) {
      pfds[1].events |= POLLOUT;
    }
    const std::int64_t left = wake > now ? wake - now : 0;
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(left / 1'000'000'000);
    ts.tv_nsec = static_cast<long>(left % 1'000'000'000);
    const int rc = ppoll(pfds, 2, &ts, nullptr);  // negative fds are ignored by ppoll
    if (rc < 0) {
      if (errno == EINTR) {
        continue;
      }
      return 1;
    }
    if (stop_fd >= 0 && (pfds[0].revents & POLLIN) != 0) {
      return 0;
    }
    if (master_ >= 0 && (pfds[1].revents & (POLLIN | POLLOUT)) != 0) {
      on_readable(hal::monotonic_now_ns());
    }
  }
}

}  // namespace orbit::sim
