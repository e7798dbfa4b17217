# hal/linux: the Linux backend, the only code that sees kernel and POSIX headers. V4L2 camera, termios IMU link,
# libgpiod (v1 API) lines, framebuffer display, CLOCK_MONOTONIC; linux_platform.cpp is the wiring file.
add_library(arreg_hal_linux STATIC
  src/monotonic_clock.cpp
  src/sys_io.cpp
  src/v4l2_camera.cpp
  src/serial_link.cpp
  src/gpiod_line.cpp
  src/fb_display.cpp
  src/linux_platform.cpp)
target_include_directories(arreg_hal_linux PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arreg_hal_linux PUBLIC arreg_hal_interface PkgConfig::GPIOD PRIVATE arreg_firmware_flags)
