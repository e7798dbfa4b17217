# arreg_cli and the `arreg` program: `arreg detect` (front end, recognition and pose on frame files, one JSON line
# a frame, debug panels) and `arreg poses` (the board's pose line for frame files). src/arreg_main.cpp is the
# wiring file. Built for the host and, for the host/board identity checks, for the board.
add_library(arreg_cli STATIC src/detection_json.cpp src/debug_panels.cpp src/detect_pipeline_impl.cpp)
target_include_directories(arreg_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arreg_cli PUBLIC arreg_app arreg_frontend arreg_io PRIVATE arreg_firmware_flags)

add_executable(arreg src/arreg_main.cpp)
target_compile_definitions(arreg PRIVATE ARREG_VERSION="${PROJECT_VERSION}")
target_link_libraries(arreg PRIVATE arreg_cli arreg_io arreg_hal_linux arreg_firmware_flags)
