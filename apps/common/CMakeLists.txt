# arreg_cli_args: the command-line number parsing the host programs share (include/cli_args/cli_args.hpp).
add_library(arreg_cli_args INTERFACE)
target_include_directories(arreg_cli_args INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
