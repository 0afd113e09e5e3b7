// The timing report: system description, JSON (layout documented in timing_report.hpp) and the
// terminal summary. Runs after the RT thread is joined, so it may allocate.
#include "orbit/fw/timing_report.hpp"

#include <sys/utsname.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string_view>
#include <vector>

namespace orbit::fw {
namespace {

// First line of a small /sys or /proc file, without trailing whitespace; false if unreadable.
bool read_line(const char* path, std::string& out) {
  std::ifstream in(path);
  if (!in) {
    return false;
  }
  std::string line;
  if (!std::getline(in, line) && line.empty()) {
    return false;
  }
  while (!line.empty() && (line.back() == ' ' || line.back() == '\t' || line.back() == '\r' ||
                           line.back() == '\n')) {
    line.pop_back();
  }
  out = line;
  return true;
}

std::string read_line_or(const char* path, const char* fallback) {
  std::string s;
  return read_line(path, s) ? s : std::string(fallback);
}

std::vector<std::string> split_words(const std::string& s) {
  std::vector<std::string> words;
  std::istringstream in(s);
  std::string w;
  while (in >> w) {
    words.push_back(w);
  }
  return words;
}

// Exact microseconds with 3 decimals from integer nanoseconds.
std::string us_text(std::int64_t ns) {
  const bool negative = ns < 0;
  const std::uint64_t mag =
      negative ? ~static_cast<std::uint64_t>(ns) + 1U : static_cast<std::uint64_t>(ns);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%s%llu.%03llu", negative ? "-" : "",
                static_cast<unsigned long long>(mag / 1000U),
                static_cast<unsigned long long>(mag % 1000U));
  return buf;
}

std::string fixed_text(double v, int decimals) {
  if (!std::isfinite(v)) {
    return "null";
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// Length of the valid UTF-8 sequence at s[i], or 0 if it is not valid (overlong forms, surrogates
// and code points above U+10FFFF are invalid).
std::size_t utf8_sequence_length(std::string_view s, std::size_t i) {
  const auto b0 = static_cast<unsigned char>(s[i]);
  std::size_t n = 0;
  std::uint32_t cp = 0;
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    n = 2;
    cp = b0 & 0x1FU;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    n = 3;
    cp = b0 & 0x0FU;
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    n = 4;
    cp = b0 & 0x07U;
  } else {
    return 0;
  }
  if (i + n > s.size()) {
    return 0;
  }
  for (std::size_t k = 1; k < n; ++k) {
    const auto b = static_cast<unsigned char>(s[i + k]);
    if ((b & 0xC0U) != 0x80U) {
      return 0;
    }
    cp = (cp << 6) | (b & 0x3FU);
  }
  const bool overlong = (n == 3 && cp < 0x800) || (n == 4 && cp < 0x10000);
  const bool surrogate = cp >= 0xD800 && cp <= 0xDFFF;
  if (overlong || surrogate || cp > 0x10FFFF) {
    return 0;
  }
  return n;
}

// A JSON string literal. Control characters are escaped; bytes that are not valid UTF-8 (a command
// line may hold anything) become U+FFFD, so the report always parses.
std::string json_string(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  out += '"';
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      switch (c) {
        case '"':
          out += "\\\"";
          break;
        case '\\':
          out += "\\\\";
          break;
        case '\n':
          out += "\\n";
          break;
        case '\r':
          out += "\\r";
          break;
        case '\t':
          out += "\\t";
          break;
        case '\b':
          out += "\\b";
          break;
        case '\f':
          out += "\\f";
          break;
        default:
          if (c < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
            out += buf;
          } else {
            out += static_cast<char>(c);
          }
      }
      ++i;
      continue;
    }
    const std::size_t n = utf8_sequence_length(s, i);
    if (n == 0) {
      out += "\\ufffd";
      ++i;
    } else {
      out.append(s.substr(i, n));
      i += n;
    }
  }
  out += '"';
  return out;
}

std::string int_text(std::int64_t v) {
  return std::to_string(v);
}

// Writes pretty-printed JSON: one member per line, two spaces per level. Values arrive as JSON
// text (numbers, null, string literals) so every formatting decision lives in the helpers above.
class JsonWriter {
 public:
  explicit JsonWriter(std::ostream& os) : os_(os) {}

  void open(const char* key, char bracket) {
    member_prefix(key);
    os_ << bracket;
    first_.push_back(true);
  }
  void close(char bracket) {
    const bool empty = first_.back();
    first_.pop_back();
    if (!empty) {
      os_ << '\n' << std::string(2 * first_.size(), ' ');
    }
    os_ << bracket;
  }
  void field(const char* key, const std::string& json_value) {
    member_prefix(key);
    os_ << json_value;
  }
  // An array element written on one line, e.g. {"lo_us": 1.024, …}.
  void element(const std::string& json_value) { field(nullptr, json_value); }

 private:
  void member_prefix(const char* key) {
    if (!first_.empty()) {
      if (!first_.back()) {
        os_ << ',';
      }
      first_.back() = false;
      os_ << '\n' << std::string(2 * first_.size(), ' ');
    }
    if (key != nullptr) {
      os_ << json_string(key) << ": ";
    }
  }

  std::ostream& os_;
  std::vector<bool> first_;
};

// The percentile block shared by every duration statistic; null values when empty.
void write_distribution(JsonWriter& w, const LatencyHistogram& h) {
  const bool empty = h.count() == 0;
  auto q = [&](double p) { return empty ? std::string("null") : us_text(h.percentile(p)); };
  w.field("samples", int_text(h.count()));
  w.field("min", empty ? "null" : us_text(h.min()));
  w.field("p50", q(50.0));
  w.field("p90", q(90.0));
  w.field("p99", q(99.0));
  w.field("p99_9", q(99.9));
  w.field("max", empty ? "null" : us_text(h.max()));
  w.field("mean", empty ? "null" : fixed_text(h.mean_ns() / 1000.0, 3));
}

void write_log2_histogram(JsonWriter& w, const LatencyHistogram& h) {
  w.open("histogram_log2", '[');
  for (int k = 0; k < LatencyHistogram::kLog2Buckets; ++k) {
    const std::int64_t n = h.count_in_log2_bucket(k);
    if (n == 0) {
      continue;
    }
    const std::int64_t lo = k == 0 ? 0 : std::int64_t{1} << k;
    const std::int64_t hi = std::int64_t{2} << k;
    w.element("{\"lo_us\": " + us_text(lo) + ", \"hi_us\": " + us_text(hi) +
              ", \"count\": " + int_text(n) + "}");
  }
  if (h.saturated() > 0) {
    w.element("{\"lo_us\": " + us_text(std::int64_t{1} << LatencyHistogram::kMaxLog2) +
              ", \"hi_us\": null, \"count\": " + int_text(h.saturated()) + "}");
  }
  w.close(']');
}

std::string cycle_or_null(std::int64_t cycle) {
  return cycle < 0 ? "null" : int_text(cycle);
}

// Summary number: microseconds with one decimal, "n/a" without samples.
std::string us1(std::int64_t ns) {
  return fixed_text(static_cast<double>(ns) / 1000.0, 1);
}
std::string q1(const LatencyHistogram& h, double p) {
  return h.count() == 0 ? std::string("n/a") : us1(h.percentile(p));
}
std::string max1(const LatencyHistogram& h) {
  return h.count() == 0 ? std::string("n/a") : us1(h.max());
}
std::string min1(const LatencyHistogram& h) {
  return h.count() == 0 ? std::string("n/a") : us1(h.min());
}

bool is_realtime_policy(const std::string& policy) {
  return policy.rfind("SCHED_FIFO", 0) == 0 || policy.rfind("SCHED_RR", 0) == 0;
}

}  // namespace

std::string preemption_model_of(const std::string& uname_version, const std::string& realtime,
                                const std::string& sched_preempt) {
  const std::vector<std::string> words = split_words(uname_version);
  bool rt = split_words(realtime) == std::vector<std::string>{"1"};
  bool dynamic = false;
  bool preempt = false;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (words[i] == "PREEMPT_RT" ||
        (words[i] == "PREEMPT" && i + 1 < words.size() && words[i + 1] == "RT")) {
      rt = true;
    } else if (words[i] == "PREEMPT_DYNAMIC") {
      dynamic = true;
    } else if (words[i] == "PREEMPT") {
      preempt = true;
    }
  }
  if (rt) {
    return "PREEMPT_RT";
  }
  if (dynamic) {
    // The active mode is the parenthesised word, e.g. "none (voluntary) full".
    for (const std::string& w : split_words(sched_preempt)) {
      if (w.size() > 2 && w.front() == '(' && w.back() == ')') {
        return "PREEMPT_DYNAMIC " + w;
      }
    }
    return "PREEMPT_DYNAMIC";
  }
  return preempt ? "PREEMPT" : "none";
}

std::string utc_timestamp_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string join_command_line(int argc, const char* const* argv) {
  std::string out;
  for (int i = 0; i < argc; ++i) {
    const std::string_view a = argv[i] != nullptr ? argv[i] : "";
    if (i > 0) {
      out += ' ';
    }
    const bool plain = !a.empty() && a.find_first_not_of(
                                         "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                         "0123456789_./=:,+@%-") == std::string_view::npos;
    if (plain) {
      out.append(a);
      continue;
    }
    out += '\'';
    for (const char c : a) {
      if (c == '\'') {
        out += "'\\''";
      } else {
        out += c;
      }
    }
    out += '\'';
  }
  return out;
}

TimingSetup describe_system() {
  TimingSetup s;
  struct utsname u {};
  if (uname(&u) == 0) {
    s.kernel_release = u.release;
    s.kernel_version = u.version;
  } else {
    s.kernel_release = s.kernel_version = "unknown";
  }
  std::string realtime;
  std::string sched_preempt;
  read_line("/sys/kernel/realtime", realtime);
  read_line("/sys/kernel/debug/sched/preempt", sched_preempt);
  s.preemption_model = preemption_model_of(s.kernel_version, realtime, sched_preempt);
  s.clocksource =
      read_line_or("/sys/devices/system/clocksource/clocksource0/current_clocksource", "unknown");
  const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
  s.online_cpus = cpus > 0 ? static_cast<int>(cpus) : 0;
  s.isolated_cpus = read_line_or("/sys/devices/system/cpu/isolated", "");
  std::string runtime;
  std::string period;
  if (read_line("/proc/sys/kernel/sched_rt_runtime_us", runtime) &&
      read_line("/proc/sys/kernel/sched_rt_period_us", period)) {
    s.rt_throttling = runtime + "/" + period;
  } else {
    s.rt_throttling = "unknown";
  }
  const std::vector<std::string> load = split_words(read_line_or("/proc/loadavg", ""));
  s.load_average = load.size() >= 3 ? load[0] + " " + load[1] + " " + load[2] : "unknown";
  s.started_utc = utc_timestamp_now();
  return s;
}

void write_timing_report_json(std::ostream& os, const TimingSetup& setup, const LoopStats& s) {
  JsonWriter w(os);
  w.open(nullptr, '{');
  w.field("format", json_string("orbit-timing-report/1"));

  w.open("setup", '{');
  w.field("kernel_release", json_string(setup.kernel_release));
  w.field("kernel_version", json_string(setup.kernel_version));
  w.field("preemption_model", json_string(setup.preemption_model));
  w.field("clocksource", json_string(setup.clocksource));
  w.field("online_cpus", int_text(setup.online_cpus));
  w.field("isolated_cpus", json_string(setup.isolated_cpus));
  w.field("rt_throttling", json_string(setup.rt_throttling));
  w.field("load_average", json_string(setup.load_average));
  w.field("hal", json_string(setup.hal));
  w.field("policy", json_string(setup.policy));
  w.field("priority", int_text(setup.priority));
  w.field("cpu", setup.cpu < 0 ? "null" : int_text(setup.cpu));
  w.field("memory_locked", setup.memory_locked ? "true" : "false");
  w.field("period_us", fixed_text(setup.period_s * 1e6, 3));
  w.field("duration_s", fixed_text(setup.duration_s, 3));
  w.field("started_utc", json_string(setup.started_utc));
  w.field("command_line", json_string(setup.command_line));
  w.close('}');

  w.field("cycles", int_text(s.cycles));

  w.open("wake_latency_us", '{');
  write_distribution(w, s.wake_latency);
  write_log2_histogram(w, s.wake_latency);
  w.close('}');

  w.open("period_jitter_us", '{');
  write_distribution(w, s.period_jitter);
  const bool intervals = s.period_jitter.count() > 0;
  w.field("interval_min_us", intervals ? us_text(s.interval_min_ns) : "null");
  w.field("interval_max_us", intervals ? us_text(s.interval_max_ns) : "null");
  w.close('}');

  w.open("execution_us", '{');
  for (int i = 0; i < kPhaseCount; ++i) {
    const auto p = static_cast<Phase>(i);
    w.open(to_string(p), '{');
    write_distribution(w, s.phase_hist(p));
    w.close('}');
  }
  w.open("cycle", '{');
  write_distribution(w, s.cycle_exec);
  w.close('}');
  w.close('}');

  w.open("response_us", '{');
  write_distribution(w, s.response);
  w.field("deadline_us", us_text(s.period_ns));
  w.field("worst_cycle", cycle_or_null(s.worst_response_cycle));
  w.close('}');

  w.open("overruns", '{');
  w.field("count", int_text(s.overruns));
  w.field("longest_streak", int_text(s.longest_overrun_streak));
  w.field("skipped_releases", int_text(s.skipped_releases));
  w.field("criterion", json_string("work ended after the next release"));
  w.field("handling", json_string("re-anchored to the next release, no catch-up"));
  w.close('}');

  w.open("rt_thread", '{');
  w.field("minor_faults", int_text(s.minor_faults));
  w.field("major_faults", int_text(s.major_faults));
  w.field("voluntary_switches", int_text(s.voluntary_switches));
  w.field("involuntary_switches", int_text(s.involuntary_switches));
  w.field("allocations", s.rt_allocations < 0 ? "null" : int_text(s.rt_allocations));
  w.close('}');

  w.open("worst", '{');
  w.field("wake_latency_us", s.worst_wake_cycle < 0 ? "null" : us_text(s.worst_wake_latency_ns));
  w.field("cycle", cycle_or_null(s.worst_wake_cycle));
  w.field("response_us", s.worst_response_cycle < 0 ? "null" : us_text(s.worst_response_ns));
  w.field("response_cycle", cycle_or_null(s.worst_response_cycle));
  w.close('}');

  w.close('}');
  os << '\n';
}

std::string timing_summary(const TimingSetup& setup, const LoopStats& s) {
  std::ostringstream o;
  o << "timing run: " << fixed_text(setup.duration_s, 1) << " s, " << s.cycles << " cycles at "
    << fixed_text(static_cast<double>(s.period_ns) / 1e6, 3) << " ms, " << setup.policy;
  if (is_realtime_policy(setup.policy)) {
    o << ' ' << setup.priority;
  }
  if (setup.cpu >= 0) {
    o << " on CPU " << setup.cpu;
  } else {
    o << ", not pinned";
  }
  o << (setup.memory_locked ? ", memory locked" : ", memory NOT locked") << ", kernel "
    << setup.kernel_release << ' ' << setup.preemption_model;
  if (!setup.hal.empty()) {
    o << ", hal " << setup.hal;
  }
  o << '\n';

  const LatencyHistogram& wl = s.wake_latency;
  o << "wake-up latency  min " << min1(wl) << "  p50 " << q1(wl, 50) << "  p99 " << q1(wl, 99)
    << "  p99.9 " << q1(wl, 99.9) << "  max " << max1(wl) << " µs";
  if (s.worst_wake_cycle >= 0) {
    o << " (worst: cycle " << s.worst_wake_cycle << ')';
  }
  o << '\n';

  const LatencyHistogram& pj = s.period_jitter;
  o << "period jitter    p99 " << q1(pj, 99) << "  max " << max1(pj) << " µs";
  if (pj.count() > 0) {
    o << " (interval " << us1(s.interval_min_ns) << " .. " << us1(s.interval_max_ns) << " µs)";
  }
  o << '\n';

  const LatencyHistogram& rs = s.response;
  o << "response         p99 " << q1(rs, 99) << "  max " << max1(rs) << " µs, deadline "
    << us1(s.period_ns) << " µs";
  if (s.worst_response_cycle >= 0) {
    o << " (worst: cycle " << s.worst_response_cycle << ')';
  }
  o << '\n';

  o << "execution        control p99 " << q1(s.phase_hist(Phase::control), 99) << " µs, cycle p99 "
    << q1(s.cycle_exec, 99) << " µs, max " << max1(s.cycle_exec) << " µs\n";
  o << "phase p99 (µs)  ";
  for (int i = 0; i < kPhaseCount; ++i) {
    const auto p = static_cast<Phase>(i);
    o << ' ' << to_string(p) << ' ' << q1(s.phase_hist(p), 99);
  }
  o << '\n';

  o << "overruns         " << s.overruns << " (longest streak " << s.longest_overrun_streak
    << ", skipped releases " << s.skipped_releases << ")\n";
  o << "rt thread        " << s.minor_faults + s.major_faults << " page faults (" << s.major_faults
    << " major), " << s.involuntary_switches << " involuntary context switches, ";
  if (s.rt_allocations < 0) {
    o << "allocations not counted\n";
  } else {
    o << s.rt_allocations << " allocations\n";
  }
  return o.str();
}

}  // namespace orbit::fw
