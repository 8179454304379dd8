# `cpack -G DEB` in the build folder (docs/deployment.md, "The .deb"): two packages, vpr (programs,
# data, systemd units, docs) and libvpr-dev (headers, static libraries, CMake package, vpr.pc).
# A package must run on any x86-64 machine: a build with -march=native is refused at cpack time
# (VprPackageCheck.cmake) unless VPR_PACKAGE_NATIVE=1 is in the environment.
set(CPACK_PACKAGE_NAME vpr)
set(CPACK_PACKAGE_VENDOR "vpr")
set(CPACK_PACKAGE_CONTACT "vpr maintainers <vpr@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Region-VLAD visual place recognition as Fast DDS services")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The runtime's Depends come from the shared libraries the programs link (dpkg-shlibdeps), so they
# name exactly the Debian packages used, with their versions.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME vpr)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "fastdds-tools")
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION
  "vpr, vpr-matcher and vpr-extractor with the DDS profiles, model specs and systemd units")
# The -dev package: static libraries, so a user needs the -dev packages of what they link.
set(CPACK_DEBIAN_DEV_PACKAGE_NAME libvpr-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
  "libopencv-dev, libeigen3-dev, zlib1g-dev, libjpeg-dev, libtiff-dev, libfastrtps-dev (>= 2.9), libfastcdr-dev, libssl-dev, libtinyxml2-dev, libcli11-dev")
set(CPACK_COMPONENT_DEV_DESCRIPTION
  "Headers, static libraries, CMake package (find_package(vpr): vpr::core, vpr::client) and vpr.pc")
set(CPACK_PROJECT_CONFIG_FILE ${PROJECT_BINARY_DIR}/VprPackageCheck.cmake)
configure_file(${CMAKE_CURRENT_LIST_DIR}/VprPackageCheck.cmake.in ${PROJECT_BINARY_DIR}/VprPackageCheck.cmake @ONLY)
include(CPack)
