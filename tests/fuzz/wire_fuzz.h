// Wire samples as the services receive them: the bytes of a serialized payload (CDR encapsulation
// first) deserialized by the fastddsgen type support behind the decode guard
// (matcher/client/decode_guard.h), as Fast DDS does before handing a sample to a reader.
#pragma once

#include <cstring>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "client/decode_guard.h"

namespace vpr::fuzz {

// The result of `type`'s deserialize of these bytes. An exception escaping it is a finding: inside
// Fast DDS it would end the process.
template <typename Type, typename Message>
bool Deserialize(Type& type, const uint8_t* data, size_t size, Message* message) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<uint32_t>(size);
  return type.deserialize(&payload, message);
}

// Through the decode guard, as the matcher reads Descriptor and Command samples.
template <typename PubSubType, typename Message>
bool DeserializeGuarded(const uint8_t* data, size_t size, Message* message) {
  client::DecodeGuardedType<PubSubType, Message> type;
  return Deserialize(type, data, size, message);
}

}  // namespace vpr::fuzz
