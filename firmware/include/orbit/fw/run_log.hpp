// The run log: one CSV row per cycle, written off the RT path (the lockstep runner, or orbitd's
// telemetry thread). tools/plot_run.py finds columns by header name; columns are only ever added
// at the end.
#pragma once

#include <cstdint>
#include <ostream>

#include "orbit/fw/cycle.hpp"
#include "orbit/fw/scenario.hpp"

namespace orbit::fw {

struct RunLogContext {
  std::int64_t t0_ns = 0;  // the log's t = 0
  double z_min = 0.0;      // m, the altitude bound in force (for the plots)
  double r_r = 0.0;        // m, the obstacle distance bound in force
};

RunLogContext run_log_context(const Scenario& sc, std::int64_t t0_ns);

void write_run_log_header(std::ostream& os);
// true_obstacle_distance: the footprint's distance to the true scene (a simulator's truth), or
// NaN where nobody knows it (the robot).
void write_run_log_row(std::ostream& os, const CycleRecord& rec, const RunLogContext& context,
                       double true_obstacle_distance);

}  // namespace orbit::fw
