# orbit-depthd (issue 8): the wrist depth camera's driver process. orbit_depthd is its
# camera-independent part (frame -> ROI rays -> estimate -> DepthPacket), tested on synthetic
# images; the executable adds OpenNI2 and the socket, and is skipped when OpenNI2 is missing.
add_library(orbit_depthd STATIC
  ${CMAKE_CURRENT_LIST_DIR}/src/frame_to_rays.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/depth_pipeline.cpp
)
target_include_directories(orbit_depthd PUBLIC ${CMAKE_CURRENT_LIST_DIR}/include)
target_link_libraries(orbit_depthd PUBLIC orbit_hal orbit_control PRIVATE orbit_warnings)

# OpenNI2 (Debian: libopenni2-dev): pkg-config first, then the Debian layout.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(ORBIT_OPENNI2 QUIET IMPORTED_TARGET libopenni2)
endif()
if(ORBIT_OPENNI2_FOUND)
  set(orbit_openni2_target PkgConfig::ORBIT_OPENNI2)
else()
  find_path(ORBIT_OPENNI2_INCLUDE_DIR OpenNI.h PATH_SUFFIXES openni2)
  find_library(ORBIT_OPENNI2_LIBRARY OpenNI2)
  if(ORBIT_OPENNI2_INCLUDE_DIR AND ORBIT_OPENNI2_LIBRARY)
    add_library(orbit_openni2 INTERFACE)
    target_include_directories(orbit_openni2 SYSTEM INTERFACE ${ORBIT_OPENNI2_INCLUDE_DIR})
    target_link_libraries(orbit_openni2 INTERFACE ${ORBIT_OPENNI2_LIBRARY})
    set(orbit_openni2_target orbit_openni2)
  endif()
endif()

if(orbit_openni2_target)
  add_executable(orbit-depthd
    ${CMAKE_CURRENT_LIST_DIR}/src/main.cpp
    ${CMAKE_CURRENT_LIST_DIR}/src/openni_source.cpp
  )
  target_link_libraries(orbit-depthd PRIVATE orbit_depthd ${orbit_openni2_target} orbit_warnings)
else()
  message(STATUS "OpenNI2 not found (Debian: libopenni2-dev): orbit-depthd is not built")
endif()
