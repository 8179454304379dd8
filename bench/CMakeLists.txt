# Benchmarks (timing lives here, never in unit tests). Run them all with scripts/bench.sh.
add_library(vpr_bench_support STATIC bench_setup.cc bench_stats.cc regions_prototype.cc score_prototype.cc)
target_include_directories(vpr_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vpr_bench_support PUBLIC vpr_common PRIVATE vpr_warnings)

# Per-stage cost of the core pipeline on a Gardens Point traverse (needs the shared data; skips without).
add_executable(vpr_bench_pipeline pipeline_bench.cc pipeline_stages.cc)
target_link_libraries(vpr_bench_pipeline PRIVATE vpr_bench_support vpr_common vpr_warnings)

# images/s of vpr-extractor's pipeline (folder -> workers -> DDS) against vpr::EncodeImages (needs the shared data).
add_executable(vpr_bench_extractor extractor_bench.cc)
target_link_libraries(vpr_bench_extractor PRIVATE vpr_bench_support vpr_extractor vpr_warnings)
