# arreg_frontend: the one sequencer of the CCC stages (vision/): the full frame, the tracking windows and the seeds.
# Takes no clock: callers time it (a StageObserver sees each stage's end).
add_library(arreg_frontend STATIC src/front_end.cpp src/roi_front_end.cpp src/roi_seeds.cpp)
target_include_directories(arreg_frontend PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arreg_frontend PUBLIC arreg_core arreg_vision PRIVATE arreg_firmware_flags)
