# arreg_track: pose filtering between frames (still-frame averaging) and ROI tracking (window prediction and the
# windowed CCC front end); inertial fusion later.
add_library(arreg_track STATIC src/pose_filter.cpp src/roi_predictor.cpp src/roi_front_end.cpp src/roi_seeds.cpp
            src/window_threshold.cpp)
target_include_directories(arreg_track PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arreg_track PUBLIC arreg_core arreg_vision arreg_hal_interface PRIVATE arreg_firmware_flags)
