# libFuzzer targets, built apart from the main build because they need clang
# (-fsanitize=fuzzer): tools/orbit fuzz configures this directory with clang++ and runs each
# target for a bounded time. They compile the HAL's protocol sources directly.
cmake_minimum_required(VERSION 3.25)
project(orbit_fuzz CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "test/fuzz needs clang++ (libFuzzer): cmake -DCMAKE_CXX_COMPILER=clang++")
endif()
set(hal ${CMAKE_CURRENT_SOURCE_DIR}/../../hal)
add_executable(tmcl_reply_fuzz
  tmcl_reply_fuzz.cpp
  ${hal}/src/tmcl.cpp
  ${hal}/src/tmcl_exchange.cpp
  ${hal}/src/can_transport.cpp
  ${hal}/src/can_error_frame.cpp
)
target_include_directories(tmcl_reply_fuzz PRIVATE ${hal}/include)
target_compile_options(tmcl_reply_fuzz PRIVATE -g -O1 -Wall -Wextra -Werror
                       -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
target_link_options(tmcl_reply_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)

# The operator link's packet decoders (firmware/src/link), with libsodium for the tags.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
set(fw ${CMAKE_CURRENT_SOURCE_DIR}/../../firmware)
add_executable(operator_packet_fuzz
  operator_packet_fuzz.cpp
  ${fw}/src/link/packets.cpp
  ${fw}/src/link/replay_guard.cpp
  ${fw}/src/link/sodium_ready.cpp
)
target_include_directories(operator_packet_fuzz PRIVATE ${fw}/include)
target_link_libraries(operator_packet_fuzz PRIVATE PkgConfig::SODIUM)
target_compile_options(operator_packet_fuzz PRIVATE -g -O1 -Wall -Wextra -Werror
                       -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
target_link_options(operator_packet_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)

# The SCIP 2.0 reply parser of the base laser scanner (hal/src/scip).
add_executable(scip_line_fuzz
  scip_line_fuzz.cpp
  ${hal}/src/scip/scip_codec.cpp
  ${hal}/src/scip/scip_parser.cpp
  ${hal}/src/scip/scip_scan.cpp
)
target_include_directories(scip_line_fuzz PRIVATE ${hal}/include)
target_compile_options(scip_line_fuzz PRIVATE -g -O1 -Wall -Wextra -Werror
                       -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
target_link_options(scip_line_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)

# orbit-depthd's datagram decoder (hal/src/depth), which orbitd runs on its depth socket.
find_path(EIGEN_INCLUDE Eigen/Core PATHS /usr/include/eigen3 REQUIRED)
add_executable(depth_packet_fuzz
  depth_packet_fuzz.cpp
  ${hal}/src/depth/depth_packet.cpp
)
target_include_directories(depth_packet_fuzz PRIVATE ${hal}/include
                           ${CMAKE_CURRENT_SOURCE_DIR}/../../control/include ${EIGEN_INCLUDE})
target_compile_options(depth_packet_fuzz PRIVATE -g -O1 -Wall -Wextra -Werror
                       -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
target_link_options(depth_packet_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
