# The `vpr` command line, the whole target: offline commands (models, vocab, encode, eval and its
# decision layer) over the library, and the DDS commands (enrol, query, status, save, remove) over the
# matcher's client library.
add_executable(vpr
  vpr_main.cc
  cli_support.cc
  cmd_models.cc
  cmd_vocab.cc
  cmd_encode.cc
  cmd_eval.cc
  eval_decisions.cc
  eval_montage.cc
  query_montage.cc
  dds_support.cc
  cmd_enrol.cc
  cmd_query.cc
  cmd_status.cc
  cmd_save.cc
  cmd_remove.cc
)
# Included as "cli/<file>.h".
target_include_directories(vpr PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(vpr PRIVATE vpr_common vpr_idl vpr_matcher_client vpr_warnings)
install(TARGETS vpr RUNTIME DESTINATION bin)
