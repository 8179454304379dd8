# The installed product (cmake/VprInstall.cmake, VprPackage.cmake; docs/deployment.md): each test
# installs the build folder into a temporary prefix of its own and uses only what was installed.
set(vpr_install_tests
  "install.Layout|install_layout_test.sh|60"
  "install.MainJobFromPrefix|installed_job_test.sh|120"
  "install.ExternalClient|external_client_test.sh|240")
foreach(entry ${vpr_install_tests})
  string(REPLACE "|" ";" entry "${entry}")
  list(GET entry 0 name)
  list(GET entry 1 script)
  list(GET entry 2 timeout)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "VPR_SHARED_DIR=${VPR_SHARED_DIR}"
    SKIP_RETURN_CODE 77
    TIMEOUT ${timeout}
    # After matcher.shm_clean (cleaning Fast DDS shared memory under running processes breaks them);
    # one at a time: each copies the installed tree and the external build is the heaviest test.
    FIXTURES_REQUIRED matcher_dds
    RESOURCE_LOCK vpr_install_prefix)
endforeach()
add_test(NAME install.DebPackage COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${PROJECT_BINARY_DIR} ${VPR_NATIVE_ARCH})
set_tests_properties(install.DebPackage PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77 RESOURCE_LOCK vpr_install_prefix)
