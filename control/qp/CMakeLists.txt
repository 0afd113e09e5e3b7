# orbit_qp: the bounded-iteration dense QP solver (header-only templates, Eigen only).
add_library(orbit_qp INTERFACE)
target_include_directories(orbit_qp INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(orbit_qp INTERFACE Eigen3::Eigen)
