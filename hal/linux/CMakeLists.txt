# hal/linux: the Linux backend, the only code that sees kernel and POSIX headers. V4L2 camera, termios IMU link,
# libgpiod (v1 API) lines, framebuffer display, CLOCK_MONOTONIC; linux_platform.cpp is the wiring file.
add_library(arreg_hal_linux STATIC
  monotonic_clock.cpp
  sys_io.cpp
  v4l2_camera.cpp
  serial_link.cpp
  gpiod_line.cpp
  fb_display.cpp
  linux_platform.cpp)
target_include_directories(arreg_hal_linux PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arreg_hal_linux PUBLIC arreg_hal_interface PkgConfig::GPIOD PRIVATE arreg_firmware_flags)
