# hal/files: image files (PGM, PNG through libpng), a strict JSON reader into fixed point, and the camera and target
# files. Uses libc stdio at init and per frame for the command-line tool; no exceptions, no RTTI.
add_library(arreg_hal_files STATIC
  error_text.cpp
  file_util.cpp
  image_file.cpp
  json_number.cpp
  json_reader.cpp
  config_files.cpp
  fw_config.cpp)
target_include_directories(arreg_hal_files PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arreg_hal_files PUBLIC arreg_hal_interface PRIVATE PNG::PNG arreg_firmware_flags)
