// Vocabulary files (common/io/vocabulary_file.h): any bytes are refused or give a valid vocabulary.
#include "fuzz_support.h"
#include "io/vocabulary_file.h"

namespace {
void Read(const std::vector<uint8_t>& bytes) {
  vpr::fuzz::Refusable([&] {
    const vpr::Vocabulary v = vpr::DeserializeVocabulary(bytes, "fuzz");
    // What a loaded vocabulary promises: every centroid there, and the same bytes when written again.
    if (v.centroids().size() != static_cast<size_t>(v.V()) * v.K()) __builtin_trap();
    if (vpr::SerializeVocabulary(v) != bytes) __builtin_trap();
  });
}
}  // namespace

VPR_FUZZ_TARGET {
  const std::vector<uint8_t> bytes(data, data + size);
  Read(bytes);
  Read(vpr::fuzz::ResealTrailingCrc(bytes));
  return 0;
}
