// ScannerThread: the base laser scanner (URG-04LX, SCIP 2.0) as a hal::RangeSensor for the
// control cycle. A non-real-time std::thread ("orbitd-scan") owns a hal::scip::ScipDevice: it
// opens the device (retrying every retry_period while it is missing or after an unplug, so a
// replugged scanner comes back by itself), streams, and publishes every scan into a
// fw::Mailbox<hal::RangeReading>.
//
// read() runs on the RT thread every cycle and is wait-free (one Mailbox::read): ok with the newest
// reading when one was published since the previous read(), else stale with the previous one.
// A stalled or unplugged scanner therefore shows up to the cycle as a stale range sensor, which
// the supervisor already answers by decelerating. status(): enabled while the device is streaming,
// missed_replies = consecutive stale reads, total_missed_replies since start.
//
// Stop: the destructor (or stop()) writes an eventfd that wakes the thread's ppoll wherever it
// waits (in a start-up step, in poll(), in the retry pause) and joins it.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "orbit/fw/mailbox.hpp"
#include "orbit/hal/range_sensor.hpp"
#include "orbit/hal/scip/scip_device.hpp"

namespace orbit::fw {

struct ScannerThreadConfig {
  std::string device_path = "/dev/ttyACM0";
  hal::scip::ScipDeviceConfig device{};
  std::int64_t retry_period_ns = 1'000'000'000;  // between open attempts
  std::int64_t poll_period_ns = 100'000'000;     // poll() deadline (also the stop latency bound
                                                 // if the eventfd were missed)
};

class ScannerThread final : public hal::RangeSensor {
 public:
  // Starts the thread. Throws std::system_error if the eventfd or the thread cannot be created.
  explicit ScannerThread(const ScannerThreadConfig& config);
  ~ScannerThread() override;
  ScannerThread(const ScannerThread&) = delete;
  ScannerThread& operator=(const ScannerThread&) = delete;

  // RT thread.
  hal::IoResult read(hal::RangeReading& out) noexcept override;
  hal::DeviceStatus status() const noexcept override;

  // Any thread. Idempotent.
  void stop() noexcept;

  // Non-RT: the driver's counters in one line, for orbitd's end-of-run report.
  std::string summary() const;
  hal::scip::ScipCounters counters() const;
  std::uint64_t published() const noexcept { return published_.load(); }
  bool streaming() const noexcept { return streaming_.load(); }
  std::string last_error() const;

 private:
  void run() noexcept;
  void wait_for_stop(std::int64_t timeout_ns) noexcept;

  ScannerThreadConfig config_;
  std::unique_ptr<hal::scip::ScipDevice> device_;
  std::unique_ptr<Mailbox<hal::RangeReading>> mailbox_;
  int stop_fd_ = -1;
  std::atomic<bool> stop_{false};
  std::atomic<bool> streaming_{false};
  std::atomic<std::uint64_t> published_{0};

  mutable std::mutex mutex_;  // guards the two snapshots below (never taken on the RT thread)
  hal::scip::ScipCounters counters_snapshot_{};
  std::string last_error_;
  std::uint64_t open_failures_ = 0;

  // RT thread only.
  std::uint64_t last_version_ = 0;
  hal::DeviceStatus status_{};

  std::thread thread_;
};

}  // namespace orbit::fw
