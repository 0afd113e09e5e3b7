# orbit-qp: run the QP benchmark family (bench) and solve problems from a text file (solve).
add_executable(orbit-qp
  main.cpp
  bench_command.cpp
  solve_command.cpp
  problem_text.cpp
  solve_call.cpp
)
target_link_libraries(orbit-qp PRIVATE orbit_qp orbit_qp_bench_family orbit_warnings)
# Same optimization level as the anchors of qp-benchmark.md (g++ 12 -O3).
target_compile_options(orbit-qp PRIVATE -O3)
