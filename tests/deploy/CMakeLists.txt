# Tests of the deployment files in deploy/: every Fast DDS profile loads and runs only the transports
# it lists; the discovery-server profiles work with Debian's fast-discovery-server.
find_program(VPR_FAST_DISCOVERY_SERVER fast-discovery-server)
if(NOT VPR_FAST_DISCOVERY_SERVER)
  message(STATUS "fast-discovery-server not found (Debian: fastdds-tools): the discovery-server test will skip")
  set(VPR_FAST_DISCOVERY_SERVER "")
endif()

foreach(name deploy_profiles_test deploy_discovery_server_test)
  vpr_add_gtest(${name} ${name}.cc LIBS vpr_idl)
  target_compile_definitions(${name} PRIVATE VPR_DEPLOY_DDS_DIR="${PROJECT_SOURCE_DIR}/deploy/dds"
                                             VPR_FAST_DISCOVERY_SERVER="${VPR_FAST_DISCOVERY_SERVER}")
  # tests/extractor/testing/child_process.h (the server runs as a child process).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/extractor)
endforeach()
