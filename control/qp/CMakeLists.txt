# orbit_qp: the bounded-iteration dense QP solver (header-only templates, Eigen only).
add_library(orbit_qp INTERFACE)
target_include_directories(orbit_qp INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(orbit_qp INTERFACE Eigen3::Eigen)

# The benchmark family of qp-benchmark.md (host tools and tests only, not linked by the firmware).
# Bit-exact: no FMA contraction, so every product and sum is rounded as the reference specifies.
add_library(orbit_qp_bench_family STATIC src/bench_family.cpp)
target_include_directories(orbit_qp_bench_family PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(orbit_qp_bench_family PRIVATE -ffp-contract=off)
target_link_libraries(orbit_qp_bench_family PRIVATE orbit_warnings)
