// The synchronous SCIP 2.0 driver (see scip_device.hpp).
#include "orbit/hal/scip/scip_device.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <string_view>

#include "orbit/hal/monotonic_clock.hpp"
#include "orbit/hal/scip/scip_serial.hpp"
#include "orbit/hal/unique_fd.hpp"

namespace orbit::hal::scip {

namespace {

timespec to_timespec(std::int64_t ns) noexcept {
  if (ns < 0) {
    ns = 0;
  }
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(ns % 1'000'000'000);
  return ts;
}

template <std::size_t N>
void copy_field(std::string_view value, std::array<char, N>* out) noexcept {
  std::size_t n = value.size() < N - 1 ? value.size() : N - 1;
  for (std::size_t i = 0; i < n; ++i) {
    (*out)[i] = value[i];
  }
  (*out)[n] = '\0';
}

bool starts_with(std::string_view text, const std::array<char, 2>& prefix) noexcept {
  return text.size() >= 2 && text[0] == prefix[0] && text[1] == prefix[1];
}

}  // namespace

const char* to_string(OpenStep step) noexcept {
  switch (step) {
    case OpenStep::kSerial:
      return "serial open";
    case OpenStep::kQT:
      return "QT (stop a running stream)";
    case OpenStep::kVV:
      return "VV (version)";
    case OpenStep::kPP:
      return "PP (parameters)";
    case OpenStep::kBM:
      return "BM (laser on)";
    case OpenStep::kMD:
      return "MD (start streaming)";
    case OpenStep::kDone:
      return "done";
  }
  return "?";
}

ScipDevice::ScipDevice(const ScipDeviceConfig& config) noexcept : config_(config) {}

ScipDevice::~ScipDevice() {
  close();
}

void ScipDevice::close() noexcept {
  if (fd_.has_value()) {
    // Best effort, never waits: stop the stream and the laser for whoever opens it next (the
    // next open() sends QT anyway, for a process that died without this).
    static constexpr char kQt[] = {'Q', 'T', '\n'};
    [[maybe_unused]] const ssize_t w = ::write(fd(), kQt, sizeof(kQt));
    fd_.reset();  // UniqueFd closes it
  }
  in_transaction_ = false;
  scan_ready_ = false;
  restart_wanted_ = false;
}

void ScipDevice::fail_open(OpenResult* r, OpenStep step, const char* why) noexcept {
  r->ok = false;
  r->failed_step = step;
  std::snprintf(r->message.data(), r->message.size(), "scanner start-up failed at %s: %s",
                to_string(step), why);
  ++counters_.open_failures;
  close();
}

bool ScipDevice::parameters_sane(const Parameters& p, const char** why) const noexcept {
  if (p.ares == 0) {
    *why = "PP: ARES is 0";
  } else if (p.amin > p.amax) {
    *why = "PP: AMIN > AMAX";
  } else if (p.amax >= p.ares) {
    *why = "PP: AMAX beyond one revolution (>= ARES)";
  } else if (p.amax - p.amin + 1 > static_cast<std::uint32_t>(kMaxRangeRays) ||
             p.amax - p.amin + 1 > kMaxSteps) {
    *why = "PP: more steps than a RangeReading holds";
  } else if (p.afrt < p.amin || p.afrt > p.amax) {
    *why = "PP: AFRT outside [AMIN, AMAX]";
  } else if (p.dmax_mm == 0 || p.dmin_mm >= p.dmax_mm || p.dmax_mm > 100'000) {
    *why = "PP: DMIN/DMAX nonsense (need 0 <= DMIN < DMAX <= 100 m)";
  } else if (p.scan_rpm == 0 || p.scan_rpm > 10'000) {
    *why = "PP: SCAN (rpm) nonsense";
  } else {
    return true;
  }
  return false;
}

OpenResult ScipDevice::open(const char* path) noexcept {
  close();
  OpenResult r;
  const SerialOpenResult serial = open_serial(path);
  if (!serial.ok()) {
    r.device_missing = serial.error == SerialError::kNoSuchDevice;
    fail_open(&r, OpenStep::kSerial, serial.message.data());
    return r;
  }
  fd_.emplace(serial.fd);
  parser_.reset();
  std::array<char, 4> command{};
  int status = -1;
  char why[160];

  // One step: send, wait for the matching reply block, check its status.
  auto step = [&](OpenStep s, const char* bytes, std::size_t length, int ok1, int ok2) -> bool {
    const Wait w =
        transact(bytes, length, hal::monotonic_now_ns() + config_.step_timeout_ns, &status);
    if (w == Wait::kUnplugged) {
      fail_open(&r, s, "the device went away");
      return false;
    }
    if (w == Wait::kWoken) {
      fail_open(&r, s, "interrupted (stop requested)");
      return false;
    }
    if (w == Wait::kTimeout) {
      fail_open(&r, s, "no reply before the step's deadline (not a SCIP 2.0 scanner?)");
      return false;
    }
    if (status != ok1 && status != ok2) {
      std::snprintf(why, sizeof(why), "status %d (or malformed)", status);
      fail_open(&r, s, why);
      return false;
    }
    return true;
  };

  std::size_t n = encode_command(Command::kQT, command);
  if (!step(OpenStep::kQT, command.data(), n, 0, 0)) {
    return r;
  }
  n = encode_command(Command::kVV, command);
  if (!step(OpenStep::kVV, command.data(), n, 0, 0)) {
    return r;
  }
  copy_field(kv_.find("VEND"), &version_.vendor);
  copy_field(kv_.find("PROD"), &version_.product);
  copy_field(kv_.find("FIRM"), &version_.firmware);
  copy_field(kv_.find("PROT"), &version_.protocol);
  copy_field(kv_.find("SERI"), &version_.serial);

  n = encode_command(Command::kPP, command);
  if (!step(OpenStep::kPP, command.data(), n, 0, 0)) {
    return r;
  }
  Parameters p{};
  if (!to_parameters(kv_, &p)) {
    fail_open(&r, OpenStep::kPP, "a key of DMIN DMAX ARES AMIN AMAX AFRT SCAN is missing");
    return r;
  }
  const char* insane = "";
  if (!parameters_sane(p, &insane)) {
    fail_open(&r, OpenStep::kPP, insane);
    return r;
  }
  params_ = p;

  n = encode_command(Command::kBM, command);
  // 02: the laser was already on (C-42-03320B §8.3).
  if (!step(OpenStep::kBM, command.data(), n, 0, 2)) {
    return r;
  }

  ScanRequest md;
  md.command = ScanCommand::kMD;
  md.start_step = params_.amin;
  md.end_step = params_.amax;
  md.cluster = 1;
  md.interval = 0;
  md.scans = 0;
  md_length_ = encode_scan(md, md_command_);
  if (md_length_ == 0 || !step(OpenStep::kMD, md_command_.data(), md_length_, 0, 0)) {
    if (md_length_ == 0) {
      fail_open(&r, OpenStep::kMD, "AMIN/AMAX do not fit an MD command");
    }
    return r;
  }
  reading_.min_range = static_cast<double>(params_.dmin_mm) * 1e-3;
  reading_.max_range = static_cast<double>(params_.dmax_mm) * 1e-3;
  last_scan_ns_ = hal::monotonic_now_ns();
  ++counters_.opens;
  r.ok = true;
  r.failed_step = OpenStep::kDone;
  return r;
}

bool ScipDevice::write_all(const char* bytes, std::size_t length,
                           std::int64_t deadline_ns) noexcept {
  std::size_t done = 0;
  while (done < length && fd_.has_value()) {
    const ssize_t w = ::write(fd(), bytes + done, length - done);
    if (w > 0) {
      done += static_cast<std::size_t>(w);
      continue;
    }
    if (w < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      break;
    }
    const std::int64_t left = deadline_ns - hal::monotonic_now_ns();
    if (left <= 0) {
      break;
    }
    pollfd pfd{fd(), POLLOUT, 0};
    const timespec ts = to_timespec(left);
    ppoll(&pfd, 1, &ts, nullptr);
  }
  if (done != length) {
    ++counters_.write_failures;
    return false;
  }
  return true;
}

ScipDevice::Wait ScipDevice::read_some(std::int64_t deadline_ns, std::size_t* n) noexcept {
  *n = 0;
  pollfd pfds[2] = {{fd(), POLLIN, 0}, {wake_fd_, POLLIN, 0}};
  const nfds_t count = wake_fd_ >= 0 ? 2 : 1;
  const timespec ts = to_timespec(deadline_ns - hal::monotonic_now_ns());
  const int rc = ppoll(pfds, count, &ts, nullptr);
  if (rc < 0) {
    return errno == EINTR ? Wait::kOk : Wait::kUnplugged;
  }
  if (rc == 0) {
    return Wait::kTimeout;
  }
  if (count == 2 && (pfds[1].revents & POLLIN) != 0) {
    return Wait::kWoken;
  }
  const short ev = pfds[0].revents;
  if ((ev & (POLLERR | POLLNVAL)) != 0) {
    return Wait::kUnplugged;
  }
  if ((ev & POLLIN) != 0) {
    const ssize_t r = ::read(fd(), rx_.data(), rx_.size());
    if (r > 0) {
      *n = static_cast<std::size_t>(r);
      counters_.bytes_read += static_cast<std::uint64_t>(r);
      return Wait::kOk;
    }
    if (r == 0) {
      // With VMIN = VTIME = 0 an empty tty also reads 0, but only ppoll's POLLIN brought us
      // here: a readable tty with nothing to read has been hung up (end of file).
      return Wait::kUnplugged;
    }
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
      return Wait::kOk;
    }
    return Wait::kUnplugged;  // EIO (USB-ACM unplugged, pty master closed), ENXIO, ...
  }
  if ((ev & POLLHUP) != 0) {
    return Wait::kUnplugged;
  }
  return Wait::kOk;
}

ScipDevice::Wait ScipDevice::transact(const char* command, std::size_t length,
                                      std::int64_t deadline_ns, int* status) noexcept {
  *status = -1;
  in_transaction_ = true;
  expect_ = {command[0], command[1]};
  block_matches_ = false;
  block_done_ = false;
  block_status_ = -1;
  if (!write_all(command, length, deadline_ns)) {
    in_transaction_ = false;
    return fd_.has_value() ? Wait::kTimeout : Wait::kUnplugged;
  }
  while (!block_done_) {
    if (hal::monotonic_now_ns() >= deadline_ns) {
      in_transaction_ = false;
      return Wait::kTimeout;
    }
    std::size_t n = 0;
    const Wait w = read_some(deadline_ns, &n);
    if (w == Wait::kUnplugged || w == Wait::kWoken) {
      in_transaction_ = false;
      return w;
    }
    const std::int64_t t = hal::monotonic_now_ns();
    parser_.feed(std::span<const char>(rx_.data(), n),
                 [this, t](const Event& e) { on_event(e, t); });
  }
  *status = block_status_;
  return Wait::kOk;
}

void ScipDevice::on_event(const Event& e, std::int64_t t_ns) noexcept {
  switch (e.kind) {
    case EventKind::kEcho:
      md_echo_ = e.text.size() >= 2 && e.text[0] == 'M' && e.text[1] == 'D';
      block_matches_ = in_transaction_ && starts_with(e.text, expect_);
      return;
    case EventKind::kStatus:
      if (!e.checksum_ok) {
        return;  // the parser counts it and skips the block
      }
      if (in_transaction_) {
        if (block_matches_) {
          block_status_ = e.status;
        }
        return;
      }
      if (md_echo_ && e.status != 0 && e.status != 99) {
        ++counters_.bad_status;
        restart_wanted_ = true;
      }
      return;
    case EventKind::kKeyValue:
      return;
    case EventKind::kScan: {
      if (in_transaction_ || e.scan == nullptr) {
        return;  // a stream still draining before QT's reply
      }
      const std::size_t expected = params_.amax - params_.amin + 1;
      if (e.scan->count != expected || e.scan->start_step != params_.amin) {
        ++counters_.wrong_step_count;
        return;
      }
      to_ranges(*e.scan, params_, &scan_);
      const int count = static_cast<int>(scan_.count);
      for (int i = 0; i < count; ++i) {
        const auto k = static_cast<std::size_t>(i);
        RangeRay& ray = reading_.rays[k];
        ray.azimuth = scan_.angle_rad[k];
        ray.elevation = 0.0;
        ray.range = scan_.range_m[k];
        ray.valid = scan_.valid[k];
      }
      reading_.count = count;
      reading_.stamp_ns = t_ns;
      last_timestamp_ms_ = e.scan->timestamp_ms;
      if (scan_ready_) {
        ++counters_.superseded;
      }
      scan_ready_ = true;
      last_scan_ns_ = t_ns;
      ++counters_.scans;
      return;
    }
    case EventKind::kEndOfBlock:
      if (in_transaction_ && block_matches_) {
        kv_ = parser_.key_values();  // before a following block's echo clears the table
        block_done_ = true;
        in_transaction_ = false;  // later events of the same chunk belong to the stream
      }
      return;
    case EventKind::kError:
      return;  // counted by the parser; mirrored into counters_ after each read
  }
}

void ScipDevice::restart(std::int64_t now) noexcept {
  ++counters_.restarts;
  restart_wanted_ = false;
  last_scan_ns_ = now;
  parser_.reset();
  char qt[4];
  const std::size_t n = encode_command(Command::kQT, std::span<char>(qt, sizeof(qt)));
  // Small writes into an empty tty queue: they complete at once unless the device is gone.
  write_all(qt, n, now + 10'000'000);
  write_all(md_command_.data(), md_length_, now + 10'000'000);
}

PollResult ScipDevice::poll(std::int64_t deadline_ns) noexcept {
  if (!fd_.has_value()) {
    return PollResult::kNotOpen;
  }
  if (scan_ready_) {  // completed in the last chunk of open()
    scan_ready_ = false;
    return PollResult::kScan;
  }
  for (;;) {
    std::int64_t now = hal::monotonic_now_ns();
    if (now - last_scan_ns_ >= config_.stall_timeout_ns) {
      ++counters_.stalls;
      restart(now);
    }
    if (now >= deadline_ns) {
      return PollResult::kTimeout;
    }
    const std::int64_t stall_at = last_scan_ns_ + config_.stall_timeout_ns;
    std::size_t n = 0;
    const Wait w = read_some(deadline_ns < stall_at ? deadline_ns : stall_at, &n);
    if (w == Wait::kUnplugged) {
      ++counters_.unplugs;
      close();
      return PollResult::kUnplugged;
    }
    if (w == Wait::kWoken) {
      return PollResult::kWoken;
    }
    if (n == 0) {
      continue;
    }
    now = hal::monotonic_now_ns();
    parser_.feed(std::span<const char>(rx_.data(), n),
                 [this, now](const Event& e) { on_event(e, now); });
    for (std::size_t k = 0; k < kErrorKinds; ++k) {
      counters_.parser_errors[k] = parser_.errors(static_cast<ErrorKind>(k));
    }
    if (restart_wanted_) {
      restart(now);
    }
    if (scan_ready_) {
      scan_ready_ = false;
      return PollResult::kScan;
    }
  }
}

}  // namespace orbit::hal::scip
