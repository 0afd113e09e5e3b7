// The telemetry thread (non-RT): drains the RT thread's record ring into the CSV run log. It is
// the ring's only consumer. A slow disk only fills the ring, and a full ring drops records and
// counts them on the RT side (TelemetryRing::dropped()); the RT thread never waits for this one.
#pragma once

#include <atomic>
#include <cstdint>
#include <fstream>
#include <functional>
#include <string>
#include <thread>

#include "orbit/fw/cycle.hpp"
#include "orbit/fw/run_log.hpp"

namespace orbit::fw {

class TelemetryWriter {
 public:
  // truth(record): the obstacle distance column (a simulator's ground truth), or NaN. Called on
  // the telemetry thread: it must not touch state the RT thread writes.
  using Truth = std::function<double(const CycleRecord&)>;

  // Opens (truncates) path and writes the header; throws ConfigError if it cannot.
  TelemetryWriter(TelemetryRing& ring, const std::string& path, const RunLogContext& context,
                  Truth truth);
  ~TelemetryWriter();  // stop()
  TelemetryWriter(const TelemetryWriter&) = delete;
  TelemetryWriter& operator=(const TelemetryWriter&) = delete;

  void start();
  // Drains what is left, flushes the file and joins the thread. Idempotent.
  void stop();
  std::int64_t rows() const noexcept { return rows_.load(std::memory_order_relaxed); }

 private:
  void run();
  std::int64_t drain();

  TelemetryRing& ring_;
  std::ofstream file_;
  std::string path_;
  RunLogContext context_;
  Truth truth_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::int64_t> rows_{0};
  CycleRecord record_;  // the one being written (big: not on the thread's stack)
};

}  // namespace orbit::fw
