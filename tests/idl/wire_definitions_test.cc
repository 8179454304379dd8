// The three descriptions of the wire agree, field by field: the IDL the services are generated from
// (idl/), the ROS 2 interface files a ROS 2 node is built from (deploy/ros2/vpr_msgs/msg/*.msg), and
// the layout tables the bounds are enforced with (idl/dds/wire_layout.h); and the DDS type names are
// the ones ROS 2 gives the .msg types.
#include <gtest/gtest.h>

#include <filesystem>

#include "dds/decode_guard.h"
#include "dds/wire_layout.h"
#include "definition_parsers.h"

#ifndef VPR_SOURCE_DIR
#error "VPR_SOURCE_DIR must be defined by the build"
#endif

namespace vpr::idl_testing {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kMessages = {"RegionSignature", "Descriptor",  "Command",     "Match",
                                            "Answer",          "MatcherStatus", "InputStatus", "ExtractorStatus"};

Definitions Idl(const std::string& relative) {
  return IdlParser(ReadText(std::string(VPR_SOURCE_DIR) + "/idl/" + relative)).Parse();
}

Definitions Msg(const std::string& name) {
  return ParseMsg(ReadText(std::string(VPR_SOURCE_DIR) + "/deploy/ros2/vpr_msgs/msg/" + name + ".msg"), name,
                  "vpr_msgs");
}

TEST(WireDefinitions, EveryMsgFileDescribesItsIdlStructFieldByField) {
  for (const std::string& name : kMessages) {
    SCOPED_TRACE(name);
    const Definitions idl = Idl("vpr_msgs/msg/" + name + ".idl");
    const Definitions msg = Msg(name);
    ASSERT_EQ(idl.structs.count("vpr_msgs::msg::" + name), 1u) << "no struct " << name << " in its IDL file";
    const std::vector<Field>& a = idl.structs.at("vpr_msgs::msg::" + name);
    const std::vector<Field>& b = msg.structs.at(name);
    ASSERT_EQ(a.size(), b.size()) << "field count";
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].name, b[i].name) << "field " << i;
      EXPECT_EQ(a[i].type, b[i].type) << "field " << a[i].name << ": IDL " << a[i].type.Describe() << ", .msg "
                                      << b[i].type.Describe();
    }
    // Constants: those of the .msg are the IDL file's, name, type and value.
    for (const auto& [cname, c] : msg.constants) {
      ASSERT_EQ(idl.constants.count(cname), 1u) << "constant " << cname << " missing from the IDL";
      EXPECT_EQ(idl.constants.at(cname).type, c.type) << cname;
      EXPECT_EQ(idl.constants.at(cname).value, c.value) << cname;
    }
    EXPECT_EQ(idl.constants.size(), msg.constants.size());
  }
}

TEST(WireDefinitions, TheMsgPackageListsEveryMessageAndNothingElse) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(std::string(VPR_SOURCE_DIR) + "/deploy/ros2/vpr_msgs/msg"))
    files.push_back(e.path().stem().string());
  std::sort(files.begin(), files.end());
  std::vector<std::string> expected = kMessages;
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(files, expected);
  const std::string cmake = ReadText(std::string(VPR_SOURCE_DIR) + "/deploy/ros2/vpr_msgs/CMakeLists.txt");
  for (const std::string& name : kMessages)
    EXPECT_NE(cmake.find("\"msg/" + name + ".msg\""), std::string::npos) << name << " not in rosidl_generate_interfaces";
}

// Where each layout's IDL struct is defined.
std::string IdlFileOf(const std::string& scoped) {
  const size_t first = scoped.find("::"), last = scoped.rfind("::");
  return scoped.substr(0, first) + "/msg/" + scoped.substr(last + 2) + ".idl";
}

TEST(WireDefinitions, TheLayoutTablesAreTheIdl) {
  for (const dds::WireStruct* layout : dds::AllLayouts()) {
    SCOPED_TRACE(layout->name);
    const Definitions idl = Idl(IdlFileOf(layout->name));
    ASSERT_EQ(idl.structs.count(layout->name), 1u);
    const std::vector<Field>& fields = idl.structs.at(layout->name);
    ASSERT_EQ(fields.size(), layout->fields.size());
    for (size_t i = 0; i < fields.size(); ++i) {
      EXPECT_EQ(layout->fields[i].name, fields[i].name) << "field " << i;
      EXPECT_EQ(dds::IdlTypeName(layout->fields[i]), fields[i].idl_text) << "field " << fields[i].name;
    }
  }
}

// The largest CDR encoding of a layout, by the rules of cdr_writer.h (each scalar aligned to its
// size; strings 4 + bound + 1): computed from the tables, it must be what fastddsgen computed from
// the IDL for the same type (so the bounds the readers' pools are sized by are the tables').
size_t Aligned(size_t at, size_t size) { return (at + size - 1) / size * size; }
size_t MaxBytes(const dds::WireType& t, size_t at);
size_t MaxBytes(const dds::WireStruct& s, size_t at) {
  for (const dds::WireField& f : s.fields) {
    if (!f.sequence) {
      at = MaxBytes(f.type, at);
      continue;
    }
    at = Aligned(at, 4) + 4;
    for (uint32_t i = 0; i < f.sequence_bound && f.type.kind >= dds::WireKind::kString; ++i) at = MaxBytes(f.type, at);
    if (f.type.kind < dds::WireKind::kString) {
      const size_t size = MaxBytes(f.type, 0);
      at = Aligned(at, size) + size * f.sequence_bound;
    }
  }
  return at;
}
size_t MaxBytes(const dds::WireType& t, size_t at) {
  switch (t.kind) {
    case dds::WireKind::kBool:
    case dds::WireKind::kUint8:
      return at + 1;
    case dds::WireKind::kUint16:
      return Aligned(at, 2) + 2;
    case dds::WireKind::kUint32:
    case dds::WireKind::kInt32:
    case dds::WireKind::kFloat32:
      return Aligned(at, 4) + 4;
    case dds::WireKind::kUint64:
    case dds::WireKind::kInt64:
      return Aligned(at, 8) + 8;
    case dds::WireKind::kString:
      return Aligned(at, 4) + 4 + t.bound + 1;
    case dds::WireKind::kStruct:
      return MaxBytes(*t.nested, at);
  }
  return at;
}

template <typename Message>
void ExpectMaxSizeAndRos2Name(const std::string& name) {
  SCOPED_TRACE(name);
  const eprosima::fastdds::dds::TypeSupport type = dds::ReaderType<Message>();
  // fastddsgen rounds the maximum up to a multiple of 4, and adds the 4-byte encapsulation.
  EXPECT_EQ(type->m_typeSize, 4 + Aligned(MaxBytes(dds::WireTypeTraits<Message>::Layout(), 0), 4));
  EXPECT_TRUE(type->is_bounded());
  EXPECT_FALSE(dds::WriterType<Message>()->is_bounded());
  const std::string package = name.substr(0, name.find("/"));
  EXPECT_EQ(type.get_type_name(), package + "::msg::dds_::" + name.substr(name.find("/") + 1) + "_");
}

TEST(WireDefinitions, TypesAreBoundedAsTheTablesSayAndNamedAsRos2NamesThem) {
  ExpectMaxSizeAndRos2Name<vpr_msgs::msg::Descriptor>("vpr_msgs/Descriptor");
  ExpectMaxSizeAndRos2Name<vpr_msgs::msg::Command>("vpr_msgs/Command");
  ExpectMaxSizeAndRos2Name<vpr_msgs::msg::Answer>("vpr_msgs/Answer");
  ExpectMaxSizeAndRos2Name<vpr_msgs::msg::MatcherStatus>("vpr_msgs/MatcherStatus");
  ExpectMaxSizeAndRos2Name<vpr_msgs::msg::ExtractorStatus>("vpr_msgs/ExtractorStatus");
  ExpectMaxSizeAndRos2Name<sensor_msgs::msg::Image>("sensor_msgs/Image");
  ExpectMaxSizeAndRos2Name<sensor_msgs::msg::CompressedImage>("sensor_msgs/CompressedImage");
  // The numbers docs/dds.md states (bytes, without the 4-byte encapsulation).
  EXPECT_EQ(MaxBytes(dds::DescriptorLayout(), 0), 4577312u);
  EXPECT_EQ(MaxBytes(dds::AnswerLayout(), 0), 66114256u);
}

}  // namespace
}  // namespace vpr::idl_testing
