# CTest + GoogleTest. One folder per product folder; support/ holds shared test utilities.
include(GoogleTest)
foreach(suite support control rows qp sim firmware scenario acceptance rt timing supervisor loop units)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
