// SCIP 2.0 responder (see scip_emulator.hpp).
#include "orbit/sim/scip_emulator.hpp"

#include <algorithm>
#include <utility>

namespace orbit::sim {

namespace scip = hal::scip;

namespace {

// "KEY:value;s" / status / data line with its checksum and LF.
void put_line(std::string& out, std::string_view data) {
  out.append(data);
  out.push_back(scip::checksum(data));
  out.push_back('\n');
}

bool parse_digits(std::string_view s, std::size_t pos, std::size_t n, std::uint32_t* v) {
  if (pos + n > s.size()) {
    return false;
  }
  std::uint32_t x = 0;
  for (std::size_t i = pos; i < pos + n; ++i) {
    if (s[i] < '0' || s[i] > '9') {
      return false;
    }
    x = x * 10 + static_cast<std::uint32_t>(s[i] - '0');
  }
  *v = x;
  return true;
}

std::string encoded(std::uint32_t value, std::size_t width) {
  std::array<char, 4> c{};
  const std::uint32_t max = width >= 4 ? (1u << 24) - 1 : (1u << (6 * width)) - 1;
  scip::encode(std::min(value, max), width, c);
  return std::string(c.data(), width);
}

}  // namespace

ScipEmulator::ScipEmulator(const ScipEmulatorConfig& config, ScanSource* source,
                           std::int64_t start_ns)
    : config_(config), source_(source), start_ns_(start_ns) {
  out_.reserve(config_.output_capacity);
}

std::uint32_t ScipEmulator::timestamp_ms(std::int64_t now_ns) const noexcept {
  const std::int64_t ms = (now_ns - start_ns_) / 1'000'000;
  return static_cast<std::uint32_t>(ms < 0 ? 0 : ms) & 0xFFFFFFu;
}

void ScipEmulator::reset() noexcept {
  laser_on_ = false;
  stream_ = Stream{};
  line_.clear();
  line_overflow_ = false;
  last_was_cr_ = false;
  out_.clear();
  out_head_ = 0;
  consumed_ = counters_.bytes_out;  // nothing pending any more
}

std::span<const char> ScipEmulator::pending() const noexcept {
  return {out_.data() + out_head_, out_.size() - out_head_};
}

void ScipEmulator::consume(std::size_t n, std::int64_t now_ns) noexcept {
  n = std::min(n, out_.size() - out_head_);
  out_head_ += n;
  consumed_ += n;
  if (out_head_ == out_.size()) {
    out_.clear();
    out_head_ = 0;
  }
  // Stamp the scans whose last byte has now been written (newest first, stop at a stamped one).
  const std::uint64_t logged = std::min<std::uint64_t>(scan_log_count_, kScanLogSize);
  for (std::uint64_t k = 0; k < logged; ++k) {
    ScanWriteRecord& r = scan_log_[(scan_log_count_ - 1 - k) % kScanLogSize];
    if (r.written_ns >= 0) {
      break;
    }
    if (r.end_offset <= consumed_) {
      r.written_ns = now_ns;
    }
  }
}

void ScipEmulator::emit(const std::string& block) {
  if (out_.size() - out_head_ + block.size() > config_.output_capacity) {
    ++counters_.dropped_replies;
    return;
  }
  if (out_head_ > 0 && out_head_ * 2 > out_.size()) {
    out_.erase(0, out_head_);
    out_head_ = 0;
  }
  out_.append(block);
  counters_.bytes_out += block.size();
}

void ScipEmulator::on_bytes(std::span<const char> bytes, std::int64_t now_ns) {
  apply_requests(now_ns);
  for (char c : bytes) {
    if (c == '\n' || c == '\r') {
      const bool crlf = c == '\n' && last_was_cr_;
      last_was_cr_ = c == '\r';
      if (crlf) {
        continue;
      }
      if (line_overflow_) {
        ++counters_.unknown_commands;
      } else if (!line_.empty()) {
        handle_command(line_, now_ns);
      }
      line_.clear();
      line_overflow_ = false;
      continue;
    }
    last_was_cr_ = false;
    if (line_.size() < 64) {
      line_.push_back(c);
    } else {
      line_overflow_ = true;
    }
  }
  on_time(now_ns);
}

void ScipEmulator::reply_status(std::string_view echo, std::string_view status) {
  std::string block;
  block.append(echo);
  block.push_back('\n');
  put_line(block, status);
  block.push_back('\n');
  emit(block);
}

void ScipEmulator::reply_key_values(
    std::string_view echo, std::initializer_list<std::pair<std::string_view, std::string>> kv) {
  std::string block;
  block.append(echo);
  block.push_back('\n');
  put_line(block, "00");
  for (const auto& [key, value] : kv) {
    std::string data(key);
    data.push_back(':');
    data.append(value);
    block.append(data);
    block.push_back(';');
    block.push_back(scip::checksum(data));  // the ';' is not summed (C-42-03320B §8)
    block.push_back('\n');
  }
  block.push_back('\n');
  emit(block);
}

void ScipEmulator::handle_command(std::string_view line, std::int64_t now_ns) {
  ++counters_.commands;
  const std::string_view name = line.substr(0, std::min<std::size_t>(2, line.size()));
  const auto& p = config_.params;
  if (line == "VV") {
    reply_key_values(line, {{"VEND", config_.vendor},
                            {"PROD", config_.product},
                            {"FIRM", config_.firmware},
                            {"PROT", config_.protocol},
                            {"SERI", config_.serial}});
  } else if (line == "PP") {
    reply_key_values(line, {{"MODL", config_.model},
                            {"DMIN", std::to_string(p.dmin_mm)},
                            {"DMAX", std::to_string(p.dmax_mm)},
                            {"ARES", std::to_string(p.ares)},
                            {"AMIN", std::to_string(p.amin)},
                            {"AMAX", std::to_string(p.amax)},
                            {"AFRT", std::to_string(p.afrt)},
                            {"SCAN", std::to_string(p.scan_rpm)}});
  } else if (line == "II") {
    reply_key_values(line, {{"MODL", config_.model},
                            {"LASR", laser_on_ ? "ON" : "OFF"},
                            {"SCSP", "Initial(" + std::to_string(p.scan_rpm) + "[rpm])"},
                            {"MESM", stream_.active ? "Measuring by MD" : "Idle"},
                            {"SBPS", "USB only"},
                            {"TIME", encoded(timestamp_ms(now_ns), 4)},
                            {"STAT", "Sensor works well."}});
  } else if (line == "BM") {
    reply_status(line, laser_on_ ? "02" : "00");
    laser_on_ = true;
  } else if (line == "QT" || line == "RS") {
    stream_.active = false;
    laser_on_ = false;
    reply_status(line, "00");
  } else if (name == "GD" || name == "GS" || name == "MD" || name == "MS") {
    handle_scan_command(line, now_ns);
  } else {
    ++counters_.unknown_commands;
    reply_status(line, "0E");  // undefined command
  }
}

void ScipEmulator::handle_scan_command(std::string_view line, std::int64_t now_ns) {
  const bool continuous = line[0] == 'M';
  const bool three_char = line[1] == 'D';
  const std::size_t semicolon = line.find(';');
  const std::string_view params = line.substr(0, semicolon);
  const std::size_t expected_length = continuous ? 15 : 12;
  std::uint32_t start = 0;
  std::uint32_t end = 0;
  std::uint32_t cluster = 0;
  std::uint32_t interval = 0;
  std::uint32_t scans = 0;
  const char* status = nullptr;
  if (params.size() != expected_length) {
    status = "0C";  // insufficient / too many parameters
  } else if (!parse_digits(params, 2, 4, &start)) {
    status = "01";
  } else if (!parse_digits(params, 6, 4, &end)) {
    status = "02";
  } else if (!parse_digits(params, 10, 2, &cluster)) {
    status = "03";
  } else if (end > config_.params.amax || start < config_.params.amin) {
    status = "04";
  } else if (end < start) {
    status = "05";
  } else if (continuous && !parse_digits(params, 12, 1, &interval)) {
    status = "06";
  } else if (continuous && !parse_digits(params, 13, 2, &scans)) {
    status = "07";
  } else if (!continuous && !laser_on_) {
    status = "10";  // GD/GS need BM first
  }
  if (status != nullptr) {
    reply_status(line, status);
    return;
  }
  cluster = cluster == 0 ? 1 : cluster;
  if (!continuous) {
    std::string block;
    append_scan(block, line, "00", start, end, cluster, three_char, now_ns, false);
    emit(block);
    return;
  }
  reply_status(line, "00");
  laser_on_ = true;
  stream_.active = true;
  stream_.three_char = three_char;
  stream_.start = start;
  stream_.end = end;
  stream_.cluster = cluster;
  stream_.interval = interval;
  stream_.forever = scans == 0;
  stream_.remaining = scans;
  stream_.echo_head = std::string(params.substr(0, 13));
  stream_.echo_tail =
      semicolon == std::string_view::npos ? std::string() : std::string(line.substr(semicolon));
  stream_.next_ns = now_ns + config_.scan_period_ns;
  stream_.skip = 0;
}

void ScipEmulator::append_scan(std::string& out, std::string_view echo, std::string_view status,
                               std::uint32_t start, std::uint32_t end, std::uint32_t cluster,
                               bool three_char, std::int64_t t_ns, bool faults) {
  const std::size_t start_size = out.size();
  out.append(echo);
  out.push_back('\n');
  put_line(out, status);
  put_line(out, encoded(timestamp_ms(t_ns), 4));
  if (source_ != nullptr) {
    source_->begin_scan(t_ns);
  }
  const std::size_t width = three_char ? 3 : 2;
  std::string data;
  data.reserve(static_cast<std::size_t>(end - start + 1) * width);
  for (std::uint32_t s = start; s <= end; s += cluster) {
    std::uint32_t v = UINT32_MAX;
    for (std::uint32_t k = s; k < s + cluster && k <= end; ++k) {
      v = std::min(v, source_ != nullptr ? source_->range_mm(k, t_ns) : 0u);
    }
    data.append(encoded(v, width));
  }
  // Damage this scan? (only stream scans: faults == true)
  const unsigned truncate_n = faults ? truncate_every_.load() : 0;
  const unsigned checksum_n = faults ? checksum_every_.load() : 0;
  ++scans_built_;
  const bool damage = truncate_n != 0 && scans_built_ % truncate_n == 0;
  const std::size_t lines =
      (data.size() + scip::kMaxDataCharsPerLine - 1) / scip::kMaxDataCharsPerLine;
  const bool cut_line = damage && counters_.truncations % 2 == 0;
  const bool end_early = damage && !cut_line;
  if (damage) {
    ++counters_.truncations;
  }
  for (std::size_t i = 0; i < lines; ++i) {
    if (end_early && i == lines / 2) {
      break;
    }
    std::string_view chunk =
        std::string_view(data).substr(i * scip::kMaxDataCharsPerLine, scip::kMaxDataCharsPerLine);
    if (cut_line && i == lines / 2) {
      chunk = chunk.substr(0, chunk.size() / 2);
    }
    out.append(chunk);
    char sum = scip::checksum(chunk);
    if (faults) {
      ++data_lines_;
      if (checksum_n != 0 && data_lines_ % checksum_n == 0) {
        sum = static_cast<char>(0x30 + ((sum - 0x30 + 1) & 0x3F));
        ++counters_.checksum_faults;
      }
    }
    out.push_back(sum);
    out.push_back('\n');
  }
  out.push_back('\n');
  counters_.last_scan_bytes = out.size() - start_size;
}

void ScipEmulator::apply_requests(std::int64_t now_ns) noexcept {
  const std::int64_t stall = stall_request_ns_.exchange(0);
  if (stall > 0) {
    stall_until_ns_ = now_ns + stall;
  }
}

std::int64_t ScipEmulator::next_event_ns() const noexcept {
  return stream_.active ? stream_.next_ns : kNever;
}

void ScipEmulator::on_time(std::int64_t now_ns) {
  apply_requests(now_ns);
  // Bounded: at most a few scans per call; a long gap (a paused process) skips ahead.
  for (int n = 0; n < 4 && stream_.active && stream_.next_ns <= now_ns; ++n) {
    const std::int64_t t = stream_.next_ns;
    stream_.next_ns += config_.scan_period_ns;
    if (now_ns - stream_.next_ns > 4 * config_.scan_period_ns) {
      stream_.next_ns = now_ns + config_.scan_period_ns;
    }
    if (stream_.skip > 0) {
      --stream_.skip;
      continue;
    }
    stream_.skip = stream_.interval;
    if (t < stall_until_ns_) {
      ++counters_.stalled_scans;
      continue;
    }
    if (!stream_.forever) {
      --stream_.remaining;
    }
    std::array<char, 3> remaining{};
    remaining[0] = static_cast<char>('0' + stream_.remaining / 10 % 10);
    remaining[1] = static_cast<char>('0' + stream_.remaining % 10);
    std::string echo = stream_.echo_head + std::string(remaining.data(), 2) + stream_.echo_tail;
    std::string block;
    const int code = status_request_.exchange(-1);
    if (code >= 0 && code <= 99) {
      const char status[2] = {static_cast<char>('0' + code / 10),
                              static_cast<char>('0' + code % 10)};
      block = echo + "\n";
      put_line(block, std::string_view(status, 2));
      block.push_back('\n');
      ++counters_.error_statuses;
      emit(block);
      continue;
    }
    append_scan(block, echo, "99", stream_.start, stream_.end, stream_.cluster, stream_.three_char,
                t, true);
    const std::uint64_t before = counters_.dropped_replies;
    emit(block);
    if (counters_.dropped_replies == before) {
      ++counters_.scans_sent;
      ScanWriteRecord& r = scan_log_[scan_log_count_ % kScanLogSize];
      r.timestamp_ms = timestamp_ms(t);
      r.end_offset = counters_.bytes_out;
      r.written_ns = -1;
      ++scan_log_count_;
    }
    if (!stream_.forever && stream_.remaining == 0) {
      stream_.active = false;
    }
  }
}

std::string counters_line(const ScipEmulatorCounters& c, std::uint64_t unplugs,
                          std::uint64_t replugs) {
  auto n = [](std::uint64_t v) { return std::to_string(v); };
  return "commands " + n(c.commands) + " unknown " + n(c.unknown_commands) + " scans " +
         n(c.scans_sent) + " bytes/scan " + n(c.last_scan_bytes) + " checksum_faults " +
         n(c.checksum_faults) + " truncations " + n(c.truncations) + " stalled " +
         n(c.stalled_scans) + " dropped_replies " + n(c.dropped_replies) + " unplugs " +
         n(unplugs) + " replugs " + n(replugs);
}

}  // namespace orbit::sim
