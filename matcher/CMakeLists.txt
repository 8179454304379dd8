# vpr-matcher (the reference database served over DDS) and the client library every program that
# talks to it uses (vpr_matcher_client: the `vpr` DDS commands in cli/, the extractor).

# The request handling, with no DDS entities in it: unit-tested without a network.
add_library(vpr_matcher_core STATIC
  answer_wire.cc
  database_writer.cc
  decision_flags.cc
  enrolment_handler.cc
  latency_stats.cc
  matcher_flags.cc
  matcher_metrics.cc
  matcher_options.cc
  request_handler.cc
  request_validation.cc
  shard_identity.cc
  shard_record.cc
  status_wire.cc
)
target_include_directories(vpr_matcher_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Prometheus metrics (--metrics-port): common/metrics/ (vpr_metrics, prometheus-cpp).
target_link_libraries(vpr_matcher_core PUBLIC vpr_idl vpr_common vpr_metrics PRIVATE vpr_warnings)

add_executable(vpr-matcher main.cc matcher_service.cc)
target_link_libraries(vpr-matcher PRIVATE vpr_matcher_core vpr_warnings)

add_subdirectory(client)
