// The text arguments of vpr_msgs::msg::Command (idl/vpr_msgs/msg/Command.idl), parsed the same way by the matcher and by
// every client that checks its input before sending.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace vpr::dds {

// The reference id of a "remove" command: decimal digits only, 1 .. 2^64-1; nullopt otherwise (empty,
// signs, spaces, hex, overflow, 0).
std::optional<uint64_t> ParseReferenceId(const std::string& text);

}  // namespace vpr::dds
