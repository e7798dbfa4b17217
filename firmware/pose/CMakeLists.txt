# firmware/pose: Hung-Yeh-Harwood planar pose and its refinement, scalar-generic on fixed-size Eigen types.
add_library(arreg_pose STATIC src/pose_estimator.cpp)
target_include_directories(arreg_pose PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arreg_pose PUBLIC arreg_core arreg_target PRIVATE arreg_firmware_flags)
