# arreg_app: the frame loop (sequences and times the stages, talks only to hal/include), the target pipeline
# (recognition + pose, shared with `arreg detect`), the pose line, the calibration recording's lines and the text
# writer they print through.
add_library(arreg_app STATIC
  src/frame_loop.cpp
  src/target_pipeline.cpp
  src/pose_line.cpp
  src/recording_line.cpp
  src/text_writer.cpp)
target_include_directories(arreg_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arreg_app PUBLIC arreg_core arreg_vision arreg_frontend arreg_target arreg_pose arreg_overlay
                      arreg_track arreg_imu arreg_fusion arreg_hal_interface
                      PRIVATE arreg_firmware_flags)
