// The reference a seed stands for, so that the crash helper (journal_crash_helper.cc) and the test
// that kills it (journal_crash_test.cc) agree on what every acknowledged id must hold.
#pragma once

#include <cstdint>
#include <random>
#include <string>

#include "db/db_test_support.h"
#include "db/reference_database.h"

namespace vpr::testing {

// The reference the crash helper enrols for `seed` (and the test recomputes): an info whose fields
// all derive from the seed, and a descriptor of `n_words` random words drawn from a seeded generator.
inline ReferenceInfo SeededInfo(uint64_t seed) {
  ReferenceInfo info;
  info.source = "robot-" + std::to_string(seed % 3);
  info.frame = static_cast<int64_t>(seed) - 5;
  info.stamp_ns = 1700000000000000000 + static_cast<int64_t>(seed) * 1000;
  info.metadata = seed % 4 ? "pose " + std::to_string(seed) + std::string("\0x", 2) : "";
  info.frame_id = seed % 3 ? "camera_" + std::to_string(seed % 2) : "";
  if (seed % 5 == 2) info.key = "trip-" + std::to_string(seed);
  if (seed % 2) {
    std::mt19937 rng(static_cast<uint32_t>(seed * 40503u + 3));
    info.regions = RandomRegions(rng, 1 + static_cast<int>(seed % 7), static_cast<int>(seed % 5));
  }
  return info;
}

inline VladDescriptor SeededDescriptor(uint64_t seed, int V, int K, int n_words) {
  std::mt19937 rng(static_cast<uint32_t>(seed * 2654435761u + 17));
  return RandomDescriptor(rng, V, K, n_words);
}

}  // namespace vpr::testing
