# GoogleTest + CTest. Labels: unit, property, golden, timing, hil, fuzz, lint.
# GoogleTest is built from Debian's source package (googletest) so host, sanitizer and board builds all get one
# compiled with their own compiler and flags.
set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
add_subdirectory(/usr/src/googletest ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
include(GoogleTest)

add_library(arreg_test_support INTERFACE)
target_include_directories(arreg_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(arreg_test_support INTERFACE GTest::gtest_main arreg_warnings)
if(CMAKE_CROSSCOMPILING_EMULATOR)
  target_compile_definitions(arreg_test_support INTERFACE ARREG_UNDER_EMULATOR=1)
endif()

# arreg_add_gtest(NAME LABEL <label> SOURCES <files...> LIBS <libs...>)
function(arreg_add_gtest name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE arreg_test_support ${ARG_LIBS})
  # Every test gets a timeout, so a hang fails the run instead of stalling CI.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS ${ARG_LABEL} TIMEOUT 300)
endfunction()

# The layering rule of STYLE.md, checked in the build: firmware/ includes no kernel, iostream, thread, hal/linux
# or sim headers.
add_test(NAME layering.firmware_includes
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layering_check.cmake)
set_tests_properties(layering.firmware_includes PROPERTIES LABELS unit)

# clang-format and clang-tidy over the tree (host build only; tests/lint/CMakeLists.txt).
add_subdirectory(lint)

foreach(dir unit property golden timing hil fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# hal/linux against real drivers, a guest-side program for the VMs (not a ctest here: exits 77 without devices).
add_subdirectory(device)

# Benchmarks (Google Benchmark), only with ARREG_BUILD_BENCH.
if(ARREG_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# The board's Debian package: built here with CPack, then its contents checked (board builds only).
if(CMAKE_CROSSCOMPILING AND TARGET arreg-fw)
  add_test(NAME package.contents
           COMMAND bash -c "cd '${CMAKE_BINARY_DIR}' && '${CMAKE_CPACK_COMMAND}' --config CPackConfig.cmake >/dev/null && bash '${CMAKE_CURRENT_SOURCE_DIR}/package/check_deb.sh' '${CMAKE_BINARY_DIR}/arreg-fw_${PROJECT_VERSION}_${arreg_deb_arch}.deb' ${arreg_deb_arch} ${ARREG_HOST_BIN_DIR}/arreg-fw")
  set_tests_properties(package.contents PROPERTIES LABELS unit TIMEOUT 300)
endif()
