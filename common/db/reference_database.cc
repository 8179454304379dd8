// The parts of the database interface that do not depend on an implementation: parameter checks
// and the factory.
#include "db/reference_database.h"

#include "db/inverted_word_store.h"
#include "util/check.h"

namespace vpr {

void SearchParams::Check() const {
  VPR_CHECK(k >= 1, "search: k must be at least 1, got ", k);
}

void DatabaseOptions::Check() const {
  VPR_CHECK(!vocabulary_id.empty(), "reference database: the vocabulary id is required (Vocabulary::id())");
  // Same bounds as every file format of the project, so any database can be written and read back.
  VPR_CHECK(V > 0 && V <= (1 << 16), "reference database: V must be in [1, 65536], got ", V);
  VPR_CHECK(K > 0 && K <= (1 << 16), "reference database: K must be in [1, 65536], got ", K);
  VPR_CHECK(threads >= 0, "reference database: threads must be >= 0 (0 = all cores), got ", threads);
}

std::unique_ptr<ReferenceDatabase> CreateDatabase(const DatabaseOptions& options) {
  return std::make_unique<InvertedWordStore>(options);
}

}  // namespace vpr
