// Writes the timing report of the synthetic schedule to stdout, with a command line full of
// characters that need escaping, so that an independent JSON parser (Python's) can check it.
// The terminal summary goes to stderr. Argument "empty": the report of a LoopStats that recorded
// nothing (every statistic null).
#include <iostream>
#include <memory>
#include <string>

#include "orbit/fw/timing_report.hpp"
#include "synthetic_schedule.hpp"

int main(int argc, char** argv) {
  auto stats = std::make_unique<orbit::fw::LoopStats>();
  const bool empty = argc > 1 && std::string(argv[1]) == "empty";
  if (empty) {
    stats->reset(4'000'000);
  } else {
    orbit::test::run_synthetic_schedule(*stats);
    stats->rt_allocations = 0;
  }
  orbit::fw::TimingSetup setup = orbit::fw::describe_system();
  setup.hal = "sim";
  setup.policy = "SCHED_FIFO";
  setup.priority = 80;
  setup.cpu = 1;
  setup.memory_locked = true;
  setup.period_s = 0.001;
  setup.duration_s = 0.007;
  setup.command_line = "orbitd --report \"C:\\tmp\\a b.json\" \x01\t\n \xc2\xb5s \xff";
  orbit::fw::write_timing_report_json(std::cout, setup, *stats);
  std::cerr << orbit::fw::timing_summary(setup, *stats);  // for a human looking at the test log
  return std::cout.good() ? 0 : 1;
}
