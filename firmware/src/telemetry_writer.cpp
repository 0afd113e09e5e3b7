#include "orbit/fw/telemetry_writer.hpp"

#include <pthread.h>

#include <chrono>
#include <limits>

#include "orbit/fw/config_error.hpp"

namespace orbit::fw {

namespace {

// How often the thread wakes to drain the ring: at 250 Hz that is 5 records per wake-up, far
// from the ring's 1024.
constexpr std::chrono::milliseconds kDrainInterval{20};

}  // namespace

TelemetryWriter::TelemetryWriter(TelemetryRing& ring, const std::string& path,
                                 const RunLogContext& context, Truth truth)
    : ring_(ring), file_(path), path_(path), context_(context), truth_(std::move(truth)) {
  if (!file_) {
    throw ConfigError(path + ": cannot write the log");
  }
  file_.precision(9);
  write_run_log_header(file_);
}

TelemetryWriter::~TelemetryWriter() {
  stop();
}

void TelemetryWriter::start() {
  thread_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "orbitd-telem");
    run();
  });
}

void TelemetryWriter::stop() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) {
    thread_.join();
  }
  drain();
  file_.flush();
}

std::int64_t TelemetryWriter::drain() {
  std::int64_t n = 0;
  while (ring_.try_pop(record_)) {
    const double truth = truth_ ? truth_(record_) : std::numeric_limits<double>::quiet_NaN();
    write_run_log_row(file_, record_, context_, truth);
    ++n;
  }
  rows_.fetch_add(n, std::memory_order_relaxed);
  return n;
}

void TelemetryWriter::run() {
  while (!stop_.load(std::memory_order_acquire)) {
    drain();
    std::this_thread::sleep_for(kDrainInterval);
  }
}

}  // namespace orbit::fw
