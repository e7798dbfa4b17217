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

# The layering rule of STYLE.md, by include text and by CMake target links.
add_subdirectory(layering)

# The repository describes the product (hygiene/process_words.py) and its comments name paths that exist
# (hygiene/comment_paths.py). Each check runs on the tracked files (77, skipped, outside a git checkout) and on a
# fixture whose hits it must report exactly (hygiene/expect_output.py), so a check that misses them fails.
find_program(ARREG_PYTHON3 python3 REQUIRED)
set(arreg_hygiene ${CMAKE_CURRENT_SOURCE_DIR}/hygiene)
set(arreg_words_fixture ${arreg_hygiene}/fixtures/process_words)
set(arreg_paths_fixture ${arreg_hygiene}/fixtures/comment_paths)
add_test(NAME hygiene.process_words
         COMMAND ${ARREG_PYTHON3} ${arreg_hygiene}/process_words.py ${PROJECT_SOURCE_DIR})
add_test(NAME hygiene.process_words_catches
         COMMAND ${ARREG_PYTHON3} ${arreg_hygiene}/expect_output.py 1 ${arreg_words_fixture}/expected.txt --
                 ${ARREG_PYTHON3} ${arreg_hygiene}/process_words.py ${arreg_words_fixture}
                 --files hits.cpp hits.sh passes.cpp binary.bin)
add_test(NAME hygiene.comment_paths
         COMMAND ${ARREG_PYTHON3} ${arreg_hygiene}/comment_paths.py ${PROJECT_SOURCE_DIR})
add_test(NAME hygiene.comment_paths_catches
         COMMAND ${ARREG_PYTHON3} ${arreg_hygiene}/expect_output.py 1 ${arreg_paths_fixture}/expected.txt --
                 ${ARREG_PYTHON3} ${arreg_hygiene}/comment_paths.py ${arreg_paths_fixture}
                 --files firmware/core/include/core/limits.hpp firmware/vision/src/stage.cpp tests/CMakeLists.txt
                         tests/check.py tests/run.sh tests/unit/stage_test.cpp)
set_tests_properties(hygiene.process_words hygiene.process_words_catches hygiene.comment_paths
                     hygiene.comment_paths_catches PROPERTIES LABELS unit SKIP_RETURN_CODE 77)

# hal/linux against real drivers, a guest-side program for the VMs (hil.x86_device runs it; it is no ctest of its
# own: the build host has none of its devices). Before hil/, which names its target.
add_subdirectory(device)

# clang-format and clang-tidy over the tree (host build only; tests/lint/CMakeLists.txt).
add_subdirectory(lint)

foreach(dir unit property golden timing hil fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The docs agree with the code: the budget tables of docs/timing_budget.md equal budgets.json and the firmware's
# constants, every repository path the docs name exists, README.md stays short. The second test checks wrong
# copies of the docs and passes only when the checker rejects each. Host builds only (it reads the source tree).
find_program(ARREG_PYTHON3 python3)
if(ARREG_PYTHON3 AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME docs.check COMMAND ${ARREG_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_docs.py
                                   --repo ${PROJECT_SOURCE_DIR})
  add_test(NAME docs.check_rejects_wrong_copies
           COMMAND ${ARREG_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_docs.py --self-test --repo ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs.check docs.check_rejects_wrong_copies PROPERTIES LABELS unit TIMEOUT 60)
endif()

# The set-up is sized to the job: the main job installs none of the tests' packages (setup/package_lists.sh).
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME setup.package_lists COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/setup/package_lists.sh ${PROJECT_SOURCE_DIR})
  add_test(NAME setup.package_lists_catches
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/setup/package_lists.sh ${PROJECT_SOURCE_DIR} --self-test)
  set_tests_properties(setup.package_lists setup.package_lists_catches PROPERTIES LABELS unit TIMEOUT 60)
endif()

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
