# arreg_fusion: the gyro's prediction of the camera's rotation between two instants, dead reckoning of a pose
# by it, and the IMU's sample clock on the frame clock: each pose drawn where it will be when the display shows it.
add_library(arreg_fusion STATIC src/gyro_predictor.cpp src/imu_clock.cpp src/inertial_track.cpp)
target_include_directories(arreg_fusion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arreg_fusion PUBLIC arreg_core arreg_imu PRIVATE arreg_firmware_flags)
