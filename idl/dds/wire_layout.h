// The CDR layout of every wire type, field by field, as the IDL declares it (idl/vpr_msgs/msg/*.idl,
// the std_msgs / sensor_msgs copies): what dds/cdr_check.h walks to enforce the bounds before the
// generated code decodes a sample. tests/idl/wire_definitions_test.cc parses the IDL files and checks
// these tables against them, field for field.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vpr::dds {

enum class WireKind : uint8_t { kBool, kUint8, kUint16, kUint32, kInt32, kUint64, kInt64, kFloat32, kString, kStruct };

struct WireStruct;

// A field's type, or a sequence's element type.
struct WireType {
  WireKind kind = WireKind::kUint8;
  uint32_t bound = 0;                 // kString: most bytes (0 = unbounded)
  const WireStruct* nested = nullptr;  // kStruct
};

struct WireField {
  std::string name;
  WireType type;                // the element type when `sequence`
  bool sequence = false;
  uint32_t sequence_bound = 0;  // most elements (0 = unbounded)
};

struct WireStruct {
  std::string name;  // IDL name with modules: "vpr_msgs::msg::Descriptor"
  std::vector<WireField> fields;
};

// The IDL spelling of a field's type: "uint32", "string<128>", "sequence<float,1048576>",
// "sequence<string<256>,64>", "std_msgs::msg::Header" (no spaces).
std::string IdlTypeName(const WireField& field);

const WireStruct& TimeLayout();
const WireStruct& HeaderLayout();
const WireStruct& ImageLayout();
const WireStruct& CompressedImageLayout();
const WireStruct& RegionSignatureLayout();
const WireStruct& DescriptorLayout();
const WireStruct& CommandLayout();
const WireStruct& MatchLayout();
const WireStruct& AnswerLayout();
const WireStruct& MatcherStatusLayout();
const WireStruct& InputStatusLayout();
const WireStruct& ExtractorStatusLayout();

// Every layout above, for tests.
std::vector<const WireStruct*> AllLayouts();

}  // namespace vpr::dds
