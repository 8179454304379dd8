# DDS-Security (docs/security.md): the credential documents and checks, each role's grants on the
# wire-v2 topic names, and secured participants over loopback DDS. Credentials are made at test time
# by deploy/security/make_credentials.sh (tests skip when openssl is missing).
set(VPR_SECURITY_TEST_DIR ${CMAKE_CURRENT_BINARY_DIR})
foreach(name security_documents_test security_credentials_test security_grants_test security_exchange_test)
  vpr_add_gtest(${name} ${name}.cc LIBS vpr_idl)
  target_compile_definitions(${name} PRIVATE
    VPR_MAKE_CREDENTIALS="${PROJECT_SOURCE_DIR}/deploy/security/make_credentials.sh"
    VPR_SECURITY_TEST_DIR="${VPR_SECURITY_TEST_DIR}"
    VPR_DEPLOY_DDS_DIR="${PROJECT_SOURCE_DIR}/deploy/dds")
  # tests/extractor/testing/child_process.h runs the script; tests/common/testing/dds_domain.h.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/extractor ${PROJECT_SOURCE_DIR}/tests/common)
endforeach()
