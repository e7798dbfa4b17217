# The board's Debian package (CPack DEB): arreg-fw, its systemd unit, the default config (a conffile) and the
# models (camera intrinsics and target). Flashing the board = installing this package into its root filesystem.
# `cmake --build <dir> --target package` (or `cpack --config <dir>/CPackConfig.cmake`) writes
# <dir>/arreg-fw_<version>_<arch>.deb.
install(TARGETS arreg-fw RUNTIME DESTINATION bin COMPONENT fw)
install(FILES arreg-fw.service DESTINATION /lib/systemd/system COMPONENT fw)
install(FILES arreg-fw.json DESTINATION /etc/arreg COMPONENT fw)
install(FILES ${PROJECT_SOURCE_DIR}/tests/data/camera_default.json DESTINATION share/arreg RENAME camera.json COMPONENT fw)
install(FILES ${PROJECT_SOURCE_DIR}/tests/data/target_default.json DESTINATION share/arreg RENAME target.json COMPONENT fw)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION share/doc/arreg-fw COMPONENT fw)

# Debian architecture names of the processors we build for.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  set(arreg_deb_arch arm64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^arm")
  set(arreg_deb_arch armhf)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  set(arreg_deb_arch amd64)
else()
  message(FATAL_ERROR "no Debian architecture known for ${CMAKE_SYSTEM_PROCESSOR}")
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME arreg-fw)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "CCC fiducial registration firmware for a belt-worn AR board")
set(CPACK_PACKAGE_CONTACT "arreg maintainers <arreg@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_COMPONENTS_ALL fw)
set(CPACK_DEB_COMPONENT_INSTALL OFF)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${arreg_deb_arch})
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
# Listed by hand: dpkg-shlibdeps cannot resolve foreign-architecture libraries in a cross build. arreg-fw is linked
# with --as-needed, so these are exactly its NEEDED entries (checked by tests/package/check_deb.sh).
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libc6 (>= 2.36), libgcc-s1, libstdc++6 (>= 12), libgpiod2 (>= 1.6)")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_CURRENT_SOURCE_DIR}/conffiles)
set(CPACK_OUTPUT_FILE_PREFIX ${CMAKE_BINARY_DIR})
set(CPACK_STRIP_FILES TRUE)
set(arreg_deb_arch ${arreg_deb_arch} PARENT_SCOPE)
include(CPack)
