// orbit-qp: host tool for the project's QP solver (see control/qp/README.md).
#include <cstring>
#include <iostream>

#include "commands.hpp"

namespace {
void usage() {
  std::cerr << "usage:\n"
               "  orbit-qp bench [--json FILE] [--set cold|warm|both] [--reps N] [--replays N]\n"
               "                 [--no-warmup] [--max-iterations N]\n"
               "  orbit-qp solve [--max-iterations N] FILE\n";
}
}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "bench") == 0) {
    return orbit::tools::qp::bench_command(argc - 2, argv + 2);
  }
  if (argc >= 2 && std::strcmp(argv[1], "solve") == 0) {
    return orbit::tools::qp::solve_command(argc - 2, argv + 2);
  }
  usage();
  return 2;
}
