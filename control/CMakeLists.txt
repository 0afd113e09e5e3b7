# orbit_control: pure math (kinematics, constraint rows, controllers). Eigen + std only.
add_subdirectory(qp)

add_library(orbit_control STATIC
  src/arm_kinematics.cpp
)
target_include_directories(orbit_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(orbit_control PUBLIC Eigen3::Eigen orbit_qp PRIVATE orbit_warnings)
