arreg_add_gtest(overlay_property_test LABEL property
  SOURCES overlay_projection_property_test.cpp
  LIBS arreg_overlay)
# Property tests: long randomised runs with a printed seed (ARREG_PROPERTY_SEED overrides it).
if(TARGET arreg_sim)
  arreg_add_gtest(imu_stream_property_test LABEL property SOURCES imu_stream_property_test.cpp LIBS arreg_imu arreg_sim)
endif()
arreg_add_gtest(pose_property_test LABEL property
  SOURCES pose_property_test.cpp
  LIBS arreg_pose)
arreg_add_gtest(vision_property_test LABEL property SOURCES vision_property_test.cpp LIBS arreg_vision)
arreg_add_gtest(recogniser_property_test LABEL property
  SOURCES recogniser_property_test.cpp
  LIBS arreg_target)
arreg_add_gtest(pipeline_property_test LABEL property
  SOURCES pipeline_property_test.cpp
  LIBS arreg_cli)
arreg_add_gtest(roi_exactness_property_test LABEL property
  SOURCES roi_exactness_property_test.cpp
  LIBS arreg_cli arreg_track)
# The 32-bit targets' software 128-bit integer against the builtin (only where the builtin exists to compare with).
arreg_add_gtest(int128_property_test LABEL property SOURCES int128_property_test.cpp LIBS arreg_core)
# The threshold stage against its plain per-pixel reference (masks, tile thresholds, no-edge tiles).
arreg_add_gtest(threshold_property_test LABEL property SOURCES threshold_property_test.cpp LIBS arreg_vision)
arreg_add_gtest(refinement_sums_property_test LABEL property
  SOURCES refinement_sums_property_test.cpp
  LIBS arreg_vision)
