// Synthetic reference descriptors with the sparsity of real Region-VLAD descriptors: how many words
// a descriptor fills and how popular each word is, measured from real descriptors (or a uniform
// fallback), with random globally L2-normalised residual values.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vlad/vlad_descriptor.h"

namespace vpr::bench {

struct WordStatistics {
  std::vector<int> word_counts;     // observed number of words per descriptor (sampled from)
  std::vector<double> popularity;   // per word, fraction of descriptors holding it (V entries)
  std::string origin;               // where they came from, for the report
};

// Measured from real descriptors (all of one V).
WordStatistics MeasureWordStatistics(const std::vector<VladDescriptor>& descriptors, const std::string& origin);
// `words` words per descriptor, every word equally likely.
WordStatistics UniformWordStatistics(int V, int words);

// Deterministic generator: Reference(i) is the same descriptor every call, so a benchmark regenerates
// references instead of holding R of them.
class SyntheticDescriptors {
 public:
  SyntheticDescriptors(WordStatistics statistics, int V, int K, uint64_t seed);
  VladDescriptor Reference(uint64_t index) const;
  // Query q: even q a noisy copy of reference `near` (a clear best match), odd q a fresh descriptor.
  VladDescriptor Query(uint64_t q, uint64_t near) const;
  // Words of reference i only (cheap: no values).
  std::vector<WordId> ReferenceWords(uint64_t index) const;

 private:
  std::vector<WordId> DrawWords(uint64_t stream) const;
  VladDescriptor Draw(uint64_t stream) const;

  WordStatistics statistics_;
  int V_, K_;
  uint64_t seed_;
};

}  // namespace vpr::bench
