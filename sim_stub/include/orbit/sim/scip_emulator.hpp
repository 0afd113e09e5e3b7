// ScipEmulator: a Hokuyo SCIP 2.0 responder (URG-04LX by default) for tests and for orbitd runs
// without the hardware. Bytes in (any chunking), bytes out into a bounded buffer; no I/O of its
// own (ScipPtyServer puts it on a pseudo-terminal). Not real-time code: it allocates at
// construction and for the output buffer's growth up to its bound.
//
// Answers (C-42-03320B §8; statuses per command as the spec's tables give them):
//   VV, PP, II, BM (00; 02 if the laser is already on), QT and RS (00: the stream stops, the laser
//   goes off), GD/GS (00 + data; 01..05 for bad parameters, 10 with the laser off), MD/MS (00 ack,
//   then one "99" block per scan every scan_period of emulator time, the laser switched on;
//   01..07 for bad parameters). Anything else: status "0E" (undefined command).
// Scan values come from a ScanSource: range in mm for each step at the scan's time, 0 = no return.
//
// Fault injection (setters are atomic: safe from another thread while the server thread runs):
//   checksum_every(n): every n-th scan data line carries a wrong checksum (0: off).
//   truncate_every(n): every n-th scan is damaged: odd ones have a data line cut short (its
//     checksum recomputed, so the loss shows as a short block), even ones end the block after
//     half the data lines. 0: off.
//   stream_status_once(code): the next stream block is a status-only block with that code
//     instead of a scan (e.g. "50": the spec's hardware-error range), as a failing unit sends.
//   stall_for(T): no scans for T from the next wake-up, then the stream resumes (commands are
//     still answered: a scanner whose data path hangs).
// Unplugging is the pty server's (it closes the master).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>

#include "orbit/hal/scip/scip_codec.hpp"

namespace orbit::sim {

class ScanSource {
 public:
  virtual ~ScanSource() = default;
  // Called once before the steps of a scan measured at t_ns (e.g. to fetch the laser pose).
  virtual void begin_scan(std::int64_t /*t_ns*/) {}
  // Range in mm of `step` in the scan at t_ns; 0 = no return.
  virtual std::uint32_t range_mm(std::uint32_t step, std::int64_t t_ns) = 0;
};

// A ScanSource from a function.
class FunctionScanSource final : public ScanSource {
 public:
  using Function = std::function<std::uint32_t(std::uint32_t step, std::int64_t t_ns)>;
  explicit FunctionScanSource(Function f) : f_(std::move(f)) {}
  std::uint32_t range_mm(std::uint32_t step, std::int64_t t_ns) override { return f_(step, t_ns); }

 private:
  Function f_;
};

struct ScipEmulatorConfig {
  hal::scip::Parameters params = hal::scip::kUrg04lx;
  std::string model = "URG-04LX(Hokuyo Automatic Co.,Ltd.)";  // PP MODL
  std::string vendor = "Hokuyo Automatic Co.,Ltd.";
  std::string product = "SOKUIKI Sensor URG-04LX";
  std::string firmware = "3.3.00,06/10/04(Sokuiki)";
  std::string protocol = "SCIP 2.0";
  std::string serial = "H0612345";
  std::int64_t scan_period_ns = 100'000'000;  // 600 rpm
  std::size_t output_capacity =
      std::size_t{64} * 1024;  // bytes; a reply that does not fit is dropped
};

struct ScipEmulatorCounters {
  std::uint64_t commands = 0;
  std::uint64_t unknown_commands = 0;
  std::uint64_t scans_sent = 0;
  std::uint64_t checksum_faults = 0;  // data lines sent with a wrong checksum
  std::uint64_t truncations = 0;      // scans sent damaged
  std::uint64_t stalled_scans = 0;    // scans not sent because of a stall
  std::uint64_t error_statuses = 0;   // stream blocks sent as an error status
  std::uint64_t dropped_replies = 0;  // output buffer full
  std::uint64_t bytes_out = 0;
  std::uint64_t last_scan_bytes = 0;  // size of the last scan block
};

// The counters in one line (the emulator programs' --stats), with the pty's unplug/replug counts.
std::string counters_line(const ScipEmulatorCounters& c, std::uint64_t unplugs,
                          std::uint64_t replugs);

// When each scan's last byte left the emulator (for latency measurements).
struct ScanWriteRecord {
  std::uint32_t timestamp_ms = 0;  // the scan's time stamp as sent
  std::uint64_t end_offset = 0;    // bytes_out after its last byte
  std::int64_t written_ns = -1;    // when the write() carrying that byte began; -1: not yet
};

class ScipEmulator {
 public:
  static constexpr std::int64_t kNever = INT64_MAX;
  static constexpr std::size_t kScanLogSize = 1024;

  // `source` must outlive the emulator; nullptr: every step at 0 (no return).
  ScipEmulator(const ScipEmulatorConfig& config, ScanSource* source, std::int64_t start_ns);

  // Bytes from the host. Commands end with LF or CR (a CR LF pair is one end).
  void on_bytes(std::span<const char> bytes, std::int64_t now_ns);
  // Sends the scans due at now_ns.
  void on_time(std::int64_t now_ns);
  // The next time on_time has something to do (kNever: nothing scheduled).
  std::int64_t next_event_ns() const noexcept;

  // Output not yet taken.
  std::span<const char> pending() const noexcept;
  void consume(std::size_t n, std::int64_t now_ns) noexcept;

  // Power cycle: laser off, no stream, input and output cleared.
  void reset() noexcept;

  void set_checksum_every(unsigned n) noexcept { checksum_every_.store(n); }
  void set_truncate_every(unsigned n) noexcept { truncate_every_.store(n); }
  void stall_for(std::int64_t duration_ns) noexcept { stall_request_ns_.store(duration_ns); }
  // code: 0..99, sent as two digits.
  void stream_status_once(int code) noexcept { status_request_.store(code); }

  bool laser_on() const noexcept { return laser_on_; }
  bool streaming() const noexcept { return stream_.active; }
  const ScipEmulatorCounters& counters() const noexcept { return counters_; }
  const ScipEmulatorConfig& config() const noexcept { return config_; }
  // The last min(n, kScanLogSize) scans' write records, oldest first in ring order.
  const std::array<ScanWriteRecord, kScanLogSize>& scan_log() const noexcept { return scan_log_; }
  std::uint64_t scan_log_count() const noexcept { return scan_log_count_; }

  // The sensor time stamp (ms since start, 24 bits) at now_ns.
  std::uint32_t timestamp_ms(std::int64_t now_ns) const noexcept;

 private:
  struct Stream {
    bool active = false;
    bool three_char = true;  // MD (3 characters per value) or MS (2)
    std::uint32_t start = 0;
    std::uint32_t end = 0;
    std::uint32_t cluster = 1;
    std::uint32_t interval = 0;   // scans skipped between transmitted ones
    std::uint32_t remaining = 0;  // 0 with `forever`
    bool forever = true;
    std::string echo_head;  // "MDsssseeeecci" (the scans field is appended per block)
    std::string echo_tail;  // ";string" part of the command, if any
    std::int64_t next_ns = 0;
    std::uint32_t skip = 0;
  };

  void handle_command(std::string_view line, std::int64_t now_ns);
  void reply_status(std::string_view echo, std::string_view status);
  void reply_key_values(std::string_view echo,
                        std::initializer_list<std::pair<std::string_view, std::string>> kv);
  void handle_scan_command(std::string_view line, std::int64_t now_ns);
  // Appends one scan block to `out` (echo, status, time stamp, data).
  void append_scan(std::string& out, std::string_view echo, std::string_view status,
                   std::uint32_t start, std::uint32_t end, std::uint32_t cluster, bool three_char,
                   std::int64_t t_ns, bool faults);
  void emit(const std::string& block);
  void apply_requests(std::int64_t now_ns) noexcept;

  ScipEmulatorConfig config_;
  ScanSource* source_;
  std::int64_t start_ns_;
  std::string line_;
  bool line_overflow_ = false;
  bool last_was_cr_ = false;
  std::string out_;
  std::size_t out_head_ = 0;
  bool laser_on_ = false;
  Stream stream_{};
  std::int64_t stall_until_ns_ = 0;
  std::uint64_t data_lines_ = 0;
  std::uint64_t scans_built_ = 0;
  ScipEmulatorCounters counters_{};
  std::array<ScanWriteRecord, kScanLogSize> scan_log_{};
  std::uint64_t scan_log_count_ = 0;
  std::uint64_t consumed_ = 0;

  std::atomic<unsigned> checksum_every_{0};
  std::atomic<unsigned> truncate_every_{0};
  std::atomic<std::int64_t> stall_request_ns_{0};
  std::atomic<int> status_request_{-1};
};

}  // namespace orbit::sim
