# Whole-system tests over loopback DDS: the real executables as separate processes.
add_test(NAME integration.TwoExtractorsEnrolAtOnce
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/two_extractors_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(integration.TwoExtractorsEnrolAtOnce PROPERTIES
  ENVIRONMENT "VPR_SHARED_DIR=${VPR_SHARED_DIR}"
  SKIP_RETURN_CODE 77
  TIMEOUT 240
  # After matcher.shm_clean: cleaning Fast DDS shared memory while this test's processes run breaks them.
  FIXTURES_REQUIRED matcher_dds)
# The matcher paused, killed, stopped and restarted during enrolment from two extractors; another
# vocabulary rejected (issue 8): exit codes, --not-stored lists and the stored set agree.
add_test(NAME integration.MatcherFaultsDuringEnrolment
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/matcher_faults_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(integration.MatcherFaultsDuringEnrolment PROPERTIES
  ENVIRONMENT "VPR_SHARED_DIR=${VPR_SHARED_DIR}"
  SKIP_RETURN_CODE 77
  TIMEOUT 400
  FIXTURES_REQUIRED matcher_dds)
# vpr-extractor's roles and status: a live camera without --role refused, --role map from two robots
# into one matcher (the second finds the first's places), the extractor's status in `vpr status`.
add_test(NAME integration.ExtractorRolesAndStatus
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/extractor_roles_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(integration.ExtractorRolesAndStatus PROPERTIES
  ENVIRONMENT "VPR_SHARED_DIR=${VPR_SHARED_DIR}"
  SKIP_RETURN_CODE 77
  TIMEOUT 300
  FIXTURES_REQUIRED matcher_dds)
# Two machines simulated: the matcher and a robot in two network namespaces joined by a veth pair,
# private /dev/shm each, over the shipped LAN profile (unicast) and a discovery server (issue 11,
# section 5). Skipped (77) where namespaces cannot be created (not root, no ip netns).
add_test(NAME integration.TwoMachinesOverAVethPair
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/two_machines_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(integration.TwoMachinesOverAVethPair PROPERTIES
  ENVIRONMENT "VPR_SHARED_DIR=${VPR_SHARED_DIR}"
  SKIP_RETURN_CODE 77
  TIMEOUT 300)
