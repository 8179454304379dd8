# Tests of the wire types and their DDS support (idl/): the three descriptions of the wire agree,
# the CDR check and the decode guard on hand-serialised payloads, topic names, the type supports, the
# shared DDS flags (--domain and $ROS_DOMAIN_ID, --namespace).
foreach(name wire_definitions cdr_check decode_guard topics dds_flags)
  vpr_add_gtest(idl_${name}_test ${name}_test.cc LIBS vpr_idl)
  target_compile_definitions(idl_${name}_test PRIVATE VPR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(idl_${name}_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
endforeach()
