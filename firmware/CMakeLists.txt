# firmware/: what runs on the board, one static library per folder (include/<module>/ + src/), listed in the order
# data flows through them. Nothing here includes hal/linux, sim/, <iostream>, <thread> or kernel headers, and no
# firmware library links sim/ or hal/sim (tests/layering/: checked by include text and by CMake target links).
foreach(dir core vision frontend target pose track imu fusion overlay app board)
  add_subdirectory(${dir})
endforeach()
