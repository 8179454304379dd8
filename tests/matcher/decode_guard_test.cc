// Half-decoded samples are marked, so the matcher refuses them instead of acting on their defaults.
#include "decode_guard.h"

#include <gtest/gtest.h>

#include <cstring>

#include "AnswerPubSubTypes.h"
#include "CommandPubSubTypes.h"
#include "CompressedImagePubSubTypes.h"
#include "DescriptorPubSubTypes.h"
#include "ImagePubSubTypes.h"
#include "request_validation.h"

namespace vpr::client {
namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;
using GuardedDescriptor = DecodeGuardedType<vpr::msg::DescriptorPubSubType, vpr::msg::Descriptor>;

vpr::msg::Descriptor Sample() {
  vpr::msg::Descriptor m;
  m.client_id("c");
  m.vocabulary_id("0a1b2c3d");
  m.num_words(8);
  m.dim(2);
  m.role(vpr::msg::ROLE_REFERENCE);
  m.words({1, 4});
  m.values({0.5f, -0.5f, 0.25f, 1.f});
  m.metadata("a metadata string long enough to be cut");
  return m;
}

SerializedPayload_t Serialized(vpr::msg::Descriptor m) {
  GuardedDescriptor type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  EXPECT_TRUE(type.serialize(&m, &payload));
  return payload;
}

TEST(DecodeGuard, PassesWholeSamplesThrough) {
  SerializedPayload_t payload = Serialized(Sample());
  GuardedDescriptor type;
  vpr::msg::Descriptor out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  EXPECT_EQ(out, Sample());
  EXPECT_TRUE(matcher::ValidateDescriptor(out, {"0a1b2c3d", 8, 2}).ok());
}

TEST(DecodeGuard, MarksATruncatedDescriptorWhichIsThenRefused) {
  SerializedPayload_t payload = Serialized(Sample());
  // Cut inside the metadata: every shape field decodes, so without the guard the sample would look
  // like a valid enrolment with empty metadata.
  payload.length -= 20;
  GuardedDescriptor type;
  vpr::msg::Descriptor out;
  EXPECT_FALSE(type.deserialize(&payload, &out));
  EXPECT_EQ(out.role(), kUndecodableRole);
  EXPECT_EQ(out.num_words(), 8u) << "the cut was meant to leave the shape decoded";
  EXPECT_EQ(matcher::ValidateDescriptor(out, {"0a1b2c3d", 8, 2}).reason,
            "the sample could not be decoded (truncated, or written with another version of Descriptor.idl)");
}

TEST(DecodeGuard, MarksTruncatedAnswersAndCommands) {
  vpr::msg::Answer a;
  a.kind(vpr::msg::ANSWER_MATCHES);
  a.error("0123456789");
  DecodeGuardedType<vpr::msg::AnswerPubSubType, vpr::msg::Answer> answer_type;
  SerializedPayload_t ap(answer_type.getSerializedSizeProvider(&a)());
  ASSERT_TRUE(answer_type.serialize(&a, &ap));
  ap.length -= 30;
  vpr::msg::Answer a_out;
  EXPECT_FALSE(answer_type.deserialize(&ap, &a_out));
  EXPECT_EQ(a_out.kind(), kUndecodableKind);

  vpr::msg::Command c;
  c.command("save");
  c.argument("some argument");
  DecodeGuardedType<vpr::msg::CommandPubSubType, vpr::msg::Command> command_type;
  SerializedPayload_t cp(command_type.getSerializedSizeProvider(&c)());
  ASSERT_TRUE(command_type.serialize(&c, &cp));
  cp.length -= 6;
  vpr::msg::Command c_out;
  EXPECT_FALSE(command_type.deserialize(&cp, &c_out));
  EXPECT_EQ(c_out.command(), kUndecodableCommand);
}

// Found by fuzz_wire_image (docs/fuzzing.md): a payload whose encapsulation header is not CDR makes
// the generated type support throw out of deserialize, which inside Fast DDS's receive thread ends
// the process. Behind the guard it is a marked sample with no pixels, which the extractor refuses.
TEST(DecodeGuard, ABadEncapsulationIsAMarkedCameraSampleNotAThrow) {
  const std::vector<uint8_t> bytes = {0x07, 0x01, 0x00, 0x00, 0x10, 0x00, 0x00, 0x00};
  SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  sensor_msgs::msg::ImagePubSubType plain;
  sensor_msgs::msg::Image image;
  EXPECT_ANY_THROW(plain.deserialize(&payload, &image)) << "the type support no longer throws: the guard is moot";
  DecodeGuardedType<sensor_msgs::msg::ImagePubSubType, sensor_msgs::msg::Image> raw;
  EXPECT_FALSE(raw.deserialize(&payload, &image));
  EXPECT_EQ(image.encoding(), kUndecodableEncoding);
  EXPECT_TRUE(image.data().empty());
  DecodeGuardedType<sensor_msgs::msg::CompressedImagePubSubType, sensor_msgs::msg::CompressedImage> compressed;
  sensor_msgs::msg::CompressedImage c;
  c.data({1, 2, 3});
  EXPECT_FALSE(compressed.deserialize(&payload, &c));
  EXPECT_EQ(c.format(), kUndecodableEncoding);
  EXPECT_TRUE(c.data().empty());
}

}  // namespace
}  // namespace vpr::client
