# hal/: interfaces in include/hal, each backend a sibling library.
add_library(arreg_hal_interface INTERFACE)
target_include_directories(arreg_hal_interface INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arreg_hal_interface INTERFACE arreg_core)
add_subdirectory(linux)
# hal/sim puts sim/ models behind the HAL: host builds only (ARREG_BUILD_SIM).
if(ARREG_BUILD_SIM)
  add_subdirectory(sim)
endif()
