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
  # tests/common/testing/child_process.h (the server runs as a child process).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
endforeach()

# The shipped config files load through the services' command lines; the units use them.
vpr_add_gtest(deploy_config_test deploy_config_test.cc LIBS vpr_matcher_core vpr_extractor)
target_include_directories(deploy_config_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_compile_definitions(deploy_config_test PRIVATE VPR_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
