// Descriptor files (.vdesc, common/io/descriptor_file.h): refused, or every descriptor valid.
#include "fuzz_support.h"
#include "io/descriptor_file.h"

VPR_FUZZ_TARGET {
  vpr::fuzz::Refusable([&] {
    const vpr::DescriptorSet set = vpr::ParseDescriptorSet(std::vector<uint8_t>(data, data + size), "fuzz");
    if (set.names.size() != set.descriptors.size()) __builtin_trap();
    for (const vpr::VladDescriptor& d : set.descriptors) d.Validate();  // throws (and so fails) if not
  });
  return 0;
}
