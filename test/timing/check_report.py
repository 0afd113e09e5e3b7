"""Independent check of the timing report: Python's json module parses it strictly (NaN and
Infinity rejected) and the documented keys are present. Usage: check_report.py FILE [empty]."""
import json
import sys


def reject(constant):
    raise ValueError("non-finite number in report: " + constant)


with open(sys.argv[1], encoding="utf-8") as f:
    report = json.load(f, parse_constant=reject)
empty = len(sys.argv) > 2 and sys.argv[2] == "empty"

stats = ["samples", "min", "p50", "p90", "p99", "p99_9", "max", "mean"]
expected = {
    "setup": ["kernel_release", "kernel_version", "preemption_model", "clocksource", "online_cpus",
              "isolated_cpus", "rt_throttling", "load_average", "hal", "policy", "priority", "cpu",
              "memory_locked", "period_us", "duration_s", "started_utc", "command_line"],
    "wake_latency_us": stats + ["histogram_log2"],
    "period_jitter_us": stats + ["interval_min_us", "interval_max_us"],
    "response_us": stats + ["deadline_us", "worst_cycle"],
    "overruns": ["count", "longest_streak", "skipped_releases", "criterion", "handling"],
    "rt_thread": ["minor_faults", "major_faults", "voluntary_switches", "involuntary_switches",
                  "allocations"],
    "worst": ["wake_latency_us", "cycle", "response_us", "response_cycle"],
}
for section, keys in expected.items():
    for key in keys:
        assert key in report[section], (section, key)
for phase in ["sample", "estimate", "control", "supervise", "actuate", "record", "cycle"]:
    for key in stats:
        assert key in report["execution_us"][phase], (phase, key)
assert report["format"] == "orbit-timing-report/1"
cmd = report["setup"]["command_line"]
assert cmd == 'orbitd --report "C:\\tmp\\a b.json" \x01\t\n \u00b5s \ufffd', repr(cmd)
if empty:
    assert report["cycles"] == 0
    assert report["wake_latency_us"]["p50"] is None
    assert report["wake_latency_us"]["histogram_log2"] == []
    assert report["worst"]["cycle"] is None
else:
    assert report["cycles"] == 7
    assert report["wake_latency_us"]["max"] == 300.0
    assert report["worst"]["cycle"] == 2
    assert report["overruns"]["longest_streak"] == 2
    assert sum(b["count"] for b in report["wake_latency_us"]["histogram_log2"]) == 7
print("report ok")
