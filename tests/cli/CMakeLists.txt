# Tests of the command lines of the executables (cli/ and the services' mains): the real `vpr`,
# vpr-matcher and vpr-extractor run with good and bad flags; none of these cases reaches DDS.
vpr_add_gtest(cli_usage_test cli_usage_test.cc)
target_include_directories(cli_usage_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_compile_definitions(cli_usage_test PRIVATE VPR_CLI_EXE="$<TARGET_FILE:vpr>"
                                                  VPR_MATCHER_EXE="$<TARGET_FILE:vpr-matcher>"
                                                  VPR_EXTRACTOR_EXE="$<TARGET_FILE:vpr-extractor>")
add_dependencies(cli_usage_test vpr vpr-matcher vpr-extractor)
