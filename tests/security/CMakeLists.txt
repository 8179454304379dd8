# DDS-Security (docs/security.md): the credential documents and checks, each role's grants on the
# wire-v2 topic names, secured participants over loopback DDS, the executables' --security flag, and
# the real vpr-matcher secured, serving each role's clients.
# Credentials are made at test time by deploy/security/make_credentials.sh, once per build and script
# version (tests/security/security_testing.h); the tests skip when openssl is missing.
find_program(VPR_SECURITY_FASTDDS_TOOL fastdds)
if(VPR_SECURITY_FASTDDS_TOOL)
  # Shared-memory files of crashed Fast DDS processes, removed before the tests (live ones are locked).
  add_test(NAME security.shm_clean COMMAND ${VPR_SECURITY_FASTDDS_TOOL} shm clean)
  set_tests_properties(security.shm_clean PROPERTIES FIXTURES_SETUP security_dds)
endif()

foreach(name documents credentials grants exchange flags services wire)
  set(target security_${name}_test)
  add_executable(${target} security_${name}_test.cc)
  # tests/common/testing/ (child_process.h runs the script and the executables, dds_domain.h).
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/common)
  target_link_libraries(${target} PRIVATE GTest::gtest_main vpr_common vpr_idl vpr_warnings)
  target_compile_definitions(${target} PRIVATE
    VPR_MAKE_CREDENTIALS="${PROJECT_SOURCE_DIR}/deploy/security/make_credentials.sh"
    VPR_SECURITY_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}"
    VPR_DEPLOY_DDS_DIR="${PROJECT_SOURCE_DIR}/deploy/dds"
    VPR_MATCHER_EXE="$<TARGET_FILE:vpr-matcher>"
    VPR_EXTRACTOR_EXE="$<TARGET_FILE:vpr-extractor>"
    VPR_CLI_EXE="$<TARGET_FILE:vpr>")
  if(NOT name STREQUAL "wire")  # the wire test runs in a network namespace (below)
    gtest_discover_tests(${target}
      TEST_PREFIX "security."
      PROPERTIES ENVIRONMENT "VPR_MODEL_SPECS=${PROJECT_SOURCE_DIR}/deploy/models"
                 FIXTURES_REQUIRED security_dds
                 TIMEOUT 180
      DISCOVERY_MODE PRE_TEST
      DISCOVERY_TIMEOUT 30)
  endif()
endforeach()
add_dependencies(security_flags_test vpr-matcher vpr-extractor vpr)
target_link_libraries(security_services_test PRIVATE vpr_matcher_client)
add_dependencies(security_services_test vpr-matcher vpr)
# What an outsider captures on the wire under the shipped governance: in a network namespace of its own,
# where capturing packets needs no privilege (skipped where unprivileged namespaces are off).
target_link_libraries(security_wire_test PRIVATE vpr_matcher_client)
add_dependencies(security_wire_test vpr-matcher)
add_test(NAME security.WireCapture
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/in_network_namespace.sh $<TARGET_FILE:security_wire_test>)
set_tests_properties(security.WireCapture PROPERTIES
  ENVIRONMENT "VPR_MODEL_SPECS=${PROJECT_SOURCE_DIR}/deploy/models"
  SKIP_RETURN_CODE 77
  SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
  TIMEOUT 180
  FIXTURES_REQUIRED security_dds)

# The script as a command: refused arguments, re-runs, revocation, the documents it writes.
add_test(NAME security.make_credentials
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/make_credentials_test.sh
                 ${PROJECT_SOURCE_DIR}/deploy/security/make_credentials.sh)
set_tests_properties(security.make_credentials PROPERTIES TIMEOUT 300)

# The pipeline secured end to end: the real executables on a few images, outsiders refused (needs the
# shared model and Gardens Point; skipped without them or without openssl).
add_test(NAME security.SecuredPipeline
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/secured_pipeline_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR}/deploy/security/make_credentials.sh)
set_tests_properties(security.SecuredPipeline PROPERTIES
  ENVIRONMENT "VPR_SHARED_DIR=${VPR_SHARED_DIR}"
  SKIP_RETURN_CODE 77
  TIMEOUT 300
  FIXTURES_REQUIRED security_dds)
