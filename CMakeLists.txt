cmake_minimum_required(VERSION 3.18)
project(vpr VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VPR_NATIVE_ARCH "Optimise for the CPU of the build machine (-march=native); OFF for portable binaries and packages (cpack refuses a native build)" ON)
option(VPR_WERROR "Treat warnings in project code as errors" OFF)
option(VPR_BUILD_TESTS "Build the tests" ON)
option(VPR_BUILD_BENCH "Build the benchmarks" ON)

# Warnings for project targets only (third-party headers come in as SYSTEM includes).
add_library(vpr_warnings INTERFACE)
target_compile_options(vpr_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor)
if(VPR_WERROR)
  target_compile_options(vpr_warnings INTERFACE -Werror)
endif()
if(VPR_NATIVE_ARCH)
  add_compile_options(-march=native)
endif()
# No build path in any binary: __FILE__ in library macros (OpenSSL's OPENSSL_free, asserts) would
# otherwise name the source and build trees in installed programs (tests/install checks). The
# build tree is listed last so that it wins when it lies inside the source tree.
add_compile_options("-ffile-prefix-map=${CMAKE_SOURCE_DIR}/=" "-ffile-prefix-map=${CMAKE_BINARY_DIR}/=")

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs dnn videoio)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
# Image headers and strict JPEG checking before OpenCV decodes (common/io/image_*.cc).
find_package(JPEG REQUIRED)
find_package(TIFF REQUIRED)
find_package(Threads REQUIRED)
# Every executable's command line (common/util/command_line.h); Debian libcli11-dev, header-only.
find_package(CLI11 2.1 CONFIG REQUIRED)

add_subdirectory(common)
add_subdirectory(idl)
add_subdirectory(extractor)
add_subdirectory(matcher)
add_subdirectory(cli)

# Install, the exported package and the .deb (docs/deployment.md): one place, naming the targets.
include(cmake/VprInstall.cmake)
include(cmake/VprPackage.cmake)

if(VPR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VPR_BUILD_BENCH)
  add_subdirectory(bench)
endif()
