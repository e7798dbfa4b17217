# Hardware-in-the-loop tests: Debian's own kernels under qemu-system (TCG), the program under test in a small
# initramfs, real drivers (vivid, 16550/virtio console, gpio-sim/PL061, bochs-drm). Host preset only; the aarch64
# VM gets the board build's package contents (build/board-aarch64) and guest tools cross-compiled here.
if(CMAKE_CROSSCOMPILING OR NOT TARGET arreg_sim)
  return()
endif()
set(ARREG_HIL_CACHE "${PROJECT_SOURCE_DIR}/build/hil-cache" CACHE PATH "HIL downloads and gpio-sim builds")
set(ARREG_HIL_BOARD_DIR "${PROJECT_SOURCE_DIR}/build/board-aarch64" CACHE PATH "board build with the arm64 package")

# Guest tools, host build (x86-64 guest) ...
foreach(tool vivid_feed v4l2_grab)
  add_executable(${tool} tools/${tool}.cpp)
  target_link_libraries(${tool} PRIVATE arreg_warnings)
endforeach()
add_executable(hil_session_export tools/hil_session_export.cpp)
target_link_libraries(hil_session_export PRIVATE arreg_sim arreg_warnings)
# ... and static aarch64 builds for the arm64 guest (the tools need no library beyond libc and libstdc++).
find_program(ARREG_AARCH64_CXX aarch64-linux-gnu-g++)
set(arm64_tools "")
if(ARREG_AARCH64_CXX)
  foreach(tool vivid_feed v4l2_grab)
    add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/bin/arm64/${tool}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/bin/arm64
      COMMAND ${ARREG_AARCH64_CXX} -std=c++20 -O2 -Wall -Wextra -Werror -static
              -o ${CMAKE_BINARY_DIR}/bin/arm64/${tool} ${CMAKE_CURRENT_SOURCE_DIR}/tools/${tool}.cpp
      DEPENDS tools/${tool}.cpp VERBATIM)
    list(APPEND arm64_tools ${CMAKE_BINARY_DIR}/bin/arm64/${tool})
  endforeach()
endif()
add_custom_target(hil_tools ALL DEPENDS ${arm64_tools} vivid_feed v4l2_grab hil_session_export)

set(fw "")
if(TARGET arreg-fw)
  set(fw $<TARGET_FILE:arreg-fw>)
endif()
set(arreg_cli "")
if(TARGET arreg)
  set(arreg_cli $<TARGET_FILE:arreg>)
endif()
set(device_test "")
if(TARGET hal_linux_device_test)
  set(device_test $<TARGET_FILE:hal_linux_device_test>)
endif()
set(run ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh)
set(env ARREG_HIL_CACHE=${ARREG_HIL_CACHE} ARREG_HIL_WORK=${CMAKE_CURRENT_BINARY_DIR}
        ARREG_HIL_BIN=${CMAKE_BINARY_DIR}/bin ARREG_HIL_FW=${fw} ARREG_HIL_ARREG=${arreg_cli}
        ARREG_HIL_DEVICE_TEST=${device_test} ARREG_HIL_BOARD_DIR=${ARREG_HIL_BOARD_DIR} ARREG_ROOT=${PROJECT_SOURCE_DIR})

# The fixture downloads (once, cached) and renders the session frames, the IMU bytes and the host reference.
add_test(NAME hil.prepare COMMAND ${CMAKE_COMMAND} -E env ${env} bash ${run} prepare)
set_tests_properties(hil.prepare PROPERTIES LABELS hil FIXTURES_SETUP hil TIMEOUT 900 SKIP_RETURN_CODE 77)
# x86_device: hal_linux_device_test (tests/device/) against the x86 VM's vivid, gpio-sim and framebuffer.
foreach(t x86_session arm64_session x86_faults arm64_faults x86_device)
  add_test(NAME hil.${t} COMMAND ${CMAKE_COMMAND} -E env ${env} bash ${run} ${t})
  # RESOURCE_LOCK: one VM at a time (2 cores: two TCG guests would starve each other and the paced feeders).
  set_tests_properties(hil.${t} PROPERTIES LABELS hil FIXTURES_REQUIRED hil TIMEOUT 330 SKIP_RETURN_CODE 77
                       RESOURCE_LOCK hil_vm RUN_SERIAL TRUE)
endforeach()
