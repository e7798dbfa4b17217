# The layering rule of STYLE.md, checked in the build twice: by include text (includes.cmake) and by the CMake
# target graph (links.cmake, on the links this configure step records). Each check also runs on a fixture that
# breaks the rule and must be caught.
set(layering_targets arreg_core arreg_vision arreg_frontend arreg_target arreg_pose arreg_track arreg_imu arreg_fusion
    arreg_overlay arreg_app arreg-fw arreg_hal_interface arreg_hal_linux arreg_io arreg_cli arreg_sim arreg_hal_sim
    arreg_session)
set(links_text "")
set(present "")
foreach(tgt IN LISTS layering_targets)
  if(NOT TARGET ${tgt})
    continue()
  endif()
  get_target_property(type ${tgt} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    get_target_property(deps ${tgt} INTERFACE_LINK_LIBRARIES)
  else()
    get_target_property(deps ${tgt} LINK_LIBRARIES)
  endif()
  if(NOT deps)
    set(deps "")
  endif()
  list(APPEND present ${tgt})
  string(APPEND links_text "set(links_${tgt} ${deps})\n")
endforeach()
# the HAL and io rules apply where the target exists; host programs' libraries are only followed, not checked
set(checked ${present})
list(REMOVE_ITEM checked arreg_cli arreg_sim arreg_hal_sim arreg_session)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/target_links.cmake "set(checked_targets ${checked})\n${links_text}")

add_test(NAME layering.firmware_includes
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/includes.cmake)
add_test(NAME layering.includes_catches
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/fixtures/tree
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/includes.cmake)
add_test(NAME layering.target_links
         COMMAND ${CMAKE_COMMAND} -DLINKS=${CMAKE_CURRENT_BINARY_DIR}/target_links.cmake
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/links.cmake)
add_test(NAME layering.target_links_catches
         COMMAND ${CMAKE_COMMAND} -DLINKS=${CMAKE_CURRENT_SOURCE_DIR}/fixtures/bad_links.cmake
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/links.cmake)
set_tests_properties(layering.firmware_includes layering.target_links layering.includes_catches
                     layering.target_links_catches PROPERTIES LABELS unit)
# the fixtures must fail, each for its own faults (and the board's wiring file must not be flagged)
set_tests_properties(layering.includes_catches PROPERTIES
  PASS_REGULAR_EXPRESSION "stage_with_clock.hpp: #include \"hal/clock.hpp\";#include \"io/config_files.hpp\""
  FAIL_REGULAR_EXPRESSION "wiring.hpp")
set_tests_properties(layering.target_links_catches PROPERTIES
  PASS_REGULAR_EXPRESSION "arreg_vision links arreg_sim.*arreg_frontend links arreg_hal_sim.*arreg_track reaches arreg_hal_sim")
