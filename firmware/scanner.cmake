# The base laser scanner's thread: hal::scip::ScipDevice behind hal::RangeSensor (issue 8).
target_sources(orbit_fw PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/src/scanner_thread.cpp
)
