cmake_minimum_required(VERSION 3.25)
project(youbot_orbit VERSION 0.1.0 DESCRIPTION "Object-centred orbit/pan teleoperation firmware for the KUKA youBot" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(ORBIT_BUILD_TESTS "Build the test suite" ON)
option(ORBIT_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(ORBIT_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

# Every project target gets the same warnings; warnings are errors (DESIGN §6).
add_library(orbit_warnings INTERFACE)
target_compile_options(orbit_warnings INTERFACE -Wall -Wextra -Werror)

if(ORBIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(Threads REQUIRED)

# Dependencies point down only (DESIGN §2): control <- hal <- sim_stub <- firmware.
add_subdirectory(control)
add_subdirectory(hal)
add_subdirectory(sim_stub)
add_subdirectory(firmware)
add_subdirectory(tools)

if(ORBIT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(test)
endif()
include(cmake/Packaging.cmake)
