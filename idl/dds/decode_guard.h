// The decode guard: the type support every vpr participant registers for a wire type (docs/dds.md,
// "Bounds"):
// - ReaderType<T>(): the generated type is bounded, so Fast DDS 2.9 gives each reader history slot
//   the type's maximum size and drops a larger sample before the application sees it (the writer's
//   change is marked irrelevant: no resend loop; measured in docs/dds.md). Each sample is then checked
//   against its layout (dds/cdr_check.h) before the generated code decodes it: one over a field's
//   bound, cut inside a field, or short without being of an older version is not decoded but handed
//   on marked (IsUndecodable), keeping the fields before the bad one (client id, sequence number) so
//   that the reader can count it and tell the sender why.
// - WriterType<T>(): for a participant that writes T and never reads it: the history slots are sized
//   by each sample (a 66 MB maximum per Answer preallocated in every slot would only waste address
//   space), and a sample over a bound is refused by write() (LastWriteRefusal says why).
// One participant registers one type support per type name: a participant that reads T (even if it
// also writes it) registers ReaderType<T>, whose write() refuses what breaks a bound the same way.
#pragma once

#include <fastdds/dds/topic/TypeSupport.hpp>
#include <algorithm>
#include <string>

#include "AnswerPubSubTypes.h"
#include "CommandPubSubTypes.h"
#include "CompressedImagePubSubTypes.h"
#include "DescriptorPubSubTypes.h"
#include "ExtractorStatusPubSubTypes.h"
#include "ImagePubSubTypes.h"
#include "MatcherStatusPubSubTypes.h"
#include "dds/cdr_check.h"
#include "dds/wire_layout.h"
#include "dds/wire_version.h"

namespace vpr::dds {

// The wire_version an undecodable vpr message is marked with (no writer sends it).
constexpr uint32_t kUndecodableWireVersion = 0xFFFFFFFFu;
// The kind an undecodable Descriptor or Answer carries besides (no request or answer has it).
constexpr uint8_t kUndecodableKind = 0xFF;

// Marks a sample that could not be decoded, keeping `reason` where the receiver reports it from:
// Descriptor: kind 0xFF, metadata = reason; Command: command "" and argument = reason; Answer: kind
// 0xFF, error = reason; statuses: nothing more; images (no wire_version): width = height = 0, data
// empty, encoding / format = "undecodable: " + reason.
void MarkUndecodable(vpr_msgs::msg::Descriptor& m, const std::string& reason);
void MarkUndecodable(vpr_msgs::msg::Command& m, const std::string& reason);
void MarkUndecodable(vpr_msgs::msg::Answer& m, const std::string& reason);
void MarkUndecodable(vpr_msgs::msg::MatcherStatus& m, const std::string& reason);
void MarkUndecodable(vpr_msgs::msg::ExtractorStatus& m, const std::string& reason);
void MarkUndecodable(sensor_msgs::msg::Image& m, const std::string& reason);
void MarkUndecodable(sensor_msgs::msg::CompressedImage& m, const std::string& reason);

template <typename Message>
bool IsUndecodable(const Message& m) {
  return m.wire_version() == kUndecodableWireVersion;
}
// Camera samples carry no wire_version: their mark is the encoding / format prefix.
constexpr const char* kUndecodableImagePrefix = "undecodable: ";
inline bool IsUndecodable(const sensor_msgs::msg::Image& m) { return m.encoding().rfind(kUndecodableImagePrefix, 0) == 0; }
inline bool IsUndecodable(const sensor_msgs::msg::CompressedImage& m) {
  return m.format().rfind(kUndecodableImagePrefix, 0) == 0;
}
// The reason MarkUndecodable kept.
inline const std::string& UndecodableReason(const vpr_msgs::msg::Descriptor& m) { return m.metadata(); }
inline const std::string& UndecodableReason(const vpr_msgs::msg::Command& m) { return m.argument(); }
inline const std::string& UndecodableReason(const vpr_msgs::msg::Answer& m) { return m.error(); }

// Why the last write() on this thread was refused by a WriterType/ReaderType (empty when it was not).
const std::string& LastWriteRefusal();
void SetLastWriteRefusal(std::string reason);

// The generated type support and layout of each wire message.
template <typename Message>
struct WireTypeTraits;
#define VPR_WIRE_TYPE(Message, PubSub, LayoutFn)                  \
  template <>                                                     \
  struct WireTypeTraits<Message> {                                \
    using PubSubType = PubSub;                                    \
    static const WireStruct& Layout() { return LayoutFn(); }      \
  }
VPR_WIRE_TYPE(vpr_msgs::msg::Descriptor, vpr_msgs::msg::DescriptorPubSubType, DescriptorLayout);
VPR_WIRE_TYPE(vpr_msgs::msg::Command, vpr_msgs::msg::CommandPubSubType, CommandLayout);
VPR_WIRE_TYPE(vpr_msgs::msg::Answer, vpr_msgs::msg::AnswerPubSubType, AnswerLayout);
VPR_WIRE_TYPE(vpr_msgs::msg::MatcherStatus, vpr_msgs::msg::MatcherStatusPubSubType, MatcherStatusLayout);
VPR_WIRE_TYPE(vpr_msgs::msg::ExtractorStatus, vpr_msgs::msg::ExtractorStatusPubSubType, ExtractorStatusLayout);
VPR_WIRE_TYPE(sensor_msgs::msg::Image, sensor_msgs::msg::ImagePubSubType, ImageLayout);
VPR_WIRE_TYPE(sensor_msgs::msg::CompressedImage, sensor_msgs::msg::CompressedImagePubSubType, CompressedImageLayout);
#undef VPR_WIRE_TYPE

// Initial size of a WriterType's history slots (grown to each sample's size as needed).
constexpr uint32_t kSampleSizedInitialBytes = 64 * 1024;

template <typename Message>
class GuardedType : public WireTypeTraits<Message>::PubSubType {
  using Base = typename WireTypeTraits<Message>::PubSubType;

 public:
  // `sized_by_sample`: WriterType (see above); else ReaderType.
  explicit GuardedType(bool sized_by_sample) : sized_by_sample_(sized_by_sample) {
    if (sized_by_sample_ && this->m_typeSize > kSampleSizedInitialBytes) this->m_typeSize = kSampleSizedInitialBytes;
  }

  bool is_bounded() const override { return !sized_by_sample_; }

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    if (!Base::serialize(data, payload)) {
      SetLastWriteRefusal("the sample is larger than the most a " + WireTypeTraits<Message>::Layout().name +
                          " may be (" + std::to_string(payload->max_size) + " bytes)");
      return false;
    }
    const CdrCheck c = CheckCdr(WireTypeTraits<Message>::Layout(), payload->data, payload->length, kWireVersion);
    if (c.outcome != CdrCheck::Outcome::kWhole) {
      SetLastWriteRefusal(c.reason);
      return false;
    }
    return true;
  }

  // Always true: Fast DDS 2.9.1 silently drops a sample whose deserialize returns false (it is
  // removed from the reader's history, ReadTakeCommand::add_sample), so a refused sample is handed
  // on marked instead, for the reader to count it and tell its sender why.
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    Message& m = *static_cast<Message*>(data);
    const CdrCheck c = CheckCdr(WireTypeTraits<Message>::Layout(), payload->data, payload->length, kWireVersion);
    if (c.outcome == CdrCheck::Outcome::kWhole) {
      if (!Decode(payload, m)) MarkUndecodable(m, "the generated decoder failed on a sample the layout check passed");
      return true;
    }
    m = Message();  // an older sample's missing fields, and a refused one's, take their defaults
    if (c.outcome == CdrCheck::Outcome::kOlder) {
      Decode(payload, m);  // the decoder stops where the older sample ends
      return true;
    }
    // Only the valid leading fields are decoded (the request's identity, to tell the sender why).
    const uint32_t whole = payload->length;
    payload->length = static_cast<uint32_t>(std::min<size_t>(whole, 4 + c.valid_bytes));
    Decode(payload, m);
    payload->length = whole;
    MarkUndecodable(m, c.reason);
    return true;
  }

 private:
  bool Decode(eprosima::fastrtps::rtps::SerializedPayload_t* payload, Message& m) {
    try {
      return Base::deserialize(payload, &m);
    } catch (const std::exception&) {
      return false;  // only what CheckCdr let through is decoded, so this is a cut the decoder hit
    }
  }

  const bool sized_by_sample_;
};

template <typename Message>
eprosima::fastdds::dds::TypeSupport ReaderType() {
  return eprosima::fastdds::dds::TypeSupport(new GuardedType<Message>(false));
}
template <typename Message>
eprosima::fastdds::dds::TypeSupport WriterType() {
  return eprosima::fastdds::dds::TypeSupport(new GuardedType<Message>(true));
}

}  // namespace vpr::dds
