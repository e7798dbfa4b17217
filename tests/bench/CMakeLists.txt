# Google Benchmark programs (host only; not run by ctest): build/host/bin/*_bench.
if(ARREG_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(overlay_bench overlay_bench.cpp)
  target_link_libraries(overlay_bench PRIVATE arreg_overlay benchmark::benchmark_main arreg_warnings)
  add_executable(pose_bench pose_bench.cpp)
  target_include_directories(pose_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_link_libraries(pose_bench PRIVATE arreg_cli benchmark::benchmark_main arreg_warnings)
  # vision_bench needs sim/ for the rendered frame.
  if(TARGET arreg_sim)
    add_executable(vision_bench vision_bench.cpp)
    target_link_libraries(vision_bench PRIVATE arreg_cli arreg_sim arreg_test_support benchmark::benchmark)
    # detect + pose per frame over rendered frames, median and p95 per stage (plain program, see its comment)
    add_executable(detect_bench detect_bench.cpp)
    target_link_libraries(detect_bench PRIVATE arreg_cli arreg_hal_linux arreg_sim arreg_test_support arreg_warnings)
  endif()
  # tracking_bench: ROI tracking mode against the full-frame search on the session's frames (its own main: it
  # reports per-frame distributions over a whole session rather than one repeated input).
  if(TARGET arreg_session)
    add_executable(tracking_bench tracking_bench.cpp)
    target_include_directories(tracking_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
    target_link_libraries(tracking_bench PRIVATE arreg_session arreg_warnings)
    target_compile_options(tracking_bench PRIVATE -fno-sanitize=vptr)  # hal/sim, firmware/: no RTTI
    target_compile_definitions(tracking_bench PRIVATE
                               ARREG_DEFAULT_SCENARIO="${PROJECT_SOURCE_DIR}/sim/scenarios/pc_maintenance.json")
  endif()
endif()

# AprilTag 3 comparison: optional, only when Debian's libapriltag-dev is installed (toolchain/setup.sh installs it
# as a benchmark-only package); the build does not need it.
if(ARREG_BUILD_BENCH AND TARGET arreg_sim)
  find_package(apriltag CONFIG QUIET)
  if(apriltag_FOUND)
    add_executable(apriltag_compare apriltag_compare.cpp)
    target_include_directories(apriltag_compare PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
    target_link_libraries(apriltag_compare PRIVATE arreg_cli arreg_sim apriltag::apriltag arreg_warnings)
  else()
    message(STATUS "libapriltag-dev not found: apriltag_compare (AprilTag 3 comparison benchmark) not built")
  endif()
endif()
