// Descriptor samples (vpr::msg::Descriptor): deserialized behind the decode guard, then the matcher's
// validation (matcher/request_validation.h); what it accepts must make a valid descriptor.
#include "DescriptorPubSubTypes.h"
#include "fuzz_support.h"
#include "request_validation.h"
#include "wire_fuzz.h"

VPR_FUZZ_TARGET {
  vpr::msg::Descriptor message;
  vpr::fuzz::DeserializeGuarded<vpr::msg::DescriptorPubSubType>(data, size, &message);
  const vpr::matcher::VocabularyIdentity vocabulary{"0a1b2c3d", 16, 8};
  const vpr::matcher::RequestStatus status = vpr::matcher::ValidateDescriptor(message, vocabulary);
  (void)vpr::matcher::DescribeRequest(message);
  if (status.ok()) {
    const vpr::ReferenceInfo info = vpr::matcher::ReferenceInfoOf(message);
    vpr::VladDescriptor d = vpr::matcher::TakeDescriptor(message);
    d.Validate();  // a throw here (uncaught) is a finding: validation let an invalid descriptor through
    (void)info;
  }
  return 0;
}
