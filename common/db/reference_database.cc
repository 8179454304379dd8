// The parts of the database interface that do not depend on an implementation: parameter checks
// and the factory.
#include "db/reference_database.h"

#include <limits>

#include "db/inverted_word_store.h"
#include "util/check.h"

namespace vpr {

namespace {

// a - b for b >= 0, clamped at INT64_MIN instead of overflowing (a window reaching before the first
// representable frame or stamp excludes everything of the source at or after it).
int64_t SubtractClamped(int64_t a, int64_t b) {
  return a < std::numeric_limits<int64_t>::min() + b ? std::numeric_limits<int64_t>::min() : a - b;
}

}  // namespace

std::string DefaultReferenceKey(const std::string& source, int64_t frame) {
  return source + '\n' + std::to_string(frame);
}

std::string EffectiveKey(const ReferenceInfo& info) {
  return info.key.empty() ? DefaultReferenceKey(info.source, info.frame) : info.key;
}

void CheckReferenceInfo(const ReferenceInfo& info, const std::string& who) {
  auto check_length = [&](const std::string& value, size_t limit, const char* what) {
    VPR_CHECK(value.size() <= limit, who, ": ", what, " of ", value.size(), " bytes exceeds the limit of ", limit);
  };
  check_length(info.source, kMaxSourceLength, "source name");
  check_length(info.frame_id, kMaxFrameIdLength, "frame_id");
  check_length(info.key, kMaxKeyLength, "idempotency key");
  check_length(info.metadata, kMaxMetadataLength, "metadata");
  try {
    info.regions.Validate();
  } catch (const Error& e) {
    Fail(who, ": ", e.what());
  }
}

bool RecentExclusion::Excludes(int64_t reference_frame, int64_t reference_stamp_ns) const {
  if (last_frames > 0 && reference_frame > SubtractClamped(frame, last_frames)) return true;
  return age_ns > 0 && reference_stamp_ns > SubtractClamped(stamp_ns, age_ns);
}

void SearchParams::Check() const {
  VPR_CHECK(k >= 1, "search: k must be at least 1, got ", k);
  VPR_CHECK(recent.last_frames >= 0, "search: the recent-frames exclusion must be >= 0 frames, got ",
            recent.last_frames);
  VPR_CHECK(recent.age_ns >= 0, "search: the recent-age exclusion must be >= 0 ns, got ", recent.age_ns);
  VPR_CHECK(!recent.active() || !recent.source.empty(),
            "search: excluding recent frames needs the query's source (whose recent frames to leave out)");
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
