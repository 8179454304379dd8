#include "dds/descriptor_wire.h"

#include "util/check.h"

namespace vpr::dds {

void ToWire(const VladDescriptor& d, vpr_msgs::msg::Descriptor& msg) {
  msg.num_words(static_cast<uint32_t>(d.V));
  msg.dim(static_cast<uint32_t>(d.K));
  msg.words(d.words);
  msg.values(d.values);
}

VladDescriptor FromWire(const vpr_msgs::msg::Descriptor& msg) {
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

vpr_msgs::msg::RegionSignature ToWire(const RegionSignature& s) {
  vpr_msgs::msg::RegionSignature m;
  m.count(static_cast<uint16_t>(s.count));
  m.code_bytes(static_cast<uint16_t>(s.code_bytes));
  m.boxes(s.boxes);
  m.codes(s.codes);
  return m;
}

RegionSignature FromWire(const vpr_msgs::msg::RegionSignature& m) {
  RegionSignature s;
  s.count = m.count();
  s.code_bytes = m.code_bytes();
  s.boxes = m.boxes();
  s.codes = m.codes();
  s.Validate();
  return s;
}

}  // namespace vpr::dds
