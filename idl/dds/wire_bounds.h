// The bounds of every string and sequence of the wire types, as in the IDL (idl/vpr_msgs/msg/*.idl,
// std_msgs / sensor_msgs copies) and the ROS 2 interface files (deploy/ros2/vpr_msgs/msg/*.msg):
// tests/idl/wire_definitions_test.cc checks that all three agree. Strings count bytes (without the
// terminating NUL), sequences elements. A sample over a bound is refused (dds/cdr_check.h) and never
// allocated beyond it; docs/dds.md "Bounds" states the memory they imply.
#pragma once

#include <cstdint>

namespace vpr::dds {

constexpr uint32_t kMaxClientIdBytes = 128;
constexpr uint32_t kMaxSourceBytes = 256;
constexpr uint32_t kMaxFrameIdBytes = 256;          // std_msgs/Header frame_id
constexpr uint32_t kMaxVocabularyIdBytes = 16;
constexpr uint32_t kMaxMetadataBytes = 65536;
constexpr uint32_t kMaxWords = 4096;                 // word ids of one descriptor
constexpr uint32_t kMaxValues = 1048576;             // floats of one descriptor (4 MiB)
constexpr uint32_t kMaxRegionBoxBytes = 4 * 1024;    // 1024 regions x 4
constexpr uint32_t kMaxRegionCodesBytes = 1024 * 256;  // 1024 regions x 256-byte codes
constexpr uint32_t kMaxIdempotencyKeyBytes = 256;
constexpr uint32_t kMaxSourceListEntries = 64;       // include_sources, exclude_sources
constexpr uint32_t kMaxCommandBytes = 32;
constexpr uint32_t kMaxArgumentBytes = 256;
constexpr uint32_t kMaxErrorBytes = 1024;
constexpr uint32_t kMaxMatches = 1000;
constexpr uint32_t kMaxDecidedOnBytes = 16;
constexpr uint32_t kMaxMatcherIdBytes = 128;
constexpr uint32_t kMaxParticipantBytes = 64;
constexpr uint32_t kMaxInputs = 64;                  // ExtractorStatus inputs
constexpr uint32_t kMaxRoleBytes = 16;
constexpr uint32_t kMaxLastErrorBytes = 1024;
constexpr uint32_t kMaxImageBytes = 64u << 20;       // sensor_msgs Image / CompressedImage data
constexpr uint32_t kMaxImageEncodingBytes = 64;
constexpr uint32_t kMaxImageFormatBytes = 128;

}  // namespace vpr::dds
