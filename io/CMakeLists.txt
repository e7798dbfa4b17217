# arreg_io: file formats, read at init (arreg-fw's configuration) or by host programs: image files (PGM, PNG
# through libpng), a strict JSON reader into fixed point, the camera, target and arreg-fw configuration files.
# libc stdio only; no exceptions, no RTTI.
add_library(arreg_io STATIC
  src/error_text.cpp
  src/file_util.cpp
  src/image_file.cpp
  src/json_number.cpp
  src/json_reader.cpp
  src/config_files.cpp
  src/fw_config.cpp)
target_include_directories(arreg_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arreg_io PUBLIC arreg_core arreg_hal_interface PRIVATE PNG::PNG arreg_firmware_flags)
