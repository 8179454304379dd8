# The Region-VLAD algorithm as a library, with no DDS in it (docs/architecture.md).
add_library(vpr_common
  cnn/feature_network.cc
  cnn/model_spec.cc
  db/database_file.cc
  db/database_lock.cc
  db/durable_database.cc
  db/file_vocabulary.cc
  db/inverted_word_store.cc
  db/inverted_word_store_search.cc
  db/journal.cc
  db/memory_store.cc
  db/journal_format.cc
  db/journal_reader.cc
  db/journal_replay.cc
  db/journal_salvage.cc
  db/reference_database.cc
  db/reference_record.cc
  db/source_table.cc
  db/top_k.cc
  db/word_block.cc
  db/half_float.cc
  decision/candidate.cc
  decision/decision_variable.cc
  decision/margin.cc
  decision/query_decider.cc
  decision/sequence_matcher.cc
  decision/sequence_streams.cc
  decision/single_image.cc
  eval/answer_decisions.cc
  eval/decision_metrics.cc
  eval/decision_montage.cc
  eval/decision_report.cc
  eval/evaluation.cc
  eval/ground_truth.cc
  eval/open_set.cc
  eval/pr_curve.cc
  eval/report.cc
  eval/traverse_decisions.cc
  io/answers_csv.cc
  io/atomic_file.cc
  io/byte_io.cc
  io/descriptor_file.cc
  io/image_decode.cc
  io/image_folder.cc
  io/image_header.cc
  io/input_file.cc
  io/vocabulary_file.cc
  pipeline/encoder_flags.cc
  pipeline/place_encoder.cc
  pipeline/traverse_encoder.cc
  regions/level_image.cc
  regions/region_detector.cc
  regions/region_labelling.cc
  regions/regional_features.cc
  rerank/region_code.cc
  rerank/region_signature.cc
  rerank/spatial_match.cc
  util/closest_name.cc
  util/command_line.cc
  util/config_file.cc
  util/flag_checks.cc
  util/log.cc
  util/progress.cc
  util/build_info.cc
  util/data_dir.cc
  util/service_notify.cc
  vlad/distinct_rows.cc
  vlad/kmeans.cc
  vlad/nearest_word.cc
  vlad/vlad_descriptor.cc
  vlad/vlad_encoder.cc
  vlad/vocabulary.cc
)
target_include_directories(vpr_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(vpr_common SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(vpr_common
  PUBLIC ${OpenCV_LIBS} Threads::Threads CLI11::CLI11
  PRIVATE Eigen3::Eigen ZLIB::ZLIB JPEG::JPEG TIFF::TIFF vpr_warnings)

# GCC 12 reports false 'maybe-uninitialized' inside its own AVX-512 intrinsics when Eigen's kernels
# are inlined here; the warning is in the compiler's headers, not in this code.
set_source_files_properties(vlad/nearest_word.cc PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
# std::sqrt may set errno only for a negative argument, which EncodeVlad never passes; without
# -fno-math-errno GCC keeps a scalar call per value for it instead of vectorising (vsqrtpd).
set_source_files_properties(vlad/vlad_encoder.cc PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
# The same false warning inside _mm512_cvtph_ps (db/half_float.h's Widen32, used by the fp16 kernel).
set_source_files_properties(db/word_block.cc PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
# The same inside Eigen's AVX-512 kernels of the region-code projection.
set_source_files_properties(rerank/region_code.cc PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")

# The services' Prometheus endpoint (--metrics-port; Debian prometheus-cpp-dev), apart from vpr_common
# so that the library, and every program linking vpr::core, does not depend on prometheus-cpp.
find_package(prometheus-cpp CONFIG REQUIRED)
add_library(vpr_metrics STATIC
  metrics/metrics_endpoint.cc
  metrics/metrics_flags.cc
  metrics/scraped_values.cc
)
target_link_libraries(vpr_metrics PUBLIC vpr_common prometheus-cpp::pull PRIVATE vpr_warnings)
