# orbit_timing: the timing report of timing runs (issue 5): system description, JSON report and
# terminal summary. The histogram and LoopStats it reports on are header-only (RT path).
# Included from firmware/CMakeLists.txt, or from test/timing when that is not done yet; the
# paths are absolute so both work.
add_library(orbit_timing STATIC ${CMAKE_CURRENT_LIST_DIR}/src/timing_report.cpp)
target_include_directories(orbit_timing PUBLIC ${CMAKE_CURRENT_LIST_DIR}/include)
target_link_libraries(orbit_timing PRIVATE orbit_warnings)
