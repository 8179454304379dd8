# libFuzzer targets for every reader of untrusted bytes (docs/fuzzing.md). A project of its own, built
# with clang (-fsanitize=fuzzer,address,undefined) while the main build stays GCC: the main build runs
# it as the ExternalProject vpr_fuzz (tests/CMakeLists.txt), which passes the source tree and the
# fastddsgen output folder. The library code the targets need is compiled again here, instrumented.
cmake_minimum_required(VERSION 3.18)
project(vpr_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT VPR_SOURCE_DIR OR NOT VPR_IDL_GEN_DIR)
  message(FATAL_ERROR "vpr_fuzz needs -DVPR_SOURCE_DIR=<repository> and -DVPR_IDL_GEN_DIR=<main build>/idl/gen")
endif()

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
find_package(JPEG REQUIRED)
find_package(TIFF REQUIRED)
find_package(Threads REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)

set(sanitize -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_compile_options(-g -O1 ${sanitize})
add_link_options(${sanitize})

set(src ${VPR_SOURCE_DIR})
set(readers
  ${src}/common/cnn/model_spec.cc
  ${src}/common/db/database_file.cc
  ${src}/common/db/file_vocabulary.cc
  ${src}/common/db/half_float.cc
  ${src}/common/db/inverted_word_store.cc
  ${src}/common/db/inverted_word_store_search.cc
  ${src}/common/db/journal.cc
  ${src}/common/db/journal_format.cc
  ${src}/common/db/journal_reader.cc
  ${src}/common/db/journal_replay.cc
  ${src}/common/db/journal_salvage.cc
  ${src}/common/db/reference_database.cc
  ${src}/common/db/reference_record.cc
  ${src}/common/db/source_table.cc
  ${src}/common/db/top_k.cc
  ${src}/common/db/word_block.cc
  ${src}/common/io/answers_csv.cc
  ${src}/common/io/atomic_file.cc
  ${src}/common/io/byte_io.cc
  ${src}/common/io/descriptor_file.cc
  ${src}/common/io/image_decode.cc
  ${src}/common/io/image_header.cc
  ${src}/common/io/input_file.cc
  ${src}/common/io/vocabulary_file.cc
  ${src}/common/rerank/region_signature.cc
  ${src}/common/util/data_dir.cc
  ${src}/common/vlad/distinct_rows.cc
  ${src}/common/vlad/nearest_word.cc
  ${src}/common/vlad/vlad_descriptor.cc
  ${src}/common/vlad/vocabulary.cc
  ${src}/common/util/data_dir.cc
  ${src}/extractor/image_from_wire.cc
  ${src}/idl/dds/cdr_check.cc
  ${src}/idl/dds/command_wire.cc
  ${src}/idl/dds/decode_guard.cc
  ${src}/idl/dds/descriptor_wire.cc
  ${src}/idl/dds/wire_layout.cc
  ${src}/matcher/request_validation.cc
)
set(wire_types builtin_interfaces/msg/Time std_msgs/msg/Header sensor_msgs/msg/Image sensor_msgs/msg/CompressedImage
               vpr_msgs/msg/RegionSignature vpr_msgs/msg/Descriptor vpr_msgs/msg/Command vpr_msgs/msg/Match
               vpr_msgs/msg/Answer vpr_msgs/msg/MatcherStatus vpr_msgs/msg/InputStatus vpr_msgs/msg/ExtractorStatus)
set(wire_sources)
set(wire_includes ${VPR_IDL_GEN_DIR})
foreach(t ${wire_types})
  get_filename_component(dir ${t} DIRECTORY)
  list(APPEND wire_sources ${VPR_IDL_GEN_DIR}/${t}.cxx ${VPR_IDL_GEN_DIR}/${t}PubSubTypes.cxx)
  list(APPEND wire_includes ${VPR_IDL_GEN_DIR}/${dir})
endforeach()

# Instrumented for coverage but without libFuzzer's main: the targets link that.
add_library(vpr_fuzz_readers STATIC ${readers} ${wire_sources})
target_compile_options(vpr_fuzz_readers PRIVATE -fsanitize=fuzzer-no-link)
target_include_directories(vpr_fuzz_readers PUBLIC ${src}/common ${src} ${src}/matcher ${src}/idl)
target_include_directories(vpr_fuzz_readers SYSTEM PUBLIC ${wire_includes} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(vpr_fuzz_readers PUBLIC ${OpenCV_LIBS} Eigen3::Eigen ZLIB::ZLIB JPEG::JPEG TIFF::TIFF
                                              fastrtps fastcdr Threads::Threads)

include(${CMAKE_CURRENT_SOURCE_DIR}/targets.cmake)
foreach(t ${VPR_FUZZ_TARGETS})
  add_executable(fuzz_${t} fuzz_${t}.cc)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${t} PRIVATE vpr_fuzz_readers)
endforeach()

# The seed corpus, written from the same constructions the tests use (nothing binary is committed):
# seeds/<target>/... after every build.
add_executable(fuzz_seeds fuzz_seeds.cc)
target_include_directories(fuzz_seeds PRIVATE ${src}/tests/common)
target_link_libraries(fuzz_seeds PRIVATE vpr_fuzz_readers)
target_compile_definitions(fuzz_seeds PRIVATE VPR_SOURCE_DIR="${src}")
add_custom_target(seeds ALL COMMAND fuzz_seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds DEPENDS fuzz_seeds
                  COMMENT "fuzz seed corpus")
string(REPLACE ";" " " targets_text "${VPR_FUZZ_TARGETS}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/targets.txt "${targets_text}\n")
