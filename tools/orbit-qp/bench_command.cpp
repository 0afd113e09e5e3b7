// `orbit-qp bench`: the method of qp-benchmark.md. Cold family: per problem one untimed solve,
// then the median of 101 timed solves; p50/p99/max over the 1000 medians. Warm sequence: the 1000
// steps replayed 51 times in order, each replay on a fresh solver with warm start; median per step.
#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "solve_call.hpp"

namespace orbit::tools::qp {
namespace {

namespace cq = control::qp;
namespace bench = control::qp::bench;
using bench::to_problem;
using Clock = std::chrono::steady_clock;

struct Summary {
  double p50 = 0, p99 = 0, max = 0;  // ns
  double iterations_avg = 0;
  int iterations_max = 0;
  double active_avg = 0;
  double max_violation = 0;
  int not_optimal = 0;
};

double violation(const BenchQp& p, const BenchSolver::ResultType& r) {
  double v = 0.0;
  for (int e = 0; e < p.n_eq; ++e) {
    v = std::max(v, std::abs(p.Aeq.row(e).dot(r.x) - p.beq(e)));
  }
  for (int i = 0; i < p.n_in; ++i) {
    v = std::max(v, p.A.row(i).dot(r.x) - p.upper(i));
  }
  for (int i = 0; i < bench::kN; ++i) {
    v = std::max({v, p.lb(i) - r.x(i), r.x(i) - p.ub(i)});
  }
  return v;
}

double median(std::vector<double>& v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

void percentiles(std::vector<double> medians, Summary& s) {
  std::sort(medians.begin(), medians.end());
  const auto rank = [&](double q) {
    const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(medians.size())));
    return medians[std::min(medians.size() - 1, k == 0 ? 0 : k - 1)];
  };
  s.p50 = rank(0.50);
  s.p99 = rank(0.99);
  s.max = medians.back();
}

inline double time_one(BenchSolver& solver, const BenchQp& p, const cq::Settings& settings) {
  const auto t0 = Clock::now();
  solve_call(solver, p, settings);
  const auto t1 = Clock::now();
  return std::chrono::duration<double, std::nano>(t1 - t0).count();
}

void account(const BenchQp& p, const BenchSolver::ResultType& r, Summary& s, long& iter_sum,
             long& active_sum) {
  if (r.status != cq::Status::optimal) {
    ++s.not_optimal;
  }
  iter_sum += r.iterations;
  active_sum += r.n_active;
  s.iterations_max = std::max(s.iterations_max, r.iterations);
  s.max_violation = std::max(s.max_violation, violation(p, r));
}

Summary run_cold(const std::vector<BenchQp>& problems, int reps, bool warmup, int cap) {
  Summary s;
  auto solver = std::make_unique<BenchSolver>();
  cq::Settings settings;
  settings.max_iterations = cap;
  std::vector<double> medians, times(static_cast<std::size_t>(reps));
  long iter_sum = 0, active_sum = 0;
  for (const BenchQp& p : problems) {
    if (warmup) {
      solve_call(*solver, p, settings);
    }
    for (int k = 0; k < reps; ++k) {
      times[static_cast<std::size_t>(k)] = time_one(*solver, p, settings);
    }
    medians.push_back(median(times));
    account(p, solver->result(), s, iter_sum, active_sum);
  }
  percentiles(medians, s);
  s.iterations_avg = static_cast<double>(iter_sum) / static_cast<double>(problems.size());
  s.active_avg = static_cast<double>(active_sum) / static_cast<double>(problems.size());
  return s;
}

Summary run_warm(const std::vector<BenchQp>& steps, int replays, int cap) {
  Summary s;
  cq::Settings settings;
  settings.max_iterations = cap;
  settings.warm_start = true;
  std::vector<std::vector<double>> per_step(steps.size());
  long iter_sum = 0, active_sum = 0;
  for (int rep = 0; rep < replays; ++rep) {
    auto solver = std::make_unique<BenchSolver>();
    for (std::size_t t = 0; t < steps.size(); ++t) {
      per_step[t].push_back(time_one(*solver, steps[t], settings));
      if (rep == 0) {
        account(steps[t], solver->result(), s, iter_sum, active_sum);
      }
    }
  }
  std::vector<double> medians;
  medians.reserve(per_step.size());
  for (auto& v : per_step) {
    medians.push_back(median(v));
  }
  percentiles(medians, s);
  s.iterations_avg = static_cast<double>(iter_sum) / static_cast<double>(steps.size());
  s.active_avg = static_cast<double>(active_sum) / static_cast<double>(steps.size());
  return s;
}

void print(const char* name, const Summary& s) {
  std::printf(
      "%-14s p50 %7.0f ns  p99 %7.0f ns  max %7.0f ns  iterations avg %.2f max %d  "
      "active avg %.2f  max violation %.1e  not optimal %d\n",
      name, s.p50, s.p99, s.max, s.iterations_avg, s.iterations_max, s.active_avg, s.max_violation,
      s.not_optimal);
}

void json(std::ostream& o, const char* name, const Summary& s) {
  o << "  \"" << name << "\": {\"p50_ns\": " << s.p50 << ", \"p99_ns\": " << s.p99
    << ", \"max_ns\": " << s.max << ", \"iterations_avg\": " << s.iterations_avg
    << ", \"iterations_max\": " << s.iterations_max << ", \"active_avg\": " << s.active_avg
    << ", \"max_violation\": " << s.max_violation << ", \"not_optimal\": " << s.not_optimal << "}";
}

std::string hex(std::uint64_t v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, v);
  return buf;
}

}  // namespace

int bench_command(int argc, char** argv) {
  const char* json_file = nullptr;
  std::string set = "both";
  int reps = 101, replays = 51;
  bool warmup = true;
  int cap = cq::Settings{}.max_iterations;
  for (int i = 0; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (std::strcmp(argv[i], "--json") == 0 && has_value) {
      json_file = argv[++i];
    } else if (std::strcmp(argv[i], "--set") == 0 && has_value) {
      set = argv[++i];
    } else if (std::strcmp(argv[i], "--reps") == 0 && has_value) {
      reps = std::max(1, std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--replays") == 0 && has_value) {
      replays = std::max(1, std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--max-iterations") == 0 && has_value) {
      cap = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--no-warmup") == 0) {
      warmup = false;
    } else {
      std::cerr << "orbit-qp bench: unknown argument '" << argv[i] << "'\n";
      return 2;
    }
  }
  if (set != "cold" && set != "warm" && set != "both") {
    std::cerr << "orbit-qp bench: --set takes cold, warm or both\n";
    return 2;
  }

  std::vector<BenchQp> cold(bench::kColdCount), warm(bench::kWarmSteps);
  bench::ProblemHash cold_hash, warm_hash;
  {
    auto family = std::make_unique<bench::ColdFamily>();
    auto seq = std::make_unique<bench::WarmSequence>();
    bench::BenchProblem b;
    for (auto& p : cold) {
      family->next(b);
      cold_hash.add(b);
      to_problem(b, p);
    }
    for (int t = 0; t < bench::kWarmSteps; ++t) {
      seq->step(t, b);
      warm_hash.add(b);
      to_problem(b, warm[static_cast<std::size_t>(t)]);
    }
  }
  const bool hashes_ok =
      cold_hash.value() == bench::kColdHash && warm_hash.value() == bench::kWarmHash;
  std::printf("check hash cold family  %s (%s)\n", hex(cold_hash.value()).c_str(),
              cold_hash.value() == bench::kColdHash ? "matches" : "MISMATCH");
  std::printf("check hash warm sequence %s (%s)\n", hex(warm_hash.value()).c_str(),
              warm_hash.value() == bench::kWarmHash ? "matches" : "MISMATCH");

  Summary cold_summary, warm_summary;
  if (set != "warm") {
    cold_summary = run_cold(cold, reps, warmup, cap);
    print("cold family", cold_summary);
  }
  if (set != "cold") {
    warm_summary = run_warm(warm, replays, cap);
    print("warm sequence", warm_summary);
  }
  if (json_file != nullptr) {
    std::ofstream o(json_file);
    o << "{\n  \"cold_hash\": \"" << hex(cold_hash.value()) << "\",\n  \"warm_hash\": \""
      << hex(warm_hash.value()) << "\",\n  \"hashes_match\": " << (hashes_ok ? "true" : "false");
    if (set != "warm") {
      o << ",\n";
      json(o, "cold_family", cold_summary);
    }
    if (set != "cold") {
      o << ",\n";
      json(o, "warm_sequence", warm_summary);
    }
    o << "\n}\n";
    if (!o) {
      std::cerr << "orbit-qp bench: cannot write " << json_file << "\n";
      return 1;
    }
  }
  return hashes_ok ? 0 : 1;
}

}  // namespace orbit::tools::qp
