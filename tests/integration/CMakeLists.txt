# Whole-system tests over loopback DDS: the real executables as separate processes.
add_test(NAME integration.TwoExtractorsEnrolAtOnce
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/two_extractors_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(integration.TwoExtractorsEnrolAtOnce PROPERTIES
  ENVIRONMENT "VPR_SHARED_DIR=${VPR_SHARED_DIR}"
  SKIP_RETURN_CODE 77
  TIMEOUT 240
  # After matcher.shm_clean: cleaning Fast DDS shared memory while this test's processes run breaks them.
  FIXTURES_REQUIRED matcher_dds)
