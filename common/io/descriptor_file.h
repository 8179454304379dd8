// A file of named VLAD descriptors made with one vocabulary (format in docs/formats.md): what
// `vpr encode` writes and `vpr eval` can read back instead of re-running the network.
#pragma once

#include <string>
#include <vector>

#include "rerank/region_signature.h"
#include "vlad/vlad_descriptor.h"

namespace vpr {

struct DescriptorSet {
  std::string vocabulary_id;   // Vocabulary::id() of the vocabulary that made them
  std::string normalization;   // "global" or "intra"
  int V = 0;
  int K = 0;
  std::vector<std::string> names;           // e.g. the image file names
  std::vector<VladDescriptor> descriptors;  // same length as names
  // Region signatures for spatial re-ranking (rerank/region_code.h): empty (none, e.g. a version 1
  // file), or one per descriptor, made with the code `region_code` names (kRegionCodeName).
  std::string region_code;
  std::vector<RegionSignature> signatures;
};

// Writes format version 2 (docs/formats.md).
void WriteDescriptorSet(const std::string& path, const DescriptorSet& set);
// Reads versions 1 (no signatures) and 2. Validates every descriptor and signature; throws naming
// the file for a truncated, corrupt or inconsistent file. Magic, version and count are checked
// against the file size before the file is read whole.
DescriptorSet ReadDescriptorSet(const std::string& path);
// The same from bytes in memory; `what` names them in errors.
DescriptorSet ParseDescriptorSet(const std::vector<uint8_t>& bytes, const std::string& what);

}  // namespace vpr
