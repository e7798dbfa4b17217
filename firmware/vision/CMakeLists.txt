# arreg_vision: the CCC front end stages (threshold, morphology, labelling, pairing, refinement). Integer and
# fixed point only, no heap, no exceptions; app/ sequences the stages.
add_library(arreg_vision STATIC
  src/threshold.cpp
  src/threshold_tiles.cpp
  src/pixel_kernels.cpp
  src/pixel_kernels_sse2.cpp
  src/pixel_kernels_avx2.cpp
  src/pixel_kernels_avx512.cpp
  src/pixel_kernels_neon.cpp
  src/morphology.cpp
  src/labelling.cpp
  src/pairing.cpp
  src/candidate_merge.cpp
  src/bias_windows.cpp
  src/refinement_budget.cpp
  src/refinement.cpp
  src/refinement_sums.cpp
  src/refinement_sums_reference.cpp
  src/refinement_kernels.cpp
  src/refinement_kernels_x86.cpp
  src/refinement_kernels_avx512.cpp
  src/refinement_kernels_neon.cpp
  src/window_threshold.cpp
)
target_include_directories(arreg_vision PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arreg_vision PUBLIC arreg_core PRIVATE arreg_firmware_flags)
# The labelling's per-run moment sums are six scalar adds into one component; GCC's SLP vectoriser packs them into
# SSE/NEON pairs that take twice the instructions (shuffles in and out) for no gain: keep them scalar.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(src/labelling.cpp PROPERTIES COMPILE_OPTIONS -fno-tree-slp-vectorize)
endif()
