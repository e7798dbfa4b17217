# Device tests: hal_linux_device_test is a guest-side program for the VMs; hil.x86_device (tests/hil/) runs it in
# the x86 VM. It is not run on the build host (no vivid, GPIO chip or framebuffer) and exits 77 when none of its
# devices exists.
add_executable(hal_linux_device_test hal_linux_device_test.cpp)
target_link_libraries(hal_linux_device_test PRIVATE arreg_hal_linux GTest::gtest arreg_warnings arreg_test_support)
target_compile_options(hal_linux_device_test PRIVATE -fno-sanitize=vptr)  # hal/linux: no RTTI
