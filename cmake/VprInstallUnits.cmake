# Install-time script (install(SCRIPT) from VprInstall.cmake): writes the systemd units of
# deploy/systemd/ with the programs' path of the prefix being installed to. The shipped units name
# /usr/local/bin (the default prefix); `cmake --install --prefix P` and the .deb (/usr) get theirs.
# VPR_UNITS, VPR_UNIT_DIR and VPR_BIN_DIR are set by an install(CODE) just before.
set(unit_dir "${CMAKE_INSTALL_PREFIX}/${VPR_UNIT_DIR}")
foreach(unit ${VPR_UNITS})
  get_filename_component(name ${unit} NAME)
  file(READ ${unit} text)
  string(REPLACE "/usr/local/bin/" "${CMAKE_INSTALL_PREFIX}/${VPR_BIN_DIR}/" text "${text}")
  message(STATUS "Installing: $ENV{DESTDIR}${unit_dir}/${name}")
  file(MAKE_DIRECTORY "$ENV{DESTDIR}${unit_dir}")
  file(WRITE "$ENV{DESTDIR}${unit_dir}/${name}" "${text}")
  list(APPEND CMAKE_INSTALL_MANIFEST_FILES "${unit_dir}/${name}")
endforeach()
