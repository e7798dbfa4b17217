# arreg_session: runs scenarios through hal/sim and the firmware FrameLoop, scores them against the truth and writes
# the session outputs; arreg-session is the program. Host only (heap, double, threads, giflib).
add_library(arreg_session STATIC
  src/firmware_setup.cpp
  src/registration.cpp
  src/pictures.cpp
  src/gif_writer.cpp
  src/outputs.cpp
  src/report.cpp
  src/recording.cpp
  src/session_runner.cpp)
target_include_directories(arreg_session PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# hal/sim and firmware/ are built without RTTI; UBSan's vptr check (sanitizer builds) would need their typeinfo.
target_compile_options(arreg_session PRIVATE -fno-sanitize=vptr)
target_link_libraries(arreg_session PUBLIC arreg_app arreg_overlay arreg_hal_sim arreg_sim PRIVATE GIF::GIF arreg_warnings)

add_executable(arreg-session src/session_main.cpp)
target_compile_definitions(arreg-session PRIVATE ARREG_DEFAULT_SCENARIO="${PROJECT_SOURCE_DIR}/sim/scenarios/pc_maintenance.json")
target_link_libraries(arreg-session PRIVATE arreg_session arreg_cli_args arreg_warnings)
