cmake_minimum_required(VERSION 3.25)
project(arreg VERSION 0.1.0 DESCRIPTION "CCC fiducial registration firmware" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(ARREG_BUILD_TESTS "Build the test suite" ON)
option(ARREG_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(ARREG_BUILD_SIM "Build sim/ (renderer, scenarios) and the host tools" ON)

# ---- Dependencies: Debian packages only ------------------------------------------------------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiod>=1.6)

# ---- Flags -------------------------------------------------------------------------------------------------------
# Our own code: warnings are errors.
add_library(arreg_warnings INTERFACE)
target_compile_options(arreg_warnings INTERFACE -Wall -Wextra -Werror)
# firmware/ and hal/: no exceptions, no RTTI; Eigen never allocates and its asserts survive release builds.
# -fstack-usage and -fcallgraph-info=su write each function's frame and direct calls next to its object, for the
# static stack bound of tests/timing/stack_callgraph.py.
add_library(arreg_firmware_flags INTERFACE)
target_compile_options(arreg_firmware_flags INTERFACE -fno-exceptions -fno-rtti -fstack-usage -fcallgraph-info=su)
target_compile_definitions(arreg_firmware_flags INTERFACE EIGEN_NO_MALLOC)
target_link_libraries(arreg_firmware_flags INTERFACE arreg_warnings)

add_subdirectory(firmware)
add_subdirectory(hal)
add_subdirectory(io)
# The board's Debian package (arreg-fw, unit, config, models): `--target package`.
add_subdirectory(packaging)
if(ARREG_BUILD_SIM)
  add_subdirectory(sim)
endif()
add_subdirectory(apps)
if(ARREG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
