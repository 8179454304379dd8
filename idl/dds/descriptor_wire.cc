#include "dds/descriptor_wire.h"

#include "util/check.h"

namespace vpr::dds {

void ToWire(const VladDescriptor& d, vpr::msg::Descriptor& msg) {
  msg.num_words(static_cast<uint32_t>(d.V));
  msg.dim(static_cast<uint32_t>(d.K));
  msg.words(d.words);
  msg.values(d.values);
}

VladDescriptor FromWire(const vpr::msg::Descriptor& msg) {
  VPR_CHECK(msg.num_words() > 0 && msg.num_words() <= (1u << 16) && msg.dim() > 0 && msg.dim() <= (1u << 16),
            "descriptor has implausible shape V=", msg.num_words(), " K=", msg.dim());
  VladDescriptor d;
  d.V = static_cast<int>(msg.num_words());
  d.K = static_cast<int>(msg.dim());
  d.words = msg.words();
  d.values = msg.values();
  d.Validate();
  return d;
}

}  // namespace vpr::dds
