// Helpers of the DurableDatabase tests: options for a small test vocabulary, enrolment by seed,
// and an exact comparison of a database with what was enrolled.
#pragma once

#include <map>
#include <string>

#include "db/durable_database.h"
#include "db/journal_test_support.h"

namespace vpr::testing {

constexpr int kDurableV = 16, kDurableK = 8;

inline DurableDatabaseOptions Options(const std::string& directory, const std::string& vocabulary = "vocab-d1") {
  DurableDatabaseOptions o;
  o.directory = directory;
  o.database.vocabulary_id = vocabulary;
  o.database.V = kDurableV;
  o.database.K = kDurableK;
  o.database.threads = 1;
  o.background_checkpoints = false;
  o.log = [](const std::string&) {};
  return o;
}

inline VladDescriptor DescriptorOf(uint64_t seed) { return SeededDescriptor(seed, kDurableV, kDurableK, 1 + seed % 5); }

// What the tests enrolled: id -> the seed its info and descriptor came from.
using Enrolled = std::map<ReferenceId, uint64_t>;

inline ReferenceId AddSeeded(DurableDatabase& db, uint64_t seed, Enrolled* enrolled) {
  const ReferenceId id = db.Add(SeededInfo(seed), DescriptorOf(seed));
  (*enrolled)[id] = seed;
  return id;
}

inline void ExpectExactly(const ReferenceDatabase& db, const Enrolled& enrolled) {
  std::vector<ReferenceId> ids;
  for (const auto& [id, seed] : enrolled) {
    ids.push_back(id);
    EXPECT_TRUE(SameReference(db, id, SeededInfo(seed), DescriptorOf(seed)));
  }
  EXPECT_EQ(db.Ids(), ids);
}

}  // namespace vpr::testing
