# arreg_track: prediction and filtering between frames: the still-frame pose filter and the ROI predictor (the
# windows and seeds the front end's tracking modes search).
add_library(arreg_track STATIC src/pose_filter.cpp src/roi_predictor.cpp src/pattern_projection.cpp)
target_include_directories(arreg_track PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arreg_track PUBLIC arreg_core arreg_frontend PRIVATE arreg_firmware_flags)
