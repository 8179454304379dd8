// Type support that marks a sample it could not decode. Fast DDS 2.9 ignores the result of
// TopicDataType::deserialize: a truncated sample, or one written with another version of the IDL,
// reaches the application as "valid" with its later fields left at their defaults (read_take
// command, DataReaderImpl). This wrapper catches every decoding failure (also std::bad_alloc from an
// absurd sequence length) and calls `MarkUndecodable` on the message, so the application can tell
// and refuse it instead of acting on half a message.
#pragma once

#include <exception>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include "Answer.h"
#include "Command.h"
#include "CompressedImage.h"
#include "Descriptor.h"
#include "Image.h"

namespace vpr::client {

// Values no well-formed message carries: the receiver refuses these with "could not be decoded".
constexpr uint8_t kUndecodableRole = 0xFF;      // Descriptor::role
constexpr uint8_t kUndecodableKind = 0xFF;      // Answer::kind
inline const char* const kUndecodableCommand = "\x01undecodable";  // Command::command

inline const char* const kUndecodableEncoding = "\x01undecodable";  // Image::encoding, CompressedImage::format

inline void MarkUndecodable(vpr::msg::Descriptor& m) { m.role(kUndecodableRole); }
inline void MarkUndecodable(vpr::msg::Answer& m) { m.kind(kUndecodableKind); }
inline void MarkUndecodable(vpr::msg::Command& m) { m.command(kUndecodableCommand); }
// Camera samples (the extractor's --dds-camera): the half-decoded pixels are dropped too.
inline void MarkUndecodable(sensor_msgs::msg::Image& m) {
  m.encoding(kUndecodableEncoding);
  m.data().clear();
}
inline void MarkUndecodable(sensor_msgs::msg::CompressedImage& m) {
  m.format(kUndecodableEncoding);
  m.data().clear();
}

template <typename PubSubType, typename Message>
class DecodeGuardedType : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    bool ok = false;
    try {
      ok = PubSubType::deserialize(payload, data);
    } catch (const std::exception&) {
      ok = false;
    }
    if (!ok) MarkUndecodable(*static_cast<Message*>(data));
    return ok;
  }
};

}  // namespace vpr::client
