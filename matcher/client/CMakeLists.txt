# The client library of vpr-matcher (no matcher code in it: it speaks only the wire protocol).
add_library(vpr_matcher_client STATIC
  answer_mailbox.cc
  client_id.cc
  delivery_report.cc
  delivery_request.cc
  delivery_window.cc
  handshake.cc
  matcher_client.cc
  query_answer.cc
  request_wire.cc
  shard_merge.cc
)
target_include_directories(vpr_matcher_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vpr_matcher_client PUBLIC vpr_idl PRIVATE vpr_warnings)
