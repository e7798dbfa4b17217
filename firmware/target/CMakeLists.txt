# firmware/target: 5-point pattern recognition and identification (paper §3.2).
add_library(arreg_target STATIC src/recogniser.cpp src/projective.cpp)
target_include_directories(arreg_target PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# vision/ccc.hpp is header only: the CCC record is the front end's output and this stage's input.
target_link_libraries(arreg_target PUBLIC arreg_vision)
target_link_libraries(arreg_target PUBLIC arreg_core PRIVATE arreg_firmware_flags)
