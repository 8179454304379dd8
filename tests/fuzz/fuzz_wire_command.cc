// Command samples (vpr::msg::Command): deserialized behind the decode guard; a "remove" argument
// parsed as the matcher parses it (idl/dds/command_wire.h).
#include "CommandPubSubTypes.h"
#include "dds/command_wire.h"
#include "fuzz_support.h"
#include "wire_fuzz.h"

VPR_FUZZ_TARGET {
  vpr::msg::Command message;
  vpr::fuzz::DeserializeGuarded<vpr::msg::CommandPubSubType>(data, size, &message);
  const std::optional<uint64_t> id = vpr::dds::ParseReferenceId(message.argument());
  // Accepted: decimal digits only (leading zeros allowed), the value between 1 and 2^64-1.
  const std::string& a = message.argument();
  if (id && (*id == 0 || a.find_first_not_of("0123456789") != std::string::npos ||
             std::to_string(*id) != a.substr(std::min(a.find_first_not_of('0'), a.size()))))
    __builtin_trap();
  return 0;
}
