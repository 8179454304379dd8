add_executable(vpr vpr_main.cc cli_support.cc cmd_models.cc cmd_vocab.cc cmd_encode.cc cmd_eval.cc eval_decisions.cc eval_montage.cc)
target_link_libraries(vpr PRIVATE vpr_common vpr_warnings)
