# Formatting and static checks (toolchain/format.sh, toolchain/tidy.sh), when clang-format / clang-tidy are
# installed. Registered in the host build only: the result does not depend on the build's flavour, so the
# sanitizer and board builds (whose compile database has the cross compiler's flags) do not repeat them.
# lint.*_catches write planted faults into the build tree and check that each one is reported.
string(FIND "${CMAKE_CXX_FLAGS}" "-fsanitize" arreg_lint_sanitized)
if(CMAKE_CROSSCOMPILING OR NOT arreg_lint_sanitized EQUAL -1)
  return()
endif()

find_program(ARREG_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(ARREG_CLANG_FORMAT)
  add_test(NAME lint.clang_format
           COMMAND ${CMAKE_COMMAND} -E env ARREG_CLANG_FORMAT=${ARREG_CLANG_FORMAT}
                   bash ${PROJECT_SOURCE_DIR}/toolchain/format.sh --check)
  add_test(NAME lint.clang_format_catches
           COMMAND ${CMAKE_COMMAND} -E env ARREG_CLANG_FORMAT=${ARREG_CLANG_FORMAT}
                   bash ${CMAKE_CURRENT_SOURCE_DIR}/lint_catches.sh format ${CMAKE_CURRENT_BINARY_DIR}/format_catches)
  set_tests_properties(lint.clang_format lint.clang_format_catches PROPERTIES LABELS unit TIMEOUT 120)
endif()

find_program(ARREG_CLANG_TIDY NAMES clang-tidy-14 clang-tidy)
if(ARREG_CLANG_TIDY)
  # firmware/, hal/ and io/ two files at a time (~75 s alone on two cores): it takes both of ctest's slots.
  add_test(NAME lint.clang_tidy
           COMMAND ${CMAKE_COMMAND} -E env ARREG_CLANG_TIDY=${ARREG_CLANG_TIDY} ARREG_TIDY_JOBS=2
                   bash ${PROJECT_SOURCE_DIR}/toolchain/tidy.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(lint.clang_tidy PROPERTIES LABELS lint TIMEOUT 600 PROCESSORS 2)
  add_test(NAME lint.clang_tidy_catches
           COMMAND ${CMAKE_COMMAND} -E env ARREG_CLANG_TIDY=${ARREG_CLANG_TIDY}
                   bash ${CMAKE_CURRENT_SOURCE_DIR}/lint_catches.sh tidy ${CMAKE_CURRENT_BINARY_DIR}/tidy_catches)
  set_tests_properties(lint.clang_tidy_catches PROPERTIES LABELS unit TIMEOUT 120)
endif()
