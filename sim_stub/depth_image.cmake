# Synthetic depth images of the scene (orbit/sim/depth_image.hpp): test input for orbit-depthd's
# frame -> rays -> estimate pipeline. Its own library: only the depth tests need it.
add_library(orbit_depth_image STATIC ${CMAKE_CURRENT_LIST_DIR}/src/depth_image.cpp)
target_link_libraries(orbit_depth_image PUBLIC orbit_sim PRIVATE orbit_warnings)
