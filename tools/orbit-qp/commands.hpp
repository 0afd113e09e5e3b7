// The orbit-qp subcommands.
#pragma once

namespace orbit::tools::qp {

int bench_command(int argc, char** argv);  // argv after "bench"
int solve_command(int argc, char** argv);  // argv after "solve"

}  // namespace orbit::tools::qp
