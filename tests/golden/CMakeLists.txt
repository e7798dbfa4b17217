# Golden and cross-architecture identity tests over `arreg detect` on rendered frames.
set(ARREG_HOST_BIN_DIR "" CACHE PATH "bin/ of the host build, for the board build's identity test")
set(data ${PROJECT_SOURCE_DIR}/tests/data)
if(TARGET arreg AND NOT CMAKE_CROSSCOMPILING AND TARGET arreg-render)
  add_test(NAME golden.detect_frames
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_golden.sh ${CMAKE_BINARY_DIR}/bin
                   ${CMAKE_CURRENT_BINARY_DIR}/frames ${data} ${CMAKE_CURRENT_SOURCE_DIR}/expected/detect.txt)
  set_tests_properties(golden.detect_frames PROPERTIES LABELS golden)
endif()
if(TARGET arreg AND NOT CMAKE_CROSSCOMPILING AND TARGET arreg-render)
  add_test(NAME golden.poses_frames
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/poses_frames.sh ${CMAKE_BINARY_DIR}/bin
                   ${CMAKE_CURRENT_BINARY_DIR}/poses ${data})
  set_tests_properties(golden.poses_frames PROPERTIES LABELS golden)
endif()
if(TARGET arreg AND CMAKE_CROSSCOMPILING)
  add_test(NAME golden.aarch64_identity
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/aarch64_identity.sh ${ARREG_HOST_BIN_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/identity ${data} ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:arreg>)
  set_tests_properties(golden.aarch64_identity PROPERTIES LABELS golden)
endif()
# The frame loop's drawn poses, carried to display time by the gyro, over recorded frames and IMU bytes: built in
# every preset (firmware and io/ only); the board build compares its output with the host build's.
if(TARGET arreg_cli)
  add_executable(fused_replay fused_replay.cpp)
  target_include_directories(fused_replay PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_link_libraries(fused_replay PRIVATE arreg_cli arreg_io arreg_warnings)
endif()
if(TARGET fused_replay AND CMAKE_CROSSCOMPILING)
  add_test(NAME golden.aarch64_fused_identity
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fused_identity.sh ${ARREG_HOST_BIN_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/fused ${PROJECT_SOURCE_DIR}/sim/scenarios/fast_turns.json 130
                   ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:fused_replay>)
  set_tests_properties(golden.aarch64_fused_identity PROPERTIES LABELS golden TIMEOUT 300)
endif()
# Whole-session tests on the 6 s CI cut of the PC-maintenance scenario (sim/scenarios/pc_short.json).
if(TARGET arreg_session)
  add_executable(session_golden_test session_golden_test.cpp)
  target_link_libraries(session_golden_test PRIVATE arreg_test_support arreg_session)
  target_compile_options(session_golden_test PRIVATE -fno-sanitize=vptr)  # hal/sim, firmware/: no RTTI
  target_compile_definitions(session_golden_test PRIVATE
                             ARREG_SHORT_SCENARIO="${PROJECT_SOURCE_DIR}/sim/scenarios/pc_short.json"
                             ARREG_FAST_TURNS_SCENARIO="${PROJECT_SOURCE_DIR}/sim/scenarios/fast_turns.json")
  # One ctest entry for the whole binary: its suite runs the session once in SetUpTestSuite, which per-test
  # discovery (one process per test) would repeat for every test.
  add_test(NAME session.golden COMMAND session_golden_test)
  set_tests_properties(session.golden PROPERTIES LABELS golden TIMEOUT 600)
  arreg_add_gtest(session_determinism_test LABEL golden SOURCES session_determinism_test.cpp LIBS)
  target_compile_definitions(session_determinism_test PRIVATE
                             ARREG_SESSION_EXE="$<TARGET_FILE:arreg-session>"
                             ARREG_SHORT_SCENARIO="${PROJECT_SOURCE_DIR}/sim/scenarios/pc_short.json"
                             ARREG_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/session_runs")
  add_dependencies(session_determinism_test arreg-session)
  # ROI tracking over the short session; one ctest entry, like session.golden (its suite renders the session once).
  add_executable(roi_tracking_test roi_tracking_test.cpp)
  target_link_libraries(roi_tracking_test PRIVATE arreg_test_support arreg_session)
  target_compile_options(roi_tracking_test PRIVATE -fno-sanitize=vptr)  # hal/sim, firmware/: no RTTI
  target_compile_definitions(roi_tracking_test PRIVATE
                             ARREG_SHORT_SCENARIO="${PROJECT_SOURCE_DIR}/sim/scenarios/pc_short.json")
  add_test(NAME session.roi_tracking COMMAND roi_tracking_test)
  set_tests_properties(session.roi_tracking PROPERTIES LABELS golden TIMEOUT 600)
  # arreg calibrate-imu on a recorded simulated session with a known mounting and link delay (about 10 s).
  if(TARGET arreg_calibrate)
    arreg_add_gtest(imu_calibration_test LABEL golden SOURCES imu_calibration_test.cpp LIBS arreg_session arreg_calibrate)
    target_compile_options(imu_calibration_test PRIVATE -fno-sanitize=vptr)  # hal/sim, firmware/: no RTTI
    target_compile_definitions(imu_calibration_test PRIVATE
                               ARREG_IMU_CALIBRATION_SCENARIO="${PROJECT_SOURCE_DIR}/sim/scenarios/imu_calibration.json")
  endif()
endif()
# Golden tests on rendered frames: need sim/ (ARREG_BUILD_SIM).
if(TARGET arreg_sim)
  arreg_add_gtest(ccc_accuracy_test LABEL golden SOURCES ccc_accuracy_test.cpp LIBS arreg_cli arreg_sim)
  set_tests_properties(${ccc_accuracy_test_TESTS} PROPERTIES TIMEOUT 300)
  arreg_add_gtest(pose_accuracy_test LABEL golden SOURCES pose_accuracy_test.cpp LIBS arreg_cli arreg_sim)
  # arreg-fw's frame loop prints what `arreg poses` prints, for GREY and YUYV capture.
  arreg_add_gtest(fw_parity_test LABEL golden SOURCES fw_parity_test.cpp LIBS arreg_cli arreg_sim)
  target_compile_options(fw_parity_test PRIVATE -fno-sanitize=vptr)  # firmware/: no RTTI
  set_tests_properties(${pose_accuracy_test_TESTS} PROPERTIES TIMEOUT 300)
endif()
# Host tool: which golden CCCs are missed and why (see the file comment).
if(TARGET arreg_sim)
  add_executable(ccc_miss_report ccc_miss_report.cpp)
  target_link_libraries(ccc_miss_report PRIVATE arreg_cli arreg_sim arreg_test_support)
endif()
