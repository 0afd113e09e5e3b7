#include "orbit/sim/tmcl_emulator_server.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <ctime>

namespace orbit::sim {

std::int64_t monotonic_now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

EmulatorServer::EmulatorServer(TmclEmulator& emulator,
                               std::array<int, kEmulatorPortCount> fds) noexcept
    : emu_(emulator), fds_(fds) {
  for (const int fd : fds_) {
    if (fd >= 0) {
      const int fl = fcntl(fd, F_GETFL);
      if (fl >= 0) {
        fcntl(fd, F_SETFL, fl | O_NONBLOCK);
      }
    }
  }
}

bool EmulatorServer::add_participant(EmulatorParticipant* p) noexcept {
  if (p == nullptr || participant_count_ >= kMaxParticipants) {
    return false;
  }
  participants_[participant_count_++] = p;
  return true;
}

void EmulatorServer::flush(std::int64_t now_ns) noexcept {
  EmittedFrame f;
  // Bounded: each pass removes one queued frame.
  for (int n = 0; n < TmclEmulator::kMaxPending && emu_.pop_due(now_ns, f); ++n) {
    const int fd = fds_[f.port];
    if (fd < 0) {
      ++counters_.tx_dropped;
      continue;
    }
    ssize_t w = send(fd, &f.frame, sizeof(f.frame), MSG_DONTWAIT | MSG_NOSIGNAL);
    if (w < 0 && errno == ENOTSOCK) {
      w = write(fd, &f.frame, sizeof(f.frame));
    }
    if (w == static_cast<ssize_t>(sizeof(f.frame))) {
      ++counters_.tx_frames;
    } else {
      ++counters_.tx_dropped;
    }
  }
}

bool EmulatorServer::read_port(int p) noexcept {
  for (int n = 0; n < kMaxFramesPerWakeup; ++n) {
    can_frame frame{};
    const ssize_t r = read(fds_[p], &frame, sizeof(frame));
    if (r == 0) {
      return false;  // SOCK_SEQPACKET: the peer closed
    }
    if (r < 0) {
      if (errno == EINTR) {
        continue;
      }
      // EAGAIN: drained. Anything else (ECONNRESET, ENETDOWN): the port is gone.
      return errno == EAGAIN || errno == EWOULDBLOCK;
    }
    if (r != static_cast<ssize_t>(sizeof(frame))) {
      ++counters_.rx_bad_size;
      continue;
    }
    ++counters_.rx_frames;
    const std::int64_t t = monotonic_now_ns();
    emu_.handle_frame(p, frame, t);
    flush(t);
  }
  return true;
}

int EmulatorServer::run(int stop_fd, std::int64_t end_ns) noexcept {
  constexpr int kSlots = kEmulatorPortCount + 1 + kMaxParticipants;
  for (;;) {
    ++counters_.wakeups;
    std::int64_t now = monotonic_now_ns();
    emu_.advance_to(now);
    flush(now);
    if (now >= end_ns) {
      return 0;
    }
    // Timed participant work first, with the motors at the present.
    for (int i = 0; i < participant_count_; ++i) {
      if (participants_[i]->next_event_ns() <= now) {
        participants_[i]->on_time(now);
      }
    }
    std::array<pollfd, kSlots> pfds{};
    std::array<int, kSlots> port_of{};  // >= 0 port, -1 stop fd, -2 - i participant i
    nfds_t n = 0;
    nfds_t ports = 0;
    for (int p = 0; p < kEmulatorPortCount; ++p) {
      if (fds_[p] >= 0) {
        pfds[n] = {fds_[p], POLLIN, 0};
        port_of[n++] = p;
        ++ports;
      }
    }
    if (ports == 0) {
      return 0;  // every peer hung up
    }
    if (stop_fd >= 0) {
      pfds[n] = {stop_fd, POLLIN, 0};
      port_of[n++] = -1;
    }
    std::int64_t next = std::min(emu_.next_event_ns(), end_ns);
    for (int i = 0; i < participant_count_; ++i) {
      next = std::min(next, participants_[i]->next_event_ns());
      const int fd = participants_[i]->fd();
      if (fd >= 0) {
        const short events =
            static_cast<short>(POLLIN | (participants_[i]->wants_write() ? POLLOUT : 0));
        pfds[n] = {fd, events, 0};
        port_of[n++] = -2 - i;
      }
    }
    timespec timeout{};
    const timespec* tp = nullptr;
    if (next != TmclEmulator::kNever) {
      const std::int64_t wait = next > now ? next - now : 0;
      timeout.tv_sec = static_cast<time_t>(wait / 1'000'000'000);
      timeout.tv_nsec = static_cast<long>(wait % 1'000'000'000);
      tp = &timeout;
    }
    const int rc = ppoll(pfds.data(), n, tp, nullptr);
    if (rc < 0) {
      if (errno == EINTR) {
        continue;
      }
      error_ = "poll failed";
      return 1;
    }
    bool advanced = false;
    for (nfds_t i = 0; i < n; ++i) {
      if (port_of[i] == -1) {
        if ((pfds[i].revents & POLLIN) != 0) {
          return 0;
        }
        continue;
      }
      if (port_of[i] <= -2) {
        if (pfds[i].revents == 0) {
          continue;
        }
        if (!advanced) {
          now = monotonic_now_ns();
          emu_.advance_to(now);
          advanced = true;
        }
        EmulatorParticipant* part = participants_[-2 - port_of[i]];
        if ((pfds[i].revents & (POLLIN | POLLHUP | POLLERR | POLLNVAL)) != 0) {
          part->on_readable(now);
        }
        if ((pfds[i].revents & POLLOUT) != 0) {
          part->on_writable(now);
        }
        continue;
      }
      const int p = port_of[i];
      if ((pfds[i].revents & POLLIN) != 0) {
        if (!read_port(p)) {
          fds_[p] = -1;
        }
      } else if ((pfds[i].revents & (POLLHUP | POLLERR | POLLNVAL)) != 0) {
        fds_[p] = -1;
      }
    }
  }
}

}  // namespace orbit::sim
