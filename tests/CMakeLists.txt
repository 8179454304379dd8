# Unit and integration tests, one executable per test file, mirroring the source tree
# (tests/common/vlad/kmeans_test.cc tests common/vlad/kmeans.cc). Test names carry the module as a
# prefix ("common.KMeans.RecoversSeparatedClusters"), so `ctest -R common` selects the core library.
find_package(GTest REQUIRED)
include(GoogleTest)

set(VPR_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "Shared data and models (datasets/, models/); tests that need them skip when absent")

# vpr_add_gtest(NAME src... [LIBS lib...]): NAME's first '_'-separated word is the module
# (common_kmeans_test -> "common."), which prefixes every test name.
function(vpr_add_gtest NAME)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  string(REGEX MATCH "^[^_]+" module "${NAME}")
  add_executable(${NAME} ${ARG_UNPARSED_ARGUMENTS})
  target_include_directories(${NAME} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${NAME} PRIVATE GTest::gtest_main vpr_common vpr_warnings ${ARG_LIBS})
  # PRE_TEST: listing the tests happens under ctest, not as a build step, so a build never runs code.
  # gtest_discover_tests flattens PROPERTIES into one list, so a two-entry ENVIRONMENT loses its second
  # entry (CMake issue 17812): the second variable goes through ENVIRONMENT_MODIFICATION (CMake >= 3.22;
  # older CTest ignores it, and the library's built-in default is the same folder).
  gtest_discover_tests(${NAME}
    TEST_PREFIX "${module}."
    PROPERTIES
      ENVIRONMENT "VPR_SHARED_DIR=${VPR_SHARED_DIR}"
      ENVIRONMENT_MODIFICATION "VPR_MODEL_SPECS=set:${PROJECT_SOURCE_DIR}/deploy/models"
    DISCOVERY_MODE PRE_TEST
    DISCOVERY_TIMEOUT 30)
endfunction()

add_subdirectory(common)
add_subdirectory(idl)
add_subdirectory(cli)
add_subdirectory(extractor)
add_subdirectory(matcher)
add_subdirectory(deploy)
add_subdirectory(security)
add_subdirectory(integration)
add_subdirectory(install)

# libFuzzer targets (tests/fuzz, docs/fuzzing.md): a small project of its own, built with clang and
# the sanitizers while this build stays GCC; every target runs on its seed corpus plus 2 seconds of
# fuzzing as a test (fuzz.smoke.<target>). Long runs: scripts/fuzz.sh SECONDS.
find_program(VPR_CLANGXX NAMES clang++-14 clang++)
option(VPR_BUILD_FUZZ "Build the libFuzzer targets with clang (when found) and smoke-test them" ON)
if(VPR_BUILD_FUZZ AND VPR_CLANGXX)
  include(ExternalProject)
  include(${PROJECT_SOURCE_DIR}/tests/fuzz/targets.cmake)
  set(fuzz_dir ${CMAKE_BINARY_DIR}/fuzz)
  ExternalProject_Add(vpr_fuzz
    SOURCE_DIR ${PROJECT_SOURCE_DIR}/tests/fuzz
    BINARY_DIR ${fuzz_dir}
    CMAKE_GENERATOR ${CMAKE_GENERATOR}
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=${VPR_CLANGXX} -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
               -DVPR_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DVPR_IDL_GEN_DIR=${CMAKE_BINARY_DIR}/idl/gen
    BUILD_ALWAYS ON  # its own build decides what changed
    INSTALL_COMMAND ""
    DEPENDS vpr_idl_types
    USES_TERMINAL_BUILD ON)
  foreach(t ${VPR_FUZZ_TARGETS})
    add_test(NAME fuzz.smoke.${t} COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --smoke 2 ${t})
    set_tests_properties(fuzz.smoke.${t} PROPERTIES ENVIRONMENT "BUILD_DIR=${CMAKE_BINARY_DIR}" TIMEOUT 120)
  endforeach()
elseif(VPR_BUILD_FUZZ)
  message(STATUS "fuzz targets: no clang++ found (apt-get install clang-14 libclang-rt-14-dev): not built")
endif()
