// Descriptor files (.vdesc, common/io/descriptor_file.h, versions 1 and 2): refused, or every
// descriptor valid, and with a region code one valid signature per descriptor, without one none.
#include "fuzz_support.h"
#include "io/descriptor_file.h"

namespace {
void Read(const std::vector<uint8_t>& bytes) {
  vpr::fuzz::Refusable([&] {
    const vpr::DescriptorSet set = vpr::ParseDescriptorSet(bytes, "fuzz");
    if (set.names.size() != set.descriptors.size()) __builtin_trap();
    for (const vpr::VladDescriptor& d : set.descriptors) d.Validate();  // throws (and so fails) if not
    // docs/formats.md: with a region code, one signature per descriptor (none in an empty set); none without.
    if (!set.region_code.empty() && set.signatures.size() != set.descriptors.size()) __builtin_trap();
    if (set.region_code.empty() && !set.signatures.empty()) __builtin_trap();
    for (const vpr::RegionSignature& g : set.signatures) g.Validate();
  });
}
}  // namespace

VPR_FUZZ_TARGET {
  const std::vector<uint8_t> bytes(data, data + size);
  Read(bytes);
  Read(vpr::fuzz::ResealTrailingCrc(bytes));
  return 0;
}
