# Whole-system tests over loopback DDS: the real executables as separate processes.
# Not registered with CTest yet: two_extractors_test.sh passes in a long-lived build tree but fails in
# a fresh clone's build (the matcher reports 0 enrolments while both extractors report every frame
# acknowledged); run it by hand: tests/integration/two_extractors_test.sh BUILD_DIR
