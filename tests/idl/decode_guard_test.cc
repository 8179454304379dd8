// The decode guard and the checked type supports (dds/decode_guard.h) on hand-serialised payloads:
// what the generated code decodes, what it is never given, how a refused sample is marked, and what
// a writer refuses.
#include "dds/decode_guard.h"

#include <gtest/gtest.h>

#include "cdr_writer.h"
#include "dds/qos.h"
#include "dds/wire_bounds.h"

namespace vpr::dds {
namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;
using idl_testing::CdrWriter;

SerializedPayload_t Payload(const std::vector<uint8_t>& bytes) {
  SerializedPayload_t p(static_cast<uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), p.data);
  p.length = static_cast<uint32_t>(bytes.size());
  return p;
}

template <typename Message>
bool Decode(const std::vector<uint8_t>& bytes, Message* out) {
  SerializedPayload_t p = Payload(bytes);
  GuardedType<Message> type(false);
  return type.deserialize(&p, out);
}

// A Descriptor up to (not including) its include_sources, as Descriptor.idl lays it out.
CdrWriter DescriptorHead(const std::string& client, uint64_t sequence) {
  CdrWriter w;
  w.U32(1).String(client).U64(sequence).U8(1).String("cam").I64(7);  // wire_version .. frame
  w.I32(12).U32(34).String("cam_optical");                            // header
  w.String("0a1b2c3d").U32(8).U32(2);                                  // vocabulary_id, V, K
  w.Count(1).I32(3).Count(2).F32(0.5f).F32(-0.5f);                     // words, values
  w.U16(0).U16(0).Count(0).Count(0);                                   // regions (none)
  w.String("{}").String("").Bool(false).Bool(false).U32(5);           // metadata .. top_k
  return w;
}

TEST(DecodeGuard, DecodesAHandSerialisedDescriptor) {
  CdrWriter w = DescriptorHead("robot-1", 9);
  w.Count(2).String("refs").String("maps").Count(0).I64(30).I64(0);
  vpr_msgs::msg::Descriptor d;
  ASSERT_TRUE(Decode(w.bytes(), &d));
  EXPECT_FALSE(IsUndecodable(d));
  EXPECT_EQ(d.client_id(), "robot-1");
  EXPECT_EQ(d.sequence_number(), 9u);
  EXPECT_EQ(d.kind(), vpr_msgs::msg::KIND_QUERY);
  EXPECT_EQ(d.header().stamp().sec(), 12);
  EXPECT_EQ(d.header().stamp().nanosec(), 34u);
  EXPECT_EQ(d.header().frame_id(), "cam_optical");
  EXPECT_EQ(d.words(), std::vector<int32_t>{3});
  EXPECT_EQ(d.values(), (std::vector<float>{0.5f, -0.5f}));
  EXPECT_EQ(d.top_k(), 5u);
  EXPECT_EQ(d.include_sources(), (std::vector<std::string>{"refs", "maps"}));
  EXPECT_EQ(d.exclude_recent_frames(), 30);
}

TEST(DecodeGuard, ASampleOverABoundIsMarkedWithItsIdentityAndNeverDecodedFurther) {
  // 50 million include_sources claimed in a sample of ~150 bytes: the generated decoder would resize
  // the vector to that count before noticing; the check stops it at the count.
  CdrWriter w = DescriptorHead("robot-2", 11);
  w.Count(50000000).String("refs");
  vpr_msgs::msg::Descriptor d;
  d.metadata("left over from the previous sample");
  EXPECT_TRUE(Decode(w.bytes(), &d)) << "handed on (Fast DDS drops what returns false), marked";
  EXPECT_TRUE(IsUndecodable(d));
  EXPECT_EQ(d.kind(), kUndecodableKind);
  EXPECT_EQ(UndecodableReason(d), "field 'include_sources': 50000000 entries, over the bound of 64");
  // The fields before the bad one are decoded, so the matcher can tell the sender why.
  EXPECT_EQ(d.client_id(), "robot-2");
  EXPECT_EQ(d.sequence_number(), 11u);
  EXPECT_EQ(d.source(), "cam");
  EXPECT_EQ(d.frame(), 7);
  EXPECT_TRUE(d.include_sources().empty());
}

TEST(DecodeGuard, AnOlderShorterSampleDecodesWithDefaultsForWhatItLacks) {
  // A Command written by an (imagined) version 0 that had no `argument`.
  CdrWriter w;
  w.U32(0).String("old-client").U64(3).String("save");
  vpr_msgs::msg::Command c;
  c.argument("left over");
  EXPECT_TRUE(Decode(w.bytes(), &c));
  EXPECT_FALSE(IsUndecodable(c));
  EXPECT_EQ(c.wire_version(), 0u);
  EXPECT_EQ(c.client_id(), "old-client");
  EXPECT_EQ(c.command(), "save");
  EXPECT_EQ(c.argument(), "") << "the missing field takes its default, not the previous sample's value";
  // The same sample claiming version 1 is cut, not older.
  CdrWriter cut;
  cut.U32(1).String("new-client").U64(3).String("save");
  EXPECT_TRUE(Decode(cut.bytes(), &c));
  EXPECT_TRUE(IsUndecodable(c));
  EXPECT_EQ(c.client_id(), "new-client");
  EXPECT_EQ(UndecodableReason(c),
            "the sample ends before field 'argument' although its wire_version 1 is not older than this reader's 1");
}

TEST(DecodeGuard, ANewerLongerSampleDecodesItsKnownPrefix) {
  CdrWriter w;
  w.U32(2).String("new-client").U64(4).String("remove").String("17");
  w.U32(1).String("a field of version 2");
  vpr_msgs::msg::Command c;
  EXPECT_TRUE(Decode(w.bytes(), &c));
  EXPECT_FALSE(IsUndecodable(c));
  EXPECT_EQ(c.wire_version(), 2u);
  EXPECT_EQ(c.command(), "remove");
  EXPECT_EQ(c.argument(), "17");
}

TEST(DecodeGuard, WritersRefuseWhatBreaksABoundAndSayWhy) {
  vpr_msgs::msg::Descriptor d;
  d.wire_version(1);
  d.source(std::string(300, 's'));
  SerializedPayload_t p(1 << 16);
  GuardedType<vpr_msgs::msg::Descriptor> writer(true);
  SetLastWriteRefusal("");
  EXPECT_FALSE(writer.serialize(&d, &p));
  EXPECT_EQ(LastWriteRefusal(), "field 'source': 300 bytes, over the bound of 256");
  // One value over the bound: it fits a bounded slot (the other fields are short) but is refused.
  d.source("cam");
  d.values(std::vector<float>(kMaxValues + 1, 0.f));
  GuardedType<vpr_msgs::msg::Descriptor> bounded(false);
  SerializedPayload_t slot(bounded.m_typeSize);
  EXPECT_FALSE(bounded.serialize(&d, &slot));
  EXPECT_EQ(LastWriteRefusal(), "field 'values': 1048577 entries, over the bound of 1048576");
  // More than the type's maximum size cannot even be encoded into the slot.
  d.values(std::vector<float>(1200000, 0.f));
  EXPECT_FALSE(bounded.serialize(&d, &slot));
  EXPECT_NE(LastWriteRefusal().find("larger than the most a vpr_msgs::msg::Descriptor may be"), std::string::npos)
      << LastWriteRefusal();
  // Within the bounds: encoded, and the reader gets it back.
  d.values({1.f});
  SerializedPayload_t ok(writer.getSerializedSizeProvider(&d)());
  ASSERT_TRUE(writer.serialize(&d, &ok));
  vpr_msgs::msg::Descriptor back;
  EXPECT_TRUE(GuardedType<vpr_msgs::msg::Descriptor>(false).deserialize(&ok, &back));
  EXPECT_EQ(back, d);
}

TEST(DecodeGuard, ASampleSizedWriterStartsSmall) {
  // A reader's slot is the type's maximum (66 MB for an Answer); a writer's starts at 64 KiB.
  EXPECT_GT(ReaderType<vpr_msgs::msg::Answer>()->m_typeSize, 66000000u);
  EXPECT_EQ(WriterType<vpr_msgs::msg::Answer>()->m_typeSize, kSampleSizedInitialBytes);
  EXPECT_EQ(WriterType<vpr_msgs::msg::Command>()->m_typeSize, ReaderType<vpr_msgs::msg::Command>()->m_typeSize)
      << "a Command is smaller than 64 KiB anyway";
}

TEST(DecodeGuard, ReadersHoldAtMostTheirExplicitSamplesAndShareNoSegments) {
  const auto q = ReliableReaderQos(kEnrolmentReaderSamples);
  EXPECT_EQ(q.resource_limits().max_samples, 128);
  EXPECT_EQ(q.resource_limits().max_samples_per_instance, 128);
  EXPECT_EQ(q.resource_limits().allocated_samples, 4);
  EXPECT_EQ(q.data_sharing().kind(), eprosima::fastdds::dds::OFF);
  EXPECT_EQ(StatusReaderQos(kStatusReaderSamples).history().depth, 256);
  EXPECT_EQ(ImageReaderQos(10).resource_limits().max_samples, 10);
  EXPECT_EQ(ReliableWriterQos().data_sharing().kind(), eprosima::fastdds::dds::OFF);
}

// Found by storage's fuzz_wire_image (docs/fuzzing.md): a payload whose encapsulation header is not
// CDR makes the generated type support throw out of deserialize, which inside Fast DDS's receive
// thread ends the process. Behind the guard it is a marked camera sample with no pixels.
TEST(DecodeGuard, ABadEncapsulationIsAMarkedCameraSampleNotAThrow) {
  const std::vector<uint8_t> bytes = {0x07, 0x01, 0x00, 0x00, 0x10, 0x00, 0x00, 0x00};
  SerializedPayload_t p = Payload(bytes);
  sensor_msgs::msg::ImagePubSubType plain;
  sensor_msgs::msg::Image image;
  EXPECT_ANY_THROW(plain.deserialize(&p, &image)) << "the type support no longer throws: the guard is moot";
  image.width(4);
  ASSERT_TRUE(Decode(bytes, &image));
  EXPECT_EQ(image.width(), 0u);
  EXPECT_TRUE(image.data().empty());
  EXPECT_EQ(image.encoding().rfind("undecodable: ", 0), 0u) << image.encoding();
  sensor_msgs::msg::CompressedImage c;
  c.data({1, 2, 3});
  ASSERT_TRUE(Decode(bytes, &c));
  EXPECT_TRUE(c.data().empty());
  EXPECT_EQ(c.format().rfind("undecodable: ", 0), 0u) << c.format();
}

}  // namespace
}  // namespace vpr::dds
