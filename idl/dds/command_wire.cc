#include "dds/command_wire.h"

namespace vpr::dds {

std::optional<uint64_t> ParseReferenceId(const std::string& text) {
  if (text.empty()) return std::nullopt;
  uint64_t id = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    const auto digit = static_cast<uint64_t>(c - '0');
    if (id > (UINT64_MAX - digit) / 10) return std::nullopt;
    id = id * 10 + digit;
  }
  if (id == 0) return std::nullopt;
  return id;
}

}  // namespace vpr::dds
