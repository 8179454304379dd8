# Benchmarks (timing lives here, never in unit tests). Run them all with scripts/bench.sh.
add_library(vpr_bench_support STATIC bench_credentials.cc bench_domain.cc bench_setup.cc bench_stats.cc)
target_include_directories(vpr_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vpr_bench_support PUBLIC vpr_common PRIVATE vpr_warnings)
# The governance choices compare credentials made by the shipped script (bench_credentials.h).
target_compile_definitions(vpr_bench_support PRIVATE
  VPR_MAKE_CREDENTIALS="${PROJECT_SOURCE_DIR}/deploy/security/make_credentials.sh")

# Per-stage cost of the core pipeline on a Gardens Point traverse (needs the shared data; skips without).
add_executable(vpr_bench_pipeline pipeline_bench.cc pipeline_stages.cc)
target_link_libraries(vpr_bench_pipeline PRIVATE vpr_bench_support vpr_common vpr_warnings)

# The decision layer's cost: region signatures, spatial verification, re-ranked decision, sequence push.
add_executable(vpr_bench_decision decision_bench.cc)
target_link_libraries(vpr_bench_decision PRIVATE vpr_bench_support vpr_common vpr_warnings)

# images/s of vpr-extractor's pipeline (folder -> workers -> DDS) against vpr::EncodeImages (needs the shared data).
add_executable(vpr_bench_extractor extractor_bench.cc)
target_link_libraries(vpr_bench_extractor PRIVATE vpr_bench_support vpr_extractor vpr_warnings)

# vpr-matcher as a service (started as a child process) from a MatcherClient over loopback DDS: query
# round trip, queries/s, enrolment throughput (synthetic descriptors, or --descriptors FILE); --secured:
# the same secured by governance choices vs unsecured, in one run (docs/security.md).
add_executable(vpr_bench_service service_bench.cc service_run.cc matcher_process.cc)
target_link_libraries(vpr_bench_service PRIVATE vpr_bench_support vpr_matcher_client vpr_common vpr_warnings)
target_compile_definitions(vpr_bench_service PRIVATE VPR_MATCHER_EXE="$<TARGET_FILE:vpr-matcher>")
add_dependencies(vpr_bench_service vpr-matcher)

# DDS-Security cost on loopback per governance protection (docs/security.md): round trip and throughput of
# ~40 KB descriptors between two vpr::dds::Participants, secured vs unsecured in one run.
add_executable(vpr_bench_security security_bench.cc)
target_link_libraries(vpr_bench_security PRIVATE vpr_bench_support vpr_idl vpr_common vpr_warnings)
target_compile_definitions(vpr_bench_security PRIVATE VPR_DEPLOY_DDS_DIR="${PROJECT_SOURCE_DIR}/deploy/dds")

# Exact scoring at fleet scale: the store (fp32 / fp16) vs GraphBLAS, dense Eigen and FAISS (docs/scoring.md).
# FAISS (Debian libfaiss-dev) and GraphBLAS (libgraphblas-dev) are benchmark-only dependencies.
find_package(OpenMP QUIET)  # faiss-config.cmake names OpenMP::OpenMP_CXX without finding it
if(OpenMP_CXX_FOUND)
  find_package(faiss CONFIG QUIET)
endif()
find_library(VPR_GRAPHBLAS_LIBRARY graphblas)
find_path(VPR_GRAPHBLAS_INCLUDE GraphBLAS.h PATH_SUFFIXES suitesparse)
if(VPR_GRAPHBLAS_LIBRARY AND VPR_GRAPHBLAS_INCLUDE)
  add_executable(vpr_bench_db db_bench.cc db_synthetic.cc db_engines.cc db_graphblas.cc db_gardens_point.cc db_journal.cc)
  target_include_directories(vpr_bench_db PRIVATE ${VPR_GRAPHBLAS_INCLUDE})
  target_link_libraries(vpr_bench_db PRIVATE vpr_bench_support vpr_common vpr_warnings Eigen3::Eigen ${VPR_GRAPHBLAS_LIBRARY})
  if(faiss_FOUND)
    target_compile_definitions(vpr_bench_db PRIVATE VPR_BENCH_HAVE_FAISS)
    target_link_libraries(vpr_bench_db PRIVATE faiss)
  else()
    message(STATUS "vpr_bench_db: FAISS not found (apt-get install libfaiss-dev): no FAISS column")
  endif()
else()
  message(STATUS "vpr_bench_db: GraphBLAS not found (apt-get install libgraphblas-dev): not built")
endif()
