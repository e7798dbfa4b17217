# arreg-fw, the board program: the frame loop on the Linux backend (chosen by linking arreg_hal_linux), configured
# from files read at init (io/). src/arreg_fw_main.cpp is its wiring file.
add_executable(arreg-fw src/arreg_fw_main.cpp)
target_compile_definitions(arreg-fw PRIVATE ARREG_VERSION="${PROJECT_VERSION}")
target_link_libraries(arreg-fw PRIVATE arreg_app arreg_io arreg_hal_linux arreg_firmware_flags)
# Only the shared libraries it calls are NEEDED (io's libpng is for frame files, which arreg-fw never reads): the
# package's Depends list is exactly these.
target_link_options(arreg-fw PRIVATE -Wl,--as-needed)
