# CTest + GoogleTest. One folder per product folder; support/ holds shared test utilities.
include(GoogleTest)
foreach(suite support control rows qp sim firmware scenario acceptance rt timing supervisor loop units
              can can_transport can_emu can_kernel link gamepad ocu operator
              scip estimator scip_driver depth obstacles sensors)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
