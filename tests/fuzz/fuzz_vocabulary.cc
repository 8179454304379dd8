// Vocabulary files (common/io/vocabulary_file.h): any bytes are refused or give a valid vocabulary.
#include "fuzz_support.h"
#include "io/vocabulary_file.h"

VPR_FUZZ_TARGET {
  vpr::fuzz::Refusable([&] {
    const vpr::Vocabulary v = vpr::DeserializeVocabulary(std::vector<uint8_t>(data, data + size), "fuzz");
    // What a loaded vocabulary promises: every centroid there, and the same bytes when written again.
    if (v.centroids().size() != static_cast<size_t>(v.V()) * v.K()) __builtin_trap();
    if (vpr::SerializeVocabulary(v) != std::vector<uint8_t>(data, data + size)) __builtin_trap();
  });
  return 0;
}
