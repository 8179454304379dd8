# vpr-extractor: images in (folders, video, cameras, ROS 2 image topics), descriptors out on DDS
# (docs/dds.md, "Extractor"). The service is a library so tests and the benchmark link its parts.
add_library(vpr_extractor STATIC
  answer_table.cc
  dds_image_source.cc
  extraction_pipeline.cc
  extractor_status_wire.cc
  extractor_flags.cc
  extractor_metrics.cc
  extractor_options.cc
  extractor_service.cc
  frame.cc
  frame_message.cc
  frame_order.cc
  image_folder_source.cc
  image_from_wire.cc
  rate_gate.cc
  source_stats.cc
  status_publisher.cc
  video_source.cc
)
# Included as "extractor/<file>.h".
target_include_directories(vpr_extractor PUBLIC ${PROJECT_SOURCE_DIR})
# vpr_matcher_client: every enrolment and query goes through it, and its answer comes back;
# vpr_metrics: --metrics-port (common/metrics/).
target_link_libraries(vpr_extractor PUBLIC vpr_idl vpr_common vpr_matcher_client vpr_metrics PRIVATE vpr_warnings)

add_executable(vpr-extractor main.cc)
target_link_libraries(vpr-extractor PRIVATE vpr_extractor vpr_warnings)
