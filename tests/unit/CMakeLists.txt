arreg_add_gtest(core_test LABEL unit
  SOURCES fixed_test.cpp containers_test.cpp
  LIBS arreg_core)

if(TARGET arreg_sim)
  arreg_add_gtest(sim_render_test LABEL unit SOURCES sim_render_test.cpp LIBS arreg_sim)
endif()
arreg_add_gtest(overlay_test LABEL unit
  SOURCES overlay_model_test.cpp overlay_project_test.cpp overlay_raster_test.cpp overlay_pipeline_test.cpp overlay_determinism_test.cpp
  LIBS arreg_overlay)
arreg_add_gtest(vision_test LABEL unit
  SOURCES threshold_test.cpp pixel_kernels_test.cpp morphology_test.cpp labelling_test.cpp pairing_test.cpp refinement_test.cpp
          candidate_merge_test.cpp bias_windows_test.cpp
  LIBS arreg_vision Eigen3::Eigen)
arreg_add_gtest(pose_math_test LABEL unit
  SOURCES pose_math_test.cpp
  LIBS arreg_pose)
arreg_add_gtest(io_files_test LABEL unit
  SOURCES image_file_test.cpp json_reader_test.cpp
  LIBS arreg_io PNG::PNG)
arreg_add_gtest(config_files_test LABEL unit
  SOURCES config_files_test.cpp fw_config_test.cpp
  LIBS arreg_io)
target_compile_definitions(config_files_test PRIVATE ARREG_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
arreg_add_gtest(hal_linux_test LABEL unit
  SOURCES monotonic_clock_test.cpp hal_linux_test.cpp
  LIBS arreg_hal_linux)
arreg_add_gtest(app_test LABEL unit
  SOURCES detection_json_test.cpp pose_line_test.cpp
  LIBS arreg_cli)
# The program end to end, as a process (posix_spawn).
arreg_add_gtest(cli_test LABEL unit
  SOURCES cli_test.cpp
  LIBS arreg_io PNG::PNG)
target_compile_definitions(cli_test PRIVATE ARREG_EXE="$<TARGET_FILE:arreg>" ARREG_VERSION="${PROJECT_VERSION}"
                                            ARREG_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
string(REPLACE ";" "|" arreg_emulator "${CMAKE_CROSSCOMPILING_EMULATOR}")
target_compile_definitions(cli_test PRIVATE ARREG_EMULATOR="${arreg_emulator}")
add_dependencies(cli_test arreg)
# The host programs' --help, option errors and output permissions, as processes (host builds: no emulator).
if(NOT CMAKE_CROSSCOMPILING AND TARGET arreg_calibrate AND TARGET arreg-render)
  arreg_add_gtest(host_cli_test LABEL unit SOURCES host_cli_test.cpp LIBS)
  target_compile_definitions(host_cli_test PRIVATE ARREG_EXE="$<TARGET_FILE:arreg>"
                                                   ARREG_RENDER_EXE="$<TARGET_FILE:arreg-render>")
  add_dependencies(host_cli_test arreg arreg-render)
  if(TARGET arreg-session)
    target_compile_definitions(host_cli_test PRIVATE ARREG_SESSION_EXE="$<TARGET_FILE:arreg-session>")
    add_dependencies(host_cli_test arreg-session)
  endif()
endif()
if(TARGET arreg_hal_sim)
  arreg_add_gtest(hal_sim_test LABEL unit SOURCES hal_sim_test.cpp LIBS arreg_hal_sim arreg_imu)
  # hal/sim is built without RTTI; UBSan's vptr check (sanitizer builds) needs its typeinfo.
  target_compile_options(hal_sim_test PRIVATE -fno-sanitize=vptr)
endif()
arreg_add_gtest(track_test LABEL unit SOURCES track_test.cpp roi_predictor_test.cpp roi_seeds_test.cpp pattern_projection_test.cpp LIBS
                arreg_track arreg_frontend)
arreg_add_gtest(fusion_test LABEL unit SOURCES fusion_test.cpp inertial_track_test.cpp LIBS arreg_fusion)
# The Xbus MTData2 parser: the documentation's example byte for byte, exact Q32 scales, one counter per rejection.
arreg_add_gtest(imu_parser_test LABEL unit SOURCES imu_parser_test.cpp LIBS arreg_imu)
if(TARGET arreg_sim)
  # the scenarios' IMU streams through the parser and both GyroPredictor instantiations, and the inertial path's
  # allocations (malloc/calloc/realloc wrapped by the linker, operator new replaced)
  arreg_add_gtest(fusion_session_test LABEL unit SOURCES fusion_session_test.cpp LIBS arreg_fusion arreg_sim)
  target_compile_definitions(fusion_session_test PRIVATE ARREG_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sim/scenarios")
  arreg_add_gtest(fusion_alloc_test LABEL unit SOURCES fusion_alloc_test.cpp LIBS arreg_fusion arreg_sim)
  # The simulated MTi: its error model and the Xbus stream it sends, decoded by the firmware's parser.
  arreg_add_gtest(imu_model_test LABEL unit SOURCES imu_model_test.cpp LIBS arreg_sim arreg_imu)
  target_link_options(fusion_alloc_test PRIVATE -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc)
  target_compile_options(fusion_alloc_test PRIVATE -Wno-mismatched-new-delete)
endif()
if(TARGET arreg_session)
  arreg_add_gtest(registration_test LABEL unit SOURCES registration_test.cpp LIBS arreg_session)
  target_compile_options(registration_test PRIVATE -fno-sanitize=vptr)
  # The simulated IMU's mounting and link, and the firmware configuration made from them.
  arreg_add_gtest(imu_mount_test LABEL unit SOURCES imu_mount_test.cpp LIBS arreg_session)
  target_compile_options(imu_mount_test PRIVATE -fno-sanitize=vptr)
endif()
if(TARGET arreg_calibrate)
  arreg_add_gtest(calibrate_imu_test LABEL unit SOURCES calibrate_imu_test.cpp LIBS arreg_calibrate)
  arreg_add_gtest(recording_line_test LABEL unit SOURCES recording_line_test.cpp LIBS arreg_calibrate arreg_app)
endif()

# Zero allocations on the frame path: malloc/calloc/realloc wrapped by the linker, operator new replaced.
arreg_add_gtest(vision_alloc_test LABEL unit SOURCES vision_alloc_test.cpp LIBS arreg_cli)
target_link_options(vision_alloc_test PRIVATE -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc)
# the replaced operator new is malloc-based, so its delete frees with free(): not a mismatch here
target_compile_options(vision_alloc_test PRIVATE -Wno-mismatched-new-delete)

arreg_add_gtest(front_end_test LABEL unit SOURCES front_end_test.cpp LIBS arreg_cli)
arreg_add_gtest(frame_loop_imu_test LABEL unit SOURCES frame_loop_imu_test.cpp LIBS arreg_cli)
arreg_add_gtest(recogniser_test LABEL unit
  SOURCES recogniser_test.cpp
  LIBS arreg_target)
arreg_add_gtest(pose_estimator_test LABEL unit
  SOURCES pose_estimator_test.cpp
  LIBS arreg_cli)
# MonotonicClock's vtable comes from a -fno-rtti library; UBSan's vptr check (sanitizer builds) needs its typeinfo.
target_compile_options(hal_linux_test PRIVATE -fno-sanitize=vptr)
if(TARGET arreg_sim)
  arreg_add_gtest(sim_session_model_test LABEL unit SOURCES sim_session_model_test.cpp LIBS arreg_sim)
  target_compile_definitions(sim_session_model_test PRIVATE ARREG_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sim/scenarios")
endif()

# arreg-fw as a process (posix_spawn; under the emulator for the board build).
if(TARGET arreg-fw)
  arreg_add_gtest(fw_cli_test LABEL unit SOURCES fw_cli_test.cpp LIBS)
  target_compile_definitions(fw_cli_test PRIVATE ARREG_FW_EXE="$<TARGET_FILE:arreg-fw>"
                                                 ARREG_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
                                                 ARREG_EMULATOR="${arreg_emulator}")
  add_dependencies(fw_cli_test arreg-fw)
endif()
