// ScipDevice: the synchronous SCIP 2.0 driver of the base laser scanner (URG-04LX).
//
// open() runs the start-up sequence, each step with its own deadline:
//   QT (stops a stream a previous process left running) and drains until QT's reply,
//   VV (vendor, product, firmware, protocol, serial), PP (scan parameters, checked for sanity),
//   BM (laser on), MD over [AMIN, AMAX], cluster 1, interval 0, scans 0 (until QT).
// poll(deadline) then waits for the stream and returns with each complete scan as a
// hal::RangeReading. Not real-time itself (it blocks in ppoll up to its deadline) but bounded and
// allocation-free after open(): every buffer is a member, sized at compile time.
//
// Faults it handles inside poll():
//  - unplug: read() returns 0, EIO or ENXIO, or ppoll reports POLLHUP/POLLERR/POLLNVAL: the fd
//    is closed, poll() returns kUnplugged; the owner calls open() again later.
//  - stall: no complete scan for config.stall_timeout_ns: QT + MD are re-sent (counted); the
//    timer restarts, so a dead scanner gets one restart per stall_timeout.
//  - an error status (MD answered with anything but 00 / 99): counted, then the same restart.
//  - corrupt data: the parser rejects the block (counted per ErrorKind) and resynchronises at the
//    next empty line; a scan with the wrong number of steps is counted and dropped.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "orbit/hal/range_sensor.hpp"
#include "orbit/hal/scip/scip_codec.hpp"
#include "orbit/hal/scip/scip_parser.hpp"
#include "orbit/hal/scip/scip_scan.hpp"
#include "orbit/hal/unique_fd.hpp"

namespace orbit::hal::scip {

struct ScipDeviceConfig {
  std::int64_t step_timeout_ns = 1'000'000'000;  // each start-up step (QT, VV, PP, BM, MD)
  std::int64_t stall_timeout_ns = 500'000'000;   // no complete scan for this long: restart
};

// The VV reply's fields (truncated to the array size, NUL-terminated).
struct VersionInfo {
  std::array<char, 64> vendor{};    // VEND
  std::array<char, 64> product{};   // PROD
  std::array<char, 64> firmware{};  // FIRM
  std::array<char, 64> protocol{};  // PROT
  std::array<char, 32> serial{};    // SERI
};

struct ScipCounters {
  std::uint64_t scans = 0;                        // complete scans delivered by poll()
  std::uint64_t parser_errors[kErrorKinds] = {};  // the parser's rejections, per ErrorKind
  std::uint64_t bad_status = 0;        // a status the spec calls an error (MD not 00/99, ...)
  std::uint64_t wrong_step_count = 0;  // a scan whose value count is not AMAX - AMIN + 1
  std::uint64_t superseded = 0;        // scans overwritten by a newer one in the same read
  std::uint64_t stalls = 0;            // stall_timeout expired without a scan
  std::uint64_t restarts = 0;          // QT + MD re-sent (after a stall or a bad status)
  std::uint64_t unplugs = 0;           // the device went away under an open fd
  std::uint64_t opens = 0;             // successful start-ups
  std::uint64_t open_failures = 0;     // failed start-ups
  std::uint64_t bytes_read = 0;
  std::uint64_t write_failures = 0;  // a command could not be written completely
};

enum class PollResult : std::uint8_t {
  kScan,       // reading() holds a new scan
  kTimeout,    // the deadline passed without a complete scan
  kUnplugged,  // the device is gone; the fd is closed (is_open() is false)
  kWoken,      // the wake fd became readable (the owner wants to stop)
  kNotOpen,    // poll() without a successful open()
};

enum class OpenStep : std::uint8_t { kSerial, kQT, kVV, kPP, kBM, kMD, kDone };

struct OpenResult {
  bool ok = false;
  OpenStep failed_step = OpenStep::kDone;
  bool device_missing = false;      // the serial open failed with "no such device"
  std::array<char, 320> message{};  // NUL-terminated
};

const char* to_string(OpenStep step) noexcept;

class ScipDevice {
 public:
  static constexpr std::size_t kReadChunk = 4096;

  explicit ScipDevice(const ScipDeviceConfig& config = {}) noexcept;
  ~ScipDevice();
  ScipDevice(const ScipDevice&) = delete;
  ScipDevice& operator=(const ScipDevice&) = delete;

  // Opens `path` (scip::open_serial) and runs the start-up sequence. On failure the fd is closed
  // and the message says which step failed and why.
  OpenResult open(const char* path) noexcept;
  // Sends QT (best effort, non-blocking) and closes the fd.
  void close() noexcept;
  bool is_open() const noexcept { return fd_.has_value(); }

  // An fd (an eventfd or a pipe's read end, owned by the caller) that makes poll() and the
  // start-up steps return early when it becomes readable. -1: none.
  void set_wake_fd(int fd) noexcept { wake_fd_ = fd; }

  // Waits until a complete scan arrived or CLOCK_MONOTONIC reaches deadline_ns.
  PollResult poll(std::int64_t deadline_ns) noexcept;

  // The newest scan. Rays: azimuth = bearing of the step, elevation 0, range in m, valid.
  // min/max_range from PP's DMIN/DMAX. stamp_ns: CLOCK_MONOTONIC when the read() that delivered
  // the block's final empty line returned. Why that instant: the scanner's own time stamp is a
  // free-running 24-bit millisecond counter with no relation to the host clock, while the end of
  // the block is the first moment the whole scan is known on the host. The measurement is older
  // by the scan's transfer time (~2.1 kB: well under 1 ms on USB-ACM) plus up to one revolution
  // (100 ms at 600 rpm); that offset is nearly constant, so the consumer's staleness checks
  // (which compare stamps with the cycle's time) see the age the data really has on the host.
  const RangeReading& reading() const noexcept { return reading_; }
  std::uint32_t last_sensor_timestamp_ms() const noexcept { return last_timestamp_ms_; }

  const ScipCounters& counters() const noexcept { return counters_; }
  const VersionInfo& version() const noexcept { return version_; }
  const Parameters& parameters() const noexcept { return params_; }
  const ScipDeviceConfig& config() const noexcept { return config_; }

 private:
  enum class Wait : std::uint8_t { kOk, kTimeout, kUnplugged, kWoken };

  // Writes all of bytes before the deadline.
  bool write_all(const char* bytes, std::size_t length, std::int64_t deadline_ns) noexcept;
  // Sends a command and reads until the end of the reply block whose echo starts with the
  // command's first two characters; *status gets its status (-1 if none or malformed).
  Wait transact(const char* command, std::size_t length, std::int64_t deadline_ns,
                int* status) noexcept;
  // One ppoll + read of at most kReadChunk bytes into rx_; *n gets the count.
  Wait read_some(std::int64_t deadline_ns, std::size_t* n) noexcept;
  void on_event(const Event& e, std::int64_t now_ns) noexcept;
  void restart(std::int64_t now_ns) noexcept;
  void fail_open(OpenResult* r, OpenStep step, const char* why) noexcept;
  bool parameters_sane(const Parameters& p, const char** why) const noexcept;

  int fd() const noexcept { return fd_.has_value() ? fd_->get() : -1; }

  ScipDeviceConfig config_;
  std::optional<UniqueFd> fd_;  // emplace/reset: UniqueFd is neither movable nor resettable
  int wake_fd_ = -1;
  Parser parser_{};
  std::array<char, kReadChunk> rx_{};
  std::array<char, 32> md_command_{};
  std::size_t md_length_ = 0;
  Parameters params_{};
  VersionInfo version_{};
  RangeScan scan_{};
  RangeReading reading_{};
  std::uint32_t last_timestamp_ms_ = 0;
  ScipCounters counters_{};
  KeyValueTable kv_{};  // the key:value lines of the last VV/PP reply

  // Per-poll state set by on_event.
  bool scan_ready_ = false;
  bool restart_wanted_ = false;
  bool md_echo_ = false;  // the current block is an MD block
  std::int64_t last_scan_ns_ = 0;

  // transact() state.
  bool in_transaction_ = false;
  std::array<char, 2> expect_{};
  bool block_matches_ = false;
  bool block_done_ = false;
  int block_status_ = -1;
};

}  // namespace orbit::hal::scip
