# Tests of vpr-extractor (extractor/): unit tests of its parts, and integration tests that start the
# real executable as a separate process and talk to it over loopback DDS.
vpr_add_gtest(extractor_image_from_wire_test image_from_wire_test.cc LIBS vpr_extractor)
vpr_add_gtest(extractor_image_encodings_test image_encodings_test.cc LIBS vpr_extractor)
vpr_add_gtest(extractor_options_test extractor_options_test.cc LIBS vpr_extractor)
vpr_add_gtest(extractor_status_wire_test extractor_status_wire_test.cc LIBS vpr_extractor)
vpr_add_gtest(extractor_flags_test extractor_flags_test.cc LIBS vpr_extractor)
vpr_add_gtest(extractor_frame_order_test frame_order_test.cc LIBS vpr_extractor)

foreach(name extractor_folder_test extractor_dds_camera_test extractor_dds_topic_test)
  vpr_add_gtest(${name} ${name}.cc LIBS vpr_extractor)
  target_compile_definitions(${name} PRIVATE VPR_EXTRACTOR_EXE="$<TARGET_FILE:vpr-extractor>")
  add_dependencies(${name} vpr-extractor)
endforeach()

# Both services' metrics endpoints, scraped while the real extractor enrols a folder into the real
# matcher (tests/extractor/extractor_metrics_test.cc).
vpr_add_gtest(extractor_metrics_test extractor_metrics_test.cc LIBS vpr_extractor)
target_compile_definitions(extractor_metrics_test PRIVATE VPR_EXTRACTOR_EXE="$<TARGET_FILE:vpr-extractor>"
                                                          VPR_MATCHER_EXE="$<TARGET_FILE:vpr-matcher>")
add_dependencies(extractor_metrics_test vpr-extractor vpr-matcher)
target_include_directories(extractor_metrics_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)

# tests/common/testing/test_support.h (TempDir, EXPECT_VPR_ERROR).
foreach(name extractor_image_from_wire_test extractor_options_test extractor_flags_test
             extractor_folder_test extractor_dds_camera_test extractor_dds_topic_test)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
endforeach()

# A ROS 2 camera under Cyclone DDS feeding vpr-extractor (built only when Cyclone DDS is installed).
add_subdirectory(cyclone)
