# arreg_cli and the `arreg` program: `arreg detect` (front end, recognition and pose on frame files, one JSON line
# a frame, debug panels), `arreg poses` (the board's pose line for frame files) and, with sim/ built, `arreg
# calibrate-imu` (camera-IMU rotation and clock offset from a recording, docs/imu_calibration.md; host only).
# src/arreg_main.cpp is the wiring file. Built for the host and, for the host/board identity checks, for the board.
add_library(arreg_cli STATIC src/detection_json.cpp src/debug_panels.cpp src/detect_pipeline_impl.cpp)
target_include_directories(arreg_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arreg_cli PUBLIC arreg_app arreg_frontend arreg_io PRIVATE arreg_firmware_flags)

add_executable(arreg src/arreg_main.cpp)
target_compile_definitions(arreg PRIVATE ARREG_VERSION="${PROJECT_VERSION}")
target_link_libraries(arreg PRIVATE arreg_cli arreg_io arreg_hal_linux arreg_firmware_flags)

# The calibration tool: host code (double, heap, Eigen), outside the firmware flags; it reads JSON with sim/'s reader.
if(TARGET arreg_sim)
  add_library(arreg_calibrate STATIC src/imu_recording.cpp src/calibrate_imu.cpp src/calibrate_imu_command.cpp)
  target_include_directories(arreg_calibrate PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(arreg_calibrate PUBLIC arreg_fusion arreg_sim Eigen3::Eigen PRIVATE arreg_cli_args arreg_warnings)
  target_link_libraries(arreg PRIVATE arreg_calibrate)
  target_compile_definitions(arreg PRIVATE ARREG_CALIBRATE_IMU=1)
endif()
