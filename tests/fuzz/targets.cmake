# The libFuzzer targets (tests/fuzz/fuzz_<name>.cc), listed once for the fuzz project and the main
# build's smoke tests.
set(VPR_FUZZ_TARGETS vocabulary descriptor_file snapshot journal journal_record model_spec answers_csv image
                     wire_descriptor wire_command wire_image wire_compressed_image)
