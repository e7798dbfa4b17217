# arreg-render: renders frames of CCC targets with their ground truth (sim/), for samples, golden frames and tests.
add_executable(arreg-render src/render_frames.cpp)
target_link_libraries(arreg-render PRIVATE arreg_sim arreg_cli_args arreg_warnings)
