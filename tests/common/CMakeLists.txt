# Tests of the core library vpr_common (common/), one file per source file.
vpr_add_gtest(common_byte_io_test io/byte_io_test.cc LIBS ZLIB::ZLIB)
vpr_add_gtest(common_vocabulary_file_test io/vocabulary_file_test.cc LIBS ZLIB::ZLIB)
vpr_add_gtest(common_descriptor_file_test io/descriptor_file_test.cc LIBS ZLIB::ZLIB)
vpr_add_gtest(common_image_folder_test io/image_folder_test.cc)

vpr_add_gtest(common_region_detector_test regions/region_detector_test.cc)

vpr_add_gtest(common_nearest_word_test vlad/nearest_word_test.cc)
vpr_add_gtest(common_kmeans_test vlad/kmeans_test.cc)
vpr_add_gtest(common_vocabulary_test vlad/vocabulary_test.cc)
vpr_add_gtest(common_vlad_encoder_test vlad/vlad_encoder_test.cc)
vpr_add_gtest(common_vlad_descriptor_test vlad/vlad_descriptor_test.cc)

vpr_add_gtest(common_pr_curve_test eval/pr_curve_test.cc)
vpr_add_gtest(common_ground_truth_test eval/ground_truth_test.cc)
vpr_add_gtest(common_evaluation_test eval/evaluation_test.cc)
vpr_add_gtest(common_report_test eval/report_test.cc)

vpr_add_gtest(common_model_spec_test cnn/model_spec_test.cc)
vpr_add_gtest(common_feature_network_test cnn/feature_network_test.cc)

vpr_add_gtest(common_place_encoder_test pipeline/place_encoder_test.cc)
vpr_add_gtest(common_traverse_encoder_test pipeline/traverse_encoder_test.cc)


vpr_add_gtest(common_closest_name_test util/closest_name_test.cc)
vpr_add_gtest(common_log_test util/log_test.cc)
vpr_add_gtest(common_command_line_test util/command_line_test.cc)
if(VPR_NATIVE_ARCH)
  target_compile_definitions(common_command_line_test PRIVATE VPR_TEST_NATIVE_ARCH=1)
else()
  target_compile_definitions(common_command_line_test PRIVATE VPR_TEST_NATIVE_ARCH=0)
endif()

vpr_add_gtest(common_top_k_test db/top_k_test.cc)
vpr_add_gtest(common_inverted_word_store_test db/inverted_word_store_test.cc)
vpr_add_gtest(common_inverted_word_store_removal_test db/inverted_word_store_removal_test.cc)
vpr_add_gtest(common_recent_exclusion_test db/recent_exclusion_test.cc)
vpr_add_gtest(common_word_block_test db/word_block_test.cc)
vpr_add_gtest(common_inverted_word_store_threads_test db/inverted_word_store_threads_test.cc)
vpr_add_gtest(common_database_file_test db/database_file_test.cc LIBS ZLIB::ZLIB)
vpr_add_gtest(common_writer_priority_mutex_test db/writer_priority_mutex_test.cc)
vpr_add_gtest(common_journal_test db/journal_test.cc LIBS ZLIB::ZLIB)
vpr_add_gtest(common_journal_reader_test db/journal_reader_test.cc LIBS ZLIB::ZLIB)
vpr_add_gtest(common_durable_database_test db/durable_database_test.cc LIBS ZLIB::ZLIB)
vpr_add_gtest(common_durable_database_checkpoint_test db/durable_database_checkpoint_test.cc LIBS ZLIB::ZLIB)
# Enrols until killed, printing each durable id (and, with --count, the durable rate): the kill -9 test's subject.
add_executable(vpr_journal_crash_helper db/journal_crash_helper.cc)
target_include_directories(vpr_journal_crash_helper PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vpr_journal_crash_helper PRIVATE vpr_common vpr_warnings)
set_target_properties(vpr_journal_crash_helper PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/db)
vpr_add_gtest(common_journal_crash_test db/journal_crash_test.cc LIBS ZLIB::ZLIB)
add_dependencies(common_journal_crash_test vpr_journal_crash_helper)
target_compile_definitions(common_journal_crash_test PRIVATE
  VPR_JOURNAL_CRASH_HELPER="$<TARGET_FILE:vpr_journal_crash_helper>")
vpr_add_gtest(common_half_precision_test db/half_precision_test.cc)
vpr_add_gtest(common_bounded_queue_test util/bounded_queue_test.cc)
