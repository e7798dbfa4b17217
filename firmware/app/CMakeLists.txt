# firmware/app: the stage sequencing, the frame loop and the `arreg` command-line program. Talks only to
# hal/include and hal/files. Add sources to the list below.
add_library(arreg_app STATIC
  front_end.cpp
  target_pipeline.cpp
  detection_json.cpp
  debug_panels.cpp
  detect_pipeline_impl.cpp
  frame_loop.cpp
  pose_line.cpp)
target_include_directories(arreg_app PUBLIC ${PROJECT_SOURCE_DIR}/firmware)
target_link_libraries(arreg_app PUBLIC arreg_core arreg_vision arreg_target arreg_pose arreg_overlay arreg_track arreg_imu
                      arreg_hal_interface
                      PRIVATE arreg_firmware_flags)

# The `arreg` program (arreg_main.cpp is the wiring file). The Linux backend is chosen by linking arreg_hal_linux.
add_executable(arreg arreg_main.cpp)
target_compile_definitions(arreg PRIVATE ARREG_VERSION="${PROJECT_VERSION}")
target_link_libraries(arreg PRIVATE arreg_app arreg_hal_files arreg_hal_linux arreg_firmware_flags)

# The board program `arreg-fw` (arreg_fw_main.cpp is its wiring file): the frame loop on arreg_hal_linux.
add_executable(arreg-fw arreg_fw_main.cpp)
target_compile_definitions(arreg-fw PRIVATE ARREG_VERSION="${PROJECT_VERSION}")
target_link_libraries(arreg-fw PRIVATE arreg_app arreg_hal_files arreg_hal_linux arreg_firmware_flags)
# Only the shared libraries it calls are NEEDED (hal/files' libpng is for frame files, which arreg-fw never reads):
# the package's Depends list is exactly these.
target_link_options(arreg-fw PRIVATE -Wl,--as-needed)
