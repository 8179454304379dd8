# Tests of vpr-matcher and its client (matcher/). Unit tests need no DDS; the integration tests start
# the real vpr-matcher (and vpr) executables as child processes, each on a DDS domain of its own.

# Unit tests: no participant is created.
vpr_add_gtest(matcher_latency_stats_test latency_stats_test.cc LIBS vpr_matcher_core)
vpr_add_gtest(matcher_request_validation_test request_validation_test.cc LIBS vpr_matcher_core)
vpr_add_gtest(matcher_request_handler_test request_handler_test.cc LIBS vpr_matcher_core vpr_matcher_client)
vpr_add_gtest(matcher_enrolment_handler_test enrolment_handler_test.cc LIBS vpr_matcher_core vpr_matcher_client)
vpr_add_gtest(matcher_answer_mailbox_test answer_mailbox_test.cc LIBS vpr_matcher_client)
vpr_add_gtest(matcher_request_wire_test request_wire_test.cc LIBS vpr_matcher_client)
vpr_add_gtest(matcher_shard_identity_test shard_identity_test.cc LIBS vpr_matcher_core)
vpr_add_gtest(matcher_shard_merge_test shard_merge_test.cc LIBS vpr_matcher_client)
vpr_add_gtest(matcher_flags_test matcher_flags_test.cc LIBS vpr_matcher_core)
foreach(t latency_stats request_validation request_handler enrolment_handler answer_mailbox request_wire shard_identity
          shard_merge flags)
  target_include_directories(matcher_${t}_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
endforeach()

# Before the DDS tests of one ctest run: remove the shared-memory files that crashed Fast DDS
# processes left in /dev/shm (files of live processes are locked and kept).
find_program(FASTDDS_TOOL fastdds)
if(FASTDDS_TOOL)
  add_test(NAME matcher.shm_clean COMMAND ${FASTDDS_TOOL} shm clean)
  set_tests_properties(matcher.shm_clean PROPERTIES FIXTURES_SETUP matcher_dds)
endif()

# Integration tests over loopback DDS: as vpr_add_gtest, plus the paths of the executables they start
# and the shared-memory clean-up fixture.
foreach(name service rejection persistence crash cli sharding wire decision journal metrics notify namespace)
  set(target matcher_${name}_test)
  add_executable(${target} matcher_${name}_test.cc)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/common)
  target_link_libraries(${target} PRIVATE GTest::gtest_main vpr_common vpr_matcher_client vpr_warnings)
  target_compile_definitions(${target} PRIVATE VPR_MATCHER_EXE="$<TARGET_FILE:vpr-matcher>"
                                               VPR_CLI_EXE="$<TARGET_FILE:vpr>")
  if(FASTDDS_TOOL)
    target_compile_definitions(${target} PRIVATE VPR_FASTDDS_TOOL="${FASTDDS_TOOL}")
  endif()
  add_dependencies(${target} vpr-matcher vpr)
  gtest_discover_tests(${target}
    TEST_PREFIX "matcher."
    PROPERTIES ENVIRONMENT "VPR_DDS_PROFILES=${PROJECT_SOURCE_DIR}/deploy/dds/loopback.xml"
               FIXTURES_REQUIRED matcher_dds
               TIMEOUT 120
    DISCOVERY_MODE PRE_TEST
    DISCOVERY_TIMEOUT 30)
endforeach()

# `vpr query --montage` against the real matcher: it encodes images, so it needs the shared model
# and the model specs as well (one variable per property: see vpr_add_gtest).
add_executable(matcher_query_montage_test matcher_query_montage_test.cc)
target_include_directories(matcher_query_montage_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/common)
target_link_libraries(matcher_query_montage_test PRIVATE GTest::gtest_main vpr_common vpr_matcher_client vpr_warnings)
target_compile_definitions(matcher_query_montage_test PRIVATE VPR_MATCHER_EXE="$<TARGET_FILE:vpr-matcher>"
                           VPR_CLI_EXE="$<TARGET_FILE:vpr>" VPR_MODEL_SPEC_DIR="${PROJECT_SOURCE_DIR}/deploy/models")
add_dependencies(matcher_query_montage_test vpr-matcher vpr)
gtest_discover_tests(matcher_query_montage_test
  TEST_PREFIX "matcher."
  PROPERTIES ENVIRONMENT "VPR_DDS_PROFILES=${PROJECT_SOURCE_DIR}/deploy/dds/loopback.xml"
             ENVIRONMENT_MODIFICATION "VPR_SHARED_DIR=set:${VPR_SHARED_DIR}"
             FIXTURES_REQUIRED matcher_dds
             TIMEOUT 180
  DISCOVERY_MODE PRE_TEST
  DISCOVERY_TIMEOUT 30)
