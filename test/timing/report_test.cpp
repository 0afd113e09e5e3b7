// The timing report: JSON parsed back with a strict parser (json_check.hpp) and compared with the
// synthetic schedule's hand-worked numbers; string escaping; the terminal summary; the system
// description of this machine.
#include <gtest/gtest.h>
#include <sys/utsname.h>

#include <cstdio>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "json_check.hpp"
#include "orbit/fw/timing_report.hpp"
#include "synthetic_schedule.hpp"

namespace {

namespace json = orbit::test::json;
using orbit::fw::LoopStats;
using orbit::fw::TimingSetup;

TimingSetup fixed_setup() {
  TimingSetup s;
  s.kernel_release = "6.1.0-18-amd64";
  s.kernel_version = "#1 SMP PREEMPT_DYNAMIC Debian 6.1.76-1 (2024-02-01)";
  s.preemption_model = "PREEMPT_DYNAMIC";
  s.clocksource = "kvm-clock";
  s.online_cpus = 2;
  s.isolated_cpus = "";
  s.rt_throttling = "950000/1000000";
  s.load_average = "0.10 0.20 0.30";
  s.started_utc = "2026-12-13T15:20:00Z";
  s.hal = "sim";
  s.policy = "SCHED_FIFO";
  s.priority = 80;
  s.cpu = 1;
  s.memory_locked = true;
  s.period_s = 0.001;
  s.duration_s = 0.007;
  s.command_line = "orbitd --hal sim --timing-run 60 --report out.json";
  return s;
}

std::string report_text(const TimingSetup& setup, const LoopStats& s) {
  std::ostringstream os;
  orbit::fw::write_timing_report_json(os, setup, s);
  return os.str();
}

std::unique_ptr<LoopStats> synthetic_stats() {
  auto s = std::make_unique<LoopStats>();
  orbit::test::run_synthetic_schedule(*s);
  return s;
}

// Every number in the document is finite JSON (the parser rejects NaN/Infinity outright) and every
// duration has exactly three decimals.
void expect_us_numbers_have_three_decimals(const json::Value& v, const std::string& path) {
  if (v.kind == json::Value::Kind::object) {
    for (std::size_t i = 0; i < v.keys.size(); ++i) {
      std::string child_path = path;
      child_path += '.';
      child_path += v.keys[i];
      expect_us_numbers_have_three_decimals(v.items[i], child_path);
    }
  } else if (v.kind == json::Value::Kind::array) {
    for (const auto& child : v.items) {
      expect_us_numbers_have_three_decimals(child, path + "[]");
    }
  } else if (v.is_number()) {
    const std::string last = path.substr(path.rfind('.') + 1);
    const std::set<std::string> counts = {"samples", "count", "cycle", "worst_cycle",
                                          "response_cycle"};
    const bool duration = path.find("_us") != std::string::npos && counts.count(last) == 0;
    if (duration) {
      EXPECT_TRUE(std::regex_match(v.text, std::regex(R"(-?\d+\.\d{3})"))) << path << " " << v.text;
    } else if (path.find("duration_s") == std::string::npos) {
      EXPECT_TRUE(std::regex_match(v.text, std::regex(R"(-?\d+)"))) << path << " " << v.text;
    }
  }
}

TEST(TimingReport, JsonHasTheDocumentedLayoutAndNumbers) {
  const auto stats = synthetic_stats();
  stats->rt_allocations = 0;
  stats->minor_faults = 2;
  stats->involuntary_switches = 3;
  const json::Value r = json::parse(report_text(fixed_setup(), *stats));

  EXPECT_EQ(r["format"].text, "orbit-timing-report/1");
  const json::Value& setup = r["setup"];
  EXPECT_EQ(setup["kernel_release"].text, "6.1.0-18-amd64");
  EXPECT_EQ(setup["preemption_model"].text, "PREEMPT_DYNAMIC");
  EXPECT_EQ(setup["rt_throttling"].text, "950000/1000000");
  EXPECT_EQ(setup["isolated_cpus"].text, "");
  EXPECT_EQ(setup["policy"].text, "SCHED_FIFO");
  EXPECT_EQ(setup["priority"].text, "80");
  EXPECT_EQ(setup["cpu"].text, "1");
  EXPECT_TRUE(setup["memory_locked"].boolean);
  EXPECT_EQ(setup["period_us"].text, "1000.000");
  EXPECT_EQ(setup["duration_s"].text, "0.007");
  EXPECT_EQ(setup["started_utc"].text, "2026-12-13T15:20:00Z");

  EXPECT_EQ(r["cycles"].text, "7");
  const json::Value& wake = r["wake_latency_us"];
  EXPECT_EQ(wake["samples"].text, "7");
  EXPECT_EQ(wake["min"].text, "1.000");
  EXPECT_EQ(wake["max"].text, "300.000");
  // rank 4 is 10 000 ns, in the 128 ns wide bucket [9984, 10111] of [8192, 16384).
  EXPECT_EQ(wake["p50"].text, "10.111");
  EXPECT_NEAR(wake["mean"].number(), 445'500.0 / 7 / 1000, 0.0005);
  // Sorted latencies 1000, 2000, 5000, 10000, 20000, 107500, 300000 ns: log2 buckets 9 (1000),
  // 10 (2000), 12 (5000), 13 (10000), 14 (20000), 16 (107500), 18 (300000).
  const json::Value& hist = wake["histogram_log2"];
  ASSERT_EQ(hist.items.size(), 7U);
  const int expected_k[] = {9, 10, 12, 13, 14, 16, 18};
  for (std::size_t i = 0; i < hist.items.size(); ++i) {
    const double lo_ns = static_cast<double>(std::int64_t{1} << expected_k[i]);
    EXPECT_DOUBLE_EQ(hist.items[i]["lo_us"].number(), lo_ns / 1000.0);
    EXPECT_DOUBLE_EQ(hist.items[i]["hi_us"].number(), 2.0 * lo_ns / 1000.0);
    EXPECT_EQ(hist.items[i]["count"].text, "1");
  }

  const json::Value& jitter = r["period_jitter_us"];
  EXPECT_EQ(jitter["samples"].text, "6");
  EXPECT_EQ(jitter["min"].text, "1.000");
  EXPECT_EQ(jitter["max"].text, "912.500");
  EXPECT_EQ(jitter["interval_min_us"].text, "807.500");
  EXPECT_EQ(jitter["interval_max_us"].text, "1912.500");

  const json::Value& exec = r["execution_us"];
  for (const char* phase :
       {"sample", "estimate", "control", "supervise", "actuate", "record", "cycle"}) {
    ASSERT_TRUE(exec.has(phase)) << phase;
    for (const char* key : {"samples", "min", "p50", "p90", "p99", "p99_9", "max", "mean"}) {
      EXPECT_TRUE(exec[phase].has(key)) << phase << " " << key;
    }
  }
  EXPECT_EQ(exec["estimate"]["max"].text, "2.000");
  EXPECT_EQ(exec["control"]["max"].text, "1500.000");
  EXPECT_EQ(exec["control"]["p50"].text, "3.007");
  EXPECT_EQ(exec["cycle"]["min"].text, "10.000");
  EXPECT_EQ(exec["cycle"]["max"].text, "1507.000");

  const json::Value& response = r["response_us"];
  EXPECT_EQ(response["max"].text, "1509.000");
  EXPECT_EQ(response["deadline_us"].text, "1000.000");
  EXPECT_EQ(response["worst_cycle"].text, "6");

  const json::Value& overruns = r["overruns"];
  EXPECT_EQ(overruns["count"].text, "3");
  EXPECT_EQ(overruns["longest_streak"].text, "2");
  EXPECT_EQ(overruns["skipped_releases"].text, "1");
  EXPECT_EQ(overruns["handling"].text, "re-anchored to the next release, no catch-up");

  const json::Value& rt = r["rt_thread"];
  EXPECT_EQ(rt["minor_faults"].text, "2");
  EXPECT_EQ(rt["major_faults"].text, "0");
  EXPECT_EQ(rt["involuntary_switches"].text, "3");
  EXPECT_EQ(rt["allocations"].text, "0");

  EXPECT_EQ(r["worst"]["wake_latency_us"].text, "300.000");
  EXPECT_EQ(r["worst"]["cycle"].text, "2");
  EXPECT_EQ(r["worst"]["response_cycle"].text, "6");

  expect_us_numbers_have_three_decimals(r, "");
}

TEST(TimingReport, EmptyStatsGiveNullsNotNaN) {
  auto stats = std::make_unique<LoopStats>();
  stats->reset(4'000'000);
  TimingSetup setup = fixed_setup();
  setup.cpu = -1;
  const std::string text = report_text(setup, *stats);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_EQ(text.find("inf"), std::string::npos);
  const json::Value r = json::parse(text);
  EXPECT_TRUE(r["setup"]["cpu"].is_null());
  EXPECT_EQ(r["cycles"].text, "0");
  for (const char* key : {"min", "p50", "p90", "p99", "p99_9", "max", "mean"}) {
    EXPECT_TRUE(r["wake_latency_us"][key].is_null()) << key;
    EXPECT_TRUE(r["period_jitter_us"][key].is_null()) << key;
    EXPECT_TRUE(r["execution_us"]["control"][key].is_null()) << key;
  }
  EXPECT_EQ(r["wake_latency_us"]["samples"].text, "0");
  EXPECT_TRUE(r["wake_latency_us"]["histogram_log2"].items.empty());
  EXPECT_TRUE(r["period_jitter_us"]["interval_min_us"].is_null());
  EXPECT_TRUE(r["response_us"]["worst_cycle"].is_null());
  EXPECT_TRUE(r["rt_thread"]["allocations"].is_null());  // -1: not counted
  EXPECT_TRUE(r["worst"]["cycle"].is_null());
  EXPECT_TRUE(r["worst"]["wake_latency_us"].is_null());
}

TEST(TimingReport, SaturatedSamplesGetAnOpenEndedBucket) {
  auto stats = std::make_unique<LoopStats>();
  stats->reset(4'000'000);
  stats->wake_latency.record(std::int64_t{1} << 45);
  stats->wake_latency.record(40'000);
  const json::Value r = json::parse(report_text(fixed_setup(), *stats));
  const json::Value& hist = r["wake_latency_us"]["histogram_log2"];
  ASSERT_EQ(hist.items.size(), 2U);
  EXPECT_EQ(hist.items[1]["lo_us"].text, "4398046511.104");  // 2^42 ns
  EXPECT_TRUE(hist.items[1]["hi_us"].is_null());
  EXPECT_EQ(hist.items[1]["count"].text, "1");
  EXPECT_EQ(r["wake_latency_us"]["max"].text, "35184372088.832");  // 2^45 ns, exact
}

TEST(TimingReport, StringsAreEscaped) {
  TimingSetup setup = fixed_setup();
  // Quotes, backslashes, control characters, valid UTF-8 (µ), an invalid byte and a truncated
  // sequence: the report must stay valid JSON and say what was there.
  setup.command_line =
      "orbitd --report \"C:\\tmp\\a b.json\" \x01\x1f\t\n\r\b\f / \xc2\xb5s \xff \xe2\x82";
  setup.kernel_version = "#1 SMP \"weird\"";
  auto stats = std::make_unique<LoopStats>();
  const std::string text = report_text(setup, *stats);
  const json::Value r = json::parse(text);
  EXPECT_EQ(r["setup"]["command_line"].text,
            "orbitd --report \"C:\\tmp\\a b.json\" \x01\x1f\t\n\r\b\f / \xc2\xb5s \xef\xbf\xbd "
            "\xef\xbf\xbd\xef\xbf\xbd");
  EXPECT_EQ(r["setup"]["kernel_version"].text, "#1 SMP \"weird\"");
  EXPECT_NE(text.find("\\u0001"), std::string::npos);
}

TEST(TimingReport, StrictParserRejectsBadJson) {
  // The checker itself must be able to fail, or the tests above prove nothing.
  for (const char* bad :
       {"{\"a\": NaN}", "{\"a\": 1,}", "{\"a\": \"x\ny\"}", "{\"a\": 1} x", "{\"a\": 1, \"a\": 2}",
        "[01]", "{\"a\": Infinity}", "{\"a\": \"\\x\"}", "[1.]", "{\"a\" 1}"}) {
    EXPECT_THROW(json::parse(bad), std::runtime_error) << bad;
  }
  EXPECT_EQ(json::parse("{\"a\": [1.5e3, -0, \"\\u00b5\"]}")["a"].items[2].text, "\xc2\xb5");
}

TEST(TimingSummary, ShortHumanSummary) {
  const auto stats = synthetic_stats();
  stats->rt_allocations = 0;
  stats->involuntary_switches = 3;
  const std::string text = orbit::fw::timing_summary(fixed_setup(), *stats);
  std::istringstream in(text);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) {
    ++lines;
    EXPECT_LE(line.size(), 140U) << line;
  }
  EXPECT_GE(lines, 6);
  EXPECT_LE(lines, 10);
  EXPECT_EQ(text.back(), '\n');
  EXPECT_NE(text.find("timing run: 0.0 s, 7 cycles at 1.000 ms, SCHED_FIFO 80 on CPU 1, memory "
                      "locked, kernel 6.1.0-18-amd64 PREEMPT_DYNAMIC"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("min 1.0"), std::string::npos) << text;
  EXPECT_NE(text.find("max 300.0 µs (worst: cycle 2)"), std::string::npos) << text;
  EXPECT_NE(text.find("max 912.5 µs"), std::string::npos) << text;
  EXPECT_NE(text.find("overruns         3 (longest streak 2, skipped releases 1)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("0 page faults"), std::string::npos) << text;
  EXPECT_NE(text.find("3 involuntary context switches, 0 allocations"), std::string::npos) << text;
  EXPECT_EQ(text.find("nan"), std::string::npos) << text;
}

TEST(TimingSummary, NonRealtimeAndEmpty) {
  auto stats = std::make_unique<LoopStats>();
  stats->reset(4'000'000);
  TimingSetup setup = fixed_setup();
  setup.policy = "SCHED_OTHER (--no-rt)";
  setup.cpu = -1;
  setup.memory_locked = false;
  const std::string text = orbit::fw::timing_summary(setup, *stats);
  EXPECT_NE(text.find("SCHED_OTHER (--no-rt), not pinned, memory NOT locked"), std::string::npos)
      << text;
  EXPECT_EQ(text.find("SCHED_OTHER (--no-rt) 80"), std::string::npos) << text;
  EXPECT_NE(text.find("p50 n/a"), std::string::npos) << text;
  EXPECT_NE(text.find("allocations not counted"), std::string::npos) << text;
}

TEST(TimingSetup, PreemptionModelFromUnameVersion) {
  using orbit::fw::preemption_model_of;
  EXPECT_EQ(preemption_model_of("#1 SMP PREEMPT_DYNAMIC Debian 6.1.76-1", "", ""),
            "PREEMPT_DYNAMIC");
  EXPECT_EQ(preemption_model_of("#1 SMP PREEMPT_DYNAMIC Debian", "", "none (voluntary) full"),
            "PREEMPT_DYNAMIC (voluntary)");
  EXPECT_EQ(preemption_model_of("#1 SMP PREEMPT_DYNAMIC", "", "none voluntary (full) lazy"),
            "PREEMPT_DYNAMIC (full)");
  EXPECT_EQ(preemption_model_of("#1 SMP PREEMPT_RT Debian 6.1.76-1", "1", ""), "PREEMPT_RT");
  EXPECT_EQ(preemption_model_of("#1 SMP PREEMPT RT Mon Jan 1", "", ""), "PREEMPT_RT");
  EXPECT_EQ(preemption_model_of("#1 SMP Debian 6.1.76-1", "1\n", ""), "PREEMPT_RT");
  EXPECT_EQ(preemption_model_of("#1 SMP PREEMPT Debian", "", ""), "PREEMPT");
  EXPECT_EQ(preemption_model_of("#1 SMP Debian 6.1.76-1", "", ""), "none");
  EXPECT_EQ(preemption_model_of("#1 SMP Debian", "0", ""), "none");
}

TEST(TimingSetup, CommandLineIsQuotedShellStyle) {
  const char* argv[] = {"orbitd", "--report", "my file.json", "it's", "", "--period=0.004"};
  EXPECT_EQ(orbit::fw::join_command_line(6, argv),
            "orbitd --report 'my file.json' 'it'\\''s' '' --period=0.004");
}

TEST(TimingSetup, DescribesThisMachine) {
  const TimingSetup s = orbit::fw::describe_system();
  // Independent of uname(2): the uname program's answer.
  std::string uname_r;
  if (FILE* p = popen("uname -r", "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof buf, p) != nullptr) {
      uname_r += buf;
    }
    pclose(p);
  }
  while (!uname_r.empty() && (uname_r.back() == '\n' || uname_r.back() == ' ')) {
    uname_r.pop_back();
  }
  ASSERT_FALSE(uname_r.empty());
  EXPECT_EQ(s.kernel_release, uname_r);
  EXPECT_FALSE(s.kernel_version.empty());
  EXPECT_TRUE(std::regex_match(s.preemption_model,
                               std::regex(R"(PREEMPT_RT|PREEMPT_DYNAMIC( \(\w+\))?|PREEMPT|none)")))
      << s.preemption_model;
  EXPECT_FALSE(s.clocksource.empty());
  EXPECT_GE(s.online_cpus, 1);
  EXPECT_TRUE(std::regex_match(s.rt_throttling, std::regex(R"(-?\d+/\d+|unknown)")))
      << s.rt_throttling;
  EXPECT_TRUE(std::regex_match(s.load_average, std::regex(R"([\d.]+ [\d.]+ [\d.]+|unknown)")))
      << s.load_average;
  EXPECT_TRUE(std::regex_match(s.started_utc, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")))
      << s.started_utc;
  EXPECT_EQ(s.isolated_cpus.find('\n'), std::string::npos);
  EXPECT_EQ(s.cpu, -1);  // left to the caller
}

}  // namespace
