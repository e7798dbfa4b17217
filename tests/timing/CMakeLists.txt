# Timing-budget verification (label `timing`): instruction counts per stage under valgrind's callgrind against
# tests/timing/budgets.json, static RAM of the board program and the deepest stack against the same file.
# docs/timing_budget.md is the written budget. The callgrind tests need the host build with sim/ (rendered frames)
# and valgrind: they are not registered in the board build (no valgrind under qemu-user) nor in sanitizer builds
# (valgrind and ASan do not mix; test.sh also excludes the label there).
set(ARREG_TIMING_BUDGET_FILE ${CMAKE_CURRENT_SOURCE_DIR}/budgets.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ARREG_TIMING_BUDGET_FILE})
string(FIND "${CMAKE_CXX_FLAGS}" "-fsanitize" ARREG_SANITIZED)

if(TARGET arreg_sim AND NOT CMAKE_CROSSCOMPILING AND ARREG_SANITIZED EQUAL -1)
  find_program(ARREG_VALGRIND valgrind)
  add_executable(timing_probe timing_probe.cpp)
  target_include_directories(timing_probe PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/support)
  target_link_libraries(timing_probe PRIVATE arreg_cli arreg_sim arreg_warnings)
  if(ARREG_VALGRIND)
    arreg_add_gtest(timing_budget_test LABEL timing SOURCES budget_test.cpp LIBS arreg_core arreg_fusion arreg_sim)
    target_compile_definitions(timing_budget_test PRIVATE ARREG_VALGRIND="${ARREG_VALGRIND}"
                               ARREG_TIMING_PROBE="$<TARGET_FILE:timing_probe>"
                               ARREG_TIMING_BUDGET_FILE="${ARREG_TIMING_BUDGET_FILE}")
    add_dependencies(timing_budget_test timing_probe)
  else()
    message(WARNING "valgrind not found: the callgrind timing-budget tests are not registered (toolchain/setup.sh "
                    "installs it)")
  endif()
endif()

# Memory budgets, read from the same file at configure time (string(JSON)), checked in every build that runs the
# label: the host's, and the board's (the stack test under qemu-aarch64, the static RAM check on the host side with
# readelf on the aarch64 binary).
file(READ ${ARREG_TIMING_BUDGET_FILE} ARREG_BUDGETS_JSON)
string(JSON ARREG_STACK_BUDGET GET "${ARREG_BUDGETS_JSON}" memory stack_bytes)
string(JSON ARREG_STATIC_RAM_BUDGET GET "${ARREG_BUDGETS_JSON}" memory static_ram_bytes)

arreg_add_gtest(timing_stack_test LABEL timing SOURCES stack_test.cpp LIBS arreg_cli)
target_include_directories(timing_stack_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(timing_stack_test PRIVATE ARREG_STACK_BUDGET_BYTES=${ARREG_STACK_BUDGET})

# The static bound on the same stack: the deepest direct call chain from FrameLoop::step / init over gcc's
# call-graph files (-fcallgraph-info=su on firmware/ and hal/, set in the top-level CMakeLists.txt).
find_program(ARREG_PYTHON3 python3)
if(ARREG_PYTHON3)
  add_test(NAME timing.stack_callgraph
           COMMAND ${ARREG_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/stack_callgraph.py ${CMAKE_BINARY_DIR}
                   ${ARREG_STACK_BUDGET})
  set_tests_properties(timing.stack_callgraph PROPERTIES LABELS timing)
endif()

if(NOT CMAKE_READELF)
  find_program(CMAKE_READELF readelf)
endif()
# The board programs: `arreg` (detect), and `arreg-fw` (the frame loop on hal/linux) where it is built.
foreach(program arreg arreg-fw)
  if(TARGET ${program} AND CMAKE_READELF)
    add_test(NAME timing.static_ram.${program}
             COMMAND ${CMAKE_COMMAND} -DREADELF=${CMAKE_READELF} -DBINARY=$<TARGET_FILE:${program}>
                     -DBUDGET=${ARREG_STATIC_RAM_BUDGET} -P ${CMAKE_CURRENT_SOURCE_DIR}/static_ram_check.cmake)
    set_tests_properties(timing.static_ram.${program} PROPERTIES LABELS timing)
  endif()
endforeach()
