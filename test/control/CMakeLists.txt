# Tests of control/ (kinematics, mecanum, whole body, configuration checks) and of the URDF loader.
# orocos-kdl and kdl_parser are test-only references (DESIGN section 6).
find_package(orocos_kdl REQUIRED)
# The Debian kdl_parser is the ROS one: find_package(kdl_parser) drags in urdf -> pluginlib ->
# ament_cmake, which needs the ament_package Python module (fails on this machine), so the
# library and header are found directly. treeFromFile needs nothing but liborocos-kdl besides.
find_library(ORBIT_KDL_PARSER_LIBRARY kdl_parser REQUIRED)
find_path(ORBIT_KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp REQUIRED)

# control/ only: no hal/, sim_stub/ or firmware/.
add_executable(test_control_kinematics
  configuration_check_test.cpp
  jacobian_fd_test.cpp
  mecanum_test.cpp
)
target_link_libraries(test_control_kinematics PRIVATE orbit_control GTest::gtest_main orbit_warnings)
gtest_discover_tests(test_control_kinematics)

# control/ against orocos-kdl on config/youbot.urdf.
add_executable(test_control_kdl kinematics_kdl_test.cpp)
target_include_directories(test_control_kdl SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${ORBIT_KDL_PARSER_INCLUDE_DIR})
target_link_libraries(test_control_kdl PRIVATE orbit_control ${ORBIT_KDL_PARSER_LIBRARY} ${orocos_kdl_LIBRARIES}
  GTest::gtest_main orbit_warnings)
target_compile_definitions(test_control_kdl PRIVATE ORBIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_control_kdl)

# The URDF loader lives in firmware/ (it does I/O), so this one links orbit_fw.
add_executable(test_control_robot_description robot_description_test.cpp)
target_link_libraries(test_control_robot_description PRIVATE orbit_fw GTest::gtest_main orbit_warnings)
target_compile_definitions(test_control_robot_description PRIVATE ORBIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_control_robot_description)
