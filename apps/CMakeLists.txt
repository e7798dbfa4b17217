# apps/: host programs (and `arreg`, also built for the board for the identity checks). They may use anything.
add_subdirectory(common)
add_subdirectory(arreg)
if(ARREG_BUILD_SIM)
  add_subdirectory(render)
  # The session program needs giflib (Debian libgif-dev) for its animated GIF; without it (e.g. a cross build
  # whose sysroot lacks it) the session program and its tests are left out.
  find_package(GIF QUIET)
  if(GIF_FOUND)
    add_subdirectory(session)
  else()
    message(STATUS "giflib not found: arreg-session and the session tests are not built")
  endif()
endif()
