// The base laser scanner's thread (see scanner_thread.hpp).
#include "orbit/fw/scanner_thread.hpp"

#include <poll.h>
#include <pthread.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <system_error>

#include "orbit/hal/monotonic_clock.hpp"

namespace orbit::fw {

ScannerThread::ScannerThread(const ScannerThreadConfig& config)
    : config_(config),
      device_(std::make_unique<hal::scip::ScipDevice>(config.device)),
      mailbox_(std::make_unique<Mailbox<hal::RangeReading>>()) {
  stop_fd_ = eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (stop_fd_ < 0) {
    throw std::system_error(errno, std::generic_category(), "scanner thread: eventfd");
  }
  device_->set_wake_fd(stop_fd_);
  try {
    thread_ = std::thread([this] { run(); });
  } catch (...) {
    ::close(stop_fd_);
    throw;
  }
  pthread_setname_np(thread_.native_handle(), "orbitd-scan");  // <= 15 characters
}

ScannerThread::~ScannerThread() {
  stop();
  ::close(stop_fd_);
}

void ScannerThread::stop() noexcept {
  stop_.store(true);
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t w = ::write(stop_fd_, &one, sizeof(one));
  if (thread_.joinable()) {
    thread_.join();
  }
}

void ScannerThread::wait_for_stop(std::int64_t timeout_ns) noexcept {
  pollfd pfd{stop_fd_, POLLIN, 0};
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(timeout_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(timeout_ns % 1'000'000'000);
  ppoll(&pfd, 1, &ts, nullptr);
}

void ScannerThread::run() noexcept {
  while (!stop_.load()) {
    if (!device_->is_open()) {
      const hal::scip::OpenResult r = device_->open(config_.device_path.c_str());
      if (!r.ok) {
        {
          const std::lock_guard<std::mutex> lock(mutex_);
          last_error_ = r.message.data();
          ++open_failures_;
          counters_snapshot_ = device_->counters();
        }
        wait_for_stop(config_.retry_period_ns);
        continue;
      }
      streaming_.store(true);
    }
    const hal::scip::PollResult p = device_->poll(hal::monotonic_now_ns() + config_.poll_period_ns);
    if (p == hal::scip::PollResult::kScan) {
      mailbox_->publish(device_->reading());
      published_.fetch_add(1);
    } else if (p == hal::scip::PollResult::kUnplugged) {
      streaming_.store(false);
      const std::lock_guard<std::mutex> lock(mutex_);
      last_error_ = "scanner unplugged (read failed / hangup)";
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    counters_snapshot_ = device_->counters();
  }
  streaming_.store(false);
  device_->close();
}

hal::IoResult ScannerThread::read(hal::RangeReading& out) noexcept {
  if (mailbox_->read(out) && mailbox_->version() != last_version_) {
    last_version_ = mailbox_->version();
    status_.missed_replies = 0;
    status_.enabled = streaming_.load(std::memory_order_relaxed);
    return hal::IoResult::ok;
  }
  ++status_.missed_replies;
  ++status_.total_missed_replies;
  status_.enabled = streaming_.load(std::memory_order_relaxed);
  return hal::IoResult::stale;
}

hal::DeviceStatus ScannerThread::status() const noexcept {
  return status_;
}

hal::scip::ScipCounters ScannerThread::counters() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return counters_snapshot_;
}

std::string ScannerThread::last_error() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return last_error_;
}

std::string ScannerThread::summary() const {
  hal::scip::ScipCounters c;
  std::uint64_t open_failures = 0;
  std::string error;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    c = counters_snapshot_;
    open_failures = open_failures_;
    error = last_error_;
  }
  std::uint64_t parser = 0;
  for (std::uint64_t e : c.parser_errors) {
    parser += e;
  }
  using U = unsigned long long;
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "scanner %s: scans %llu published %llu opens %llu open_failures %llu unplugs %llu "
                "stalls %llu restarts %llu bad_status %llu wrong_step_count %llu parser_errors "
                "%llu (checksum %llu truncated %llu) superseded %llu bytes %llu",
                config_.device_path.c_str(), U(c.scans), U(published_.load()), U(c.opens),
                U(open_failures), U(c.unplugs), U(c.stalls), U(c.restarts), U(c.bad_status),
                U(c.wrong_step_count), U(parser),
                U(c.parser_errors[static_cast<std::size_t>(hal::scip::ErrorKind::kBadChecksum)]),
                U(c.parser_errors[static_cast<std::size_t>(hal::scip::ErrorKind::kTruncatedBlock)]),
                U(c.superseded), U(c.bytes_read));
  std::string s = buf;
  if (!error.empty()) {
    s += "; last error: " + error;
  }
  return s;
}

}  // namespace orbit::fw
